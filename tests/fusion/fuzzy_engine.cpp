// Engines on bad and edge input: NaN inputs, out-of-range policies, no rule fired, zero-width
// triangles, empty rule bases, wrong sizes, the try_ forms beside the throwing ones — and
// hand-computed Larsen (product) and probabilistic-sum results.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>
#include <vigil/fusion/fuzzy/collision_risk.hpp>
#include <vigil/fusion/fuzzy/fll.hpp>
#include <vigil/fusion/fuzzy/static_engine.hpp>
#include <vigil/fusion/fuzzy/to_engine.hpp>

#include "error_forms.hpp"

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;
using Catch::Matchers::Contains;
using vigil_test::check_same_error;

namespace {
struct x_tag;
struct y_tag;
constexpr auto x_in = fz::input<x_tag>("x", 0, 10, fz::term{"a", fz::triangle(1, 2, 3)}, fz::term{"b", fz::triangle(6, 7, 8)},
                                       fz::term{"point", fz::triangle(5, 5, 5)});
constexpr auto y_out = fz::output<y_tag>("y", 0, 1, fz::term{"lo", fz::ramp(1, 0)}, fz::term{"hi", fz::ramp(0, 1)});
constexpr auto rules = fz::rules(fz::if_(x_in.is(x_in["a"])).then(y_out.is(y_out["lo"])),
                                 fz::if_(x_in.is(x_in["b"]) || x_in.is(x_in["point"])).then(y_out.is(y_out["hi"])));
const auto engine = fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(4))), rules);
}  // namespace

TEST_CASE("fuzzy engine: NaN inputs are an error naming the variable") {
    CHECK_THROWS_WITH(engine.evaluate({std::nan("")}), Contains("input 'x' is NaN"));
    CHECK_THROWS_WITH(cr::eight_input_engine.evaluate({0, 0, 0, 0, 0, 0, std::nan(""), 0}), Contains("input 'distance' is NaN"));
    const auto runtime = fz::to_engine(cr::three_input_engine);
    CHECK_THROWS_WITH(runtime.evaluate(std::vector<double>{1, std::nan(""), 0}), Contains("input 'distance' is NaN"));
    CHECK_THROWS_WITH(runtime.evaluate(std::vector<double>{1, 2}), Contains("got 2 inputs, expected 3"));
}

TEST_CASE("fuzzy engine: out-of-range inputs clamp, error or extrapolate as chosen") {
    // Clamp (default): x = -4 acts as x = 0, where no term has a degree: no rule fires.
    const auto clamped = engine.evaluate({-4});
    CHECK_FALSE(clamped.fired[0]);
    CHECK(std::isnan(clamped[0]));  // the default default_value, as fuzzylite's "default: nan"
    // x = 12 clamps to 10: nothing fires either; with extrapolation neither (terms are 0 there).
    const auto strict = fz::mamdani(fz::inputs(x_in.with(fz::out_of_range::error)), fz::outputs(y_out), rules);
    CHECK_THROWS_WITH(strict.evaluate({10.5}), Contains("input 'x' = 10.5 is outside its range [0, 10]"));
    CHECK_NOTHROW(strict.evaluate({10.0}));
    // A term reaching past the range tells clamp from extrapolate: ramp(0, 20) at 15 is 0.75, at the
    // clamped 10 it is 0.5.
    const auto wide = fz::input<x_tag>("x", 0, 10, fz::term{"up", fz::ramp(0, 20)});
    const auto up_rule = fz::rules(fz::if_(wide.is(wide["up"])).then(y_out.is(y_out["hi"])));
    const auto c = fz::mamdani(fz::inputs(wide), fz::outputs(y_out.with(fz::largest_of_maximum(4))), up_rule);
    const auto e = fz::mamdani(fz::inputs(wide.with(fz::out_of_range::extrapolate)),
                               fz::outputs(y_out.with(fz::largest_of_maximum(4))), up_rule);
    // mu(x) = min(x, degree) at samples 0.125 .. 0.875; the largest x with mu within 1e-6 of the max:
    // degree 0.5 -> max 0.5 reached at 0.625 and 0.875 -> LOM 0.875; degree 0.75 -> 0.875 as well.
    // Use the bisector's smallest-of-maximum twin instead: SOM = first sample reaching the max.
    const auto cs = fz::mamdani(fz::inputs(wide), fz::outputs(y_out.with(fz::smallest_of_maximum(4))), up_rule);
    const auto es = fz::mamdani(fz::inputs(wide.with(fz::out_of_range::extrapolate)),
                                fz::outputs(y_out.with(fz::smallest_of_maximum(4))), up_rule);
    CHECK(cs.evaluate({15})[0] == 0.625);  // degree 0.5: samples 0.125, 0.375, 0.5, 0.5 -> first max at 0.625
    CHECK(es.evaluate({15})[0] == 0.875);  // degree 0.75: 0.125, 0.375, 0.625, 0.75 -> 0.875
    CHECK(c.evaluate({15})[0] == 0.875);
    CHECK(e.evaluate({15})[0] == 0.875);
}

TEST_CASE("fuzzy engine: no rule fired gives the default, or the previous value when locked") {
    // x = 4.5 lies between the terms a = (1, 2, 3) and b = (6, 7, 8): nothing fires.
    CHECK_FALSE(engine.evaluate({4.5}).fired[0]);
    const auto with_default = fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with_default(0.0)), rules);
    CHECK(with_default.evaluate({4.5})[0] == 0.0);
    fz::output_settings locked;
    locked.lock_previous = true;
    locked.default_value = 0.25;
    locked.defuzzification = fz::centroid(4);
    const auto held = fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(locked)), rules);
    // x = 2: only "a" fires with degree 1 -> lo(x) = 1 - x at 0.125 .. 0.875:
    // (0.125*0.875 + 0.375*0.625 + 0.625*0.375 + 0.875*0.125) / 2 = 0.6875 / 2 = 0.34375.
    const auto first = held.evaluate({2});
    CHECK(first[0] == 0.34375);
    CHECK(held.evaluate({4.5}, first)[0] == 0.34375);  // nothing fires: the previous value
    CHECK(held.evaluate({4.5})[0] == 0.25);           // no previous value: the default
}

TEST_CASE("fuzzy engine: a zero-width triangle acts as a singleton with fuzzylite's 1e-6 tolerance") {
    const auto point = fz::triangle(5, 5, 5);
    CHECK(point(5) == 1.0);
    CHECK(point(5 + 5e-7) == 1.0);
    CHECK(point(5 + 2e-6) == 0.0);
    CHECK(point(4.9) == 0.0);
    // In the engine: x = 5 fires "point" (degree 1) -> hi(x) = x alone: centroid
    // (0.125^2 + 0.375^2 + 0.625^2 + 0.875^2) / 2 = 0.65625; x = 5.01 fires nothing.
    CHECK(engine.evaluate({5})[0] == 0.65625);
    CHECK_FALSE(engine.evaluate({5.01}).fired[0]);
}

TEST_CASE("fuzzy engine: invalid membership functions and engines are errors") {
    CHECK_THROWS_WITH(fz::triangle(2, 1, 3), Contains("expected vertices a <= b <= c"));
    CHECK_THROWS_WITH(fz::gaussian(0, 0), Contains("standard_deviation > 0"));
    CHECK_THROWS_WITH(fz::trapezoid(0, 2, 1, 3), Contains("a <= b <= c <= d"));
    CHECK_THROWS_WITH(fz::triangle(0, std::nan(""), 1), Contains("expected vertices"));
    CHECK_THROWS_WITH(fz::ramp(0, std::nan("")), Contains("parameter is NaN"));
    CHECK_THROWS_WITH(fz::z_sigmoid(0, -1), Contains("sigma > 0"));
    CHECK_THROWS_WITH(fz::bell(0, 0, 1), Contains("width != 0"));
    CHECK_THROWS_WITH(fz::input<x_tag>("x", 1, 1, fz::term{"a", fz::ramp(0, 1)}), Contains("minimum < maximum"));
    CHECK_THROWS_WITH(fz::input<x_tag>("x", 0, 1, fz::term{"a", fz::ramp(0, 1)}, fz::term{"a", fz::ramp(1, 0)}),
                      Contains("two terms have the same name"));
    // A misspelt term names the variable, the name and the valid ones (as the FLL reader does).
    CHECK_THROWS_WITH(x_in["c"], "fuzzy variable 'x': unknown term 'c' (expected one of: a, b, point)");
    CHECK_THROWS_WITH(fz::if_(x_in.is(x_in["a"])).then(y_out.is(y_out["lo"])).with(1.5), Contains("weight in [0, 1]"));
    // (An empty compile-time rule base does not compile: tests/compile_fail/fuzzy_empty_rule_base.cpp.)
    // A resolution below 1 or a term index beyond the variable's terms fail when the engine is built.
    CHECK_THROWS_WITH(fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(0))), rules),
                      "fuzzy engine: output 'y' has a resolution below 1");
    CHECK_THROWS_WITH(fz::mamdani(fz::inputs(x_in), fz::outputs(y_out), fz::rules(fz::if_(x_in.is({3})).then(y_out.is({0})))),
                      "fuzzy engine: a rule's antecedent names a term the input variable does not have");
    CHECK_THROWS_WITH(fz::mamdani(fz::inputs(x_in), fz::outputs(y_out), fz::rules(fz::if_(x_in.is({0})).then(y_out.is({2})))),
                      "fuzzy engine: a rule's consequent names a term the output variable does not have");
    // A run-time engine built by hand with no rules.
    fz::engine empty;
    empty.name = "empty";
    empty.inputs.push_back({"x", 0, 1, {{"a", fz::ramp(0, 1)}}, fz::out_of_range::clamp});
    empty.outputs.push_back({"y", 0, 1, {{"b", fz::ramp(0, 1)}}, {}});
    CHECK_THROWS_WITH(empty.evaluate(std::vector<double>{0.5}), Contains("the rule base is empty"));
    empty.rule_blocks.push_back({});
    empty.rule_blocks[0].rules.push_back({{{fz::rule_spec::op::proposition, 0, 3}}, {{0, 0}}, 1.0});
    CHECK_THROWS_WITH(empty.evaluate(std::vector<double>{0.5}), Contains("names an input term that does not exist"));
}

TEST_CASE("fuzzy engine: Larsen product implication and probabilistic-sum aggregation by hand") {
    // x = 2.5: "a" has degree 0.5 (-> lo), "b" and "point" 0 -> only lo fires.
    // Product implication: mu(x) = 0.5 (1 - x); the centroid is that of 1 - x: 0.6875 / 2.
    const auto larsen = fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(4))), rules,
                                    fz::mamdani_operators{fz::t_norm::minimum, fz::s_norm::maximum, fz::t_norm::algebraic_product});
    CHECK(larsen.evaluate({2.5})[0] == 0.34375);
    // Two rules on the same term with probabilistic sum: degrees 0.5 and 0.5 of "lo" with product
    // implication give mu = s + s - s s with s = 0.5 (1 - x): samples 1 - x = 0.875, 0.625, 0.375, 0.125
    // -> s = 0.4375, 0.3125, 0.1875, 0.0625 -> mu = 0.68359375, 0.52734375, 0.33984375, 0.12109375;
    // centroid = sum x mu / sum mu = (0.08544921875 + 0.19775390625 + 0.21240234375 + 0.10595703125) / 1.671875
    //          = 0.6015625 / 1.671875.
    const auto twice = fz::rules(fz::if_(x_in.is(x_in["a"])).then(y_out.is(y_out["lo"])),
                                 fz::if_(x_in.is(x_in["a"])).then(y_out.is(y_out["lo"])));
    const auto sum = fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(4)).with(fz::s_norm::algebraic_sum)), twice,
                                 fz::mamdani_operators{fz::t_norm::minimum, fz::s_norm::maximum, fz::t_norm::algebraic_product});
    CHECK(sum.evaluate({2.5})[0] == Approx(0.6015625 / 1.671875).epsilon(1e-15));
    // With maximum aggregation the duplicate changes nothing.
    CHECK(fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(4))), twice).evaluate({2.5})[0] ==
          fz::mamdani(fz::inputs(x_in), fz::outputs(y_out.with(fz::centroid(4))), rules).evaluate({2.5})[0]);
}

TEST_CASE("fuzzy engine: the compile-time engine's try_ forms return the errors evaluate throws") {
    const auto strict = fz::mamdani(fz::inputs(x_in.with(fz::out_of_range::error)), fz::outputs(y_out), rules);
    const std::array<double, 1> nan_input{std::nan("")}, outside{10.5};
    const std::string nan_message = "fuzzy engine: input 'x' is NaN, expected a number";
    const std::string range_message = "fuzzy engine: input 'x' = 10.5 is outside its range [0, 10]";
    check_same_error([&] { return engine.try_evaluate(nan_input); }, [&] { return engine.evaluate(nan_input); }, nan_message);
    check_same_error([&] { return strict.try_evaluate(outside); }, [&] { return strict.evaluate(outside); }, range_message);
    check_same_error([&] { return strict.try_evaluate(outside, engine.evaluate({2})); },
                     [&] { return strict.evaluate(outside, engine.evaluate({2})); }, range_message);
    check_same_error([&] { return strict.try_rule_degrees(outside); }, [&] { return strict.rule_degrees(outside); },
                     range_message);
    // Valid inputs: the same values as the throwing forms (0.65625 at x = 5 is computed by hand above).
    const auto at_5 = engine.try_evaluate({5});
    REQUIRE(at_5.has_value());
    CHECK(at_5->values[0] == 0.65625);
    CHECK(at_5->fired == engine.evaluate({5}).fired);
    const auto degrees = strict.try_rule_degrees({2.5});
    REQUIRE(degrees.has_value());
    CHECK(*degrees == strict.rule_degrees({2.5}));
    CHECK((*degrees)[0] == 0.5);  // "a" = triangle(1, 2, 3) at 2.5
}

namespace {
/// A valid one-rule run-time engine to break in one place per check.
fz::engine small_engine() {
    fz::engine e;
    e.name = "small";
    e.inputs.push_back({"x", 0, 1, {{"a", fz::ramp(0, 1)}}, fz::out_of_range::error});
    e.outputs.push_back({"y", 0, 1, {{"b", fz::ramp(0, 1)}}, {}});
    e.rule_blocks.push_back({});
    e.rule_blocks[0].rules.push_back({{{fz::rule_spec::op::proposition, 0, 0}}, {{0, 0}}, 1.0});
    return e;
}
}  // namespace

TEST_CASE("fuzzy engine: runtime_engine::try_make and engine::try_validate return the errors the constructor throws") {
    struct broken {
        fz::engine spec;
        std::string message;
    };
    std::vector<broken> cases;
    auto e = small_engine();
    e.inputs.clear();
    cases.push_back({e, "fuzzy engine 'small': no input variables"});
    e = small_engine();
    e.rule_blocks[0].rules.clear();
    cases.push_back({e, "fuzzy engine 'small': the rule base is empty, expected at least one rule"});
    e = small_engine();
    e.rule_blocks[0].rules[0].antecedent[0].term = 3;
    cases.push_back({e, "fuzzy engine: a rule names an input term that does not exist"});
    e = small_engine();
    e.rule_blocks[0].rules[0].weight = 2;
    cases.push_back({e, "fuzzy engine: a rule weight is not in [0, 1]"});
    e = small_engine();
    e.inputs[0].terms[0].function = {fz::shape::triangle, {2, 1, 3, 0}, 1};  // bypasses the factory's check
    cases.push_back({e, "fuzzy engine: input 'x' term 'a': fuzzy triangle: expected vertices a <= b <= c"});
    e = small_engine();
    e.outputs[0].settings.defuzzification.resolution = 0;
    cases.push_back({e, "fuzzy engine: output 'y' has a resolution below 1"});
    for (const auto& c : cases) {
        INFO(c.message);
        check_same_error([&] { return c.spec.try_validate(); }, [&] { c.spec.validate(); return 0; }, c.message);
        check_same_error([&] { return fz::runtime_engine::try_make(c.spec); }, [&] { return fz::runtime_engine(c.spec); },
                         c.message);
        check_same_error([&] { return c.spec.try_evaluate(std::vector<double>{0.5}); },
                         [&] { return c.spec.evaluate(std::vector<double>{0.5}); }, c.message);
    }
    // A valid spec: the same engine both ways. y = b(x) = x clipped at degree a(0.5) = 0.5; the
    // centroid of min(x, 0.5) over samples 0.005 ... 0.995 (by hand below).
    const auto made = fz::runtime_engine::try_make(small_engine());
    REQUIRE(made.has_value());
    double num = 0, den = 0;
    for (int i = 0; i < 100; ++i) {
        const double x = 0.005 + 0.01 * i, mu = x < 0.5 ? x : 0.5;
        num += x * mu;
        den += mu;
    }
    CHECK(made->evaluate(std::vector<double>{0.5})[0] == Approx(num / den).epsilon(1e-12));
    CHECK(made->evaluate(std::vector<double>{0.5}) == fz::runtime_engine(small_engine()).evaluate(std::vector<double>{0.5}));
}

TEST_CASE("fuzzy engine: the run-time engine's try_evaluate returns input errors and leaves its outputs alone") {
    const fz::runtime_engine e(small_engine());  // x uses out_of_range::error
    const std::vector<double> outside{1.5}, nan_input{std::nan("")};
    check_same_error([&] { return e.try_evaluate(outside); }, [&] { return e.evaluate(outside); },
                     "fuzzy engine: input 'x' = 1.5 is outside its range [0, 1]");
    check_same_error([&] { return e.try_evaluate(nan_input); }, [&] { return e.evaluate(nan_input); },
                     "fuzzy engine: input 'x' is NaN, expected a number");
    // The workspace form: the previous values stay as they were on an error.
    fz::runtime_engine::workspace ws;
    std::vector<double> values{0.25};
    const auto r = e.try_evaluate(outside, values, ws);
    CHECK(vigil_test::message_of(r) == "fuzzy engine: input 'x' = 1.5 is outside its range [0, 1]");
    CHECK(values[0] == 0.25);
    REQUIRE(e.try_evaluate(std::vector<double>{0.5}, values, ws).has_value());
    CHECK(values == e.evaluate(std::vector<double>{0.5}));
    CHECK(ws.fired[0]);
    // A wrong input count is a broken precondition (sized by input_count()): it fails, also in the try_ form.
    CHECK_THROWS_WITH(e.try_evaluate(std::vector<double>{0.5, 0.5}), "fuzzy engine 'small': got 2 inputs, expected 1");
}

TEST_CASE("fuzzy engine: try_input_index names the engine, the missing variable and the ones it has") {
    const auto e = fz::to_engine(cr::three_input_engine, "risk45");
    check_same_error([&] { return e.try_input_index("speed"); }, [&] { return e.input_index("speed"); },
                     "fuzzy engine 'risk45': no input variable 'speed' (expected one of: yaw, distance, angle)");
    check_same_error([&] { return e.try_output_index("yaw"); }, [&] { return e.output_index("yaw"); },
                     "fuzzy engine 'risk45': no output variable 'yaw' (expected one of: risk)");
    CHECK(e.try_input_index("angle").value() == 2);
    CHECK(e.input_index("angle") == 2);
    CHECK(e.try_output_index("risk").value() == 0);
}

TEST_CASE("fuzzy engine: runtime_engine::set_defuzzifier and try_make(spec, defuzzifier), by hand") {
    // x = 2: only rule 1 fires, degree 1, so the output set is lo = ramp(1, 0): mu(y) = 1 - y on [0, 1].
    // Samples at (i + 0.5) / n. Resolution 4: y = .125 .375 .625 .875, mu = .875 .625 .375 .125.
    //   centroid: (.125 .875 + .375 .625 + .625 .375 + .875 .125) / 2 = .6875 / 2 = .34375
    //   bisector: left .125 (A_l .875); then right .875, .625, .375 (A_r .125, .5, 1.125):
    //             (.875 .375 + 1.125 .125) / 2 = .234375
    //   smallest / largest / mean of maximum: the first sample, .125
    // Resolution 8: sum mu = 4, sum y mu = 4 - (1 + 9 + 25 + 49 + 81 + 121 + 169 + 225) / 256 = 1.34375: .3359375
    fz::runtime_engine e(fz::to_engine(engine));
    const std::vector<double> in{2.0};
    CHECK(e.defuzzification(0) == fz::centroid(4));
    CHECK(e.evaluate(in)[0] == 0.34375);
    const std::pair<fz::defuzzifier, double> cases[] = {
        {fz::bisector(4), 0.234375},           {fz::smallest_of_maximum(4), 0.125}, {fz::largest_of_maximum(4), 0.125},
        {fz::mean_of_maximum(4), 0.125},       {fz::centroid(8), 0.3359375},        {fz::centroid(4), 0.34375},
    };
    for (const auto& c : cases) {
        const auto d = c.first;
        const double expected = c.second;
        INFO(fz::fll_name(d.kind) << " " << d.resolution);
        e.set_defuzzifier(0, d);
        CHECK(e.defuzzification(0) == d);
        CHECK(e.evaluate(in)[0] == Approx(expected).margin(1e-15));
        CHECK(fz::runtime_engine(fz::to_engine(engine), d).evaluate(in)[0] == Approx(expected).margin(1e-15));
    }
    // A resolution below 1 (it may come from a configuration): the error, the engine unchanged.
    const auto refused = e.try_set_defuzzifier(0, fz::centroid(0));
    REQUIRE(!refused.has_value());
    CHECK(vigil_test::message_of(refused) == "fuzzy engine: a defuzzifier's resolution must be at least 1, got 0");
    CHECK(e.defuzzification(0) == fz::centroid(4));
    CHECK(e.evaluate(in)[0] == 0.34375);
    CHECK_THROWS_WITH(e.set_defuzzifier(fz::bisector(-3)), "fuzzy engine: a defuzzifier's resolution must be at least 1, got -3");
    const auto not_made = fz::runtime_engine::try_make(fz::to_engine(engine), fz::centroid(0));
    REQUIRE(!not_made.has_value());
    CHECK(vigil_test::message_of(not_made) == "fuzzy engine: a defuzzifier's resolution must be at least 1, got 0");
    // An output index out of range is a broken precondition.
    CHECK_THROWS_WITH(e.set_defuzzifier(1, fz::centroid()), "fuzzy engine 'engine': no output 1, it has 1");
}
