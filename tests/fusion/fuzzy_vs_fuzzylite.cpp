// Equivalence with fuzzylite 6: the same rule bases (the book's 45-rule and 8-input engines
// exported as FLL, and vigil's own test engines in fuzzylite's example style) evaluated by
// vigil's compile-time engine, vigil's run-time engine and fuzzylite on dense input grids, for
// every defuzzifier at resolutions 100 and 1000: outputs agree to 1e-9, including the points
// where no rule fires (default / previous value / NaN, as documented).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>
#include <vigil/fusion/fuzzy/collision_risk.hpp>
#include <vigil/fusion/fuzzy/fll.hpp>
#include <vigil/fusion/fuzzy/to_engine.hpp>

#include "fuzzy_reference.hpp"
#include "fuzzylite_peer.hpp"
#include "test_data.hpp"

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;
using vigil_test::agree;

namespace {

struct defuzz_case {
    fz::defuzzifier d;
    const char* fll;
};
constexpr fz::defuzzifier_kind kinds[] = {fz::defuzzifier_kind::centroid, fz::defuzzifier_kind::bisector,
                                          fz::defuzzifier_kind::smallest_of_maximum,
                                          fz::defuzzifier_kind::largest_of_maximum,
                                          fz::defuzzifier_kind::mean_of_maximum};

std::vector<double> grid(double lo, double hi, int n) {
    std::vector<double> g;
    for (int i = 0; i < n; ++i) g.push_back(lo + (hi - lo) * i / (n - 1));
    return g;
}

}  // namespace

TEST_CASE("fuzzy vs fuzzylite: fuzzylite's stored outputs at the book's inputs, both engines, both forms") {
    // The values of fuzzy_reference.hpp, checked against fuzzylite itself below when it is installed.
    const auto runtime = fz::runtime_engine(fz::parse_fll(fz::to_fll(fz::to_engine(cr::three_input_engine))));
    for (const auto& [in, reference] : vigil_test::book_risk_points) {
        CHECK(agree(cr::three_input_engine.evaluate(in)[0], reference, 1e-12));
        CHECK(agree(runtime.evaluate(in)[0], reference, 1e-12));
        const auto tried = cr::three_input_engine.try_evaluate(in);
        REQUIRE(tried.has_value());
        CHECK(tried->values == cr::three_input_engine.evaluate(in).values);  // the try_ form, bit for bit
        const auto tried_runtime = runtime.try_evaluate(in);
        REQUIRE(tried_runtime.has_value());
        CHECK(*tried_runtime == runtime.evaluate(in));
    }
}

#if VIGIL_HAVE_FUZZYLITE

TEST_CASE("fuzzy vs fuzzylite: the 45-rule engine of Sect. 8.6, every defuzzifier, resolutions 100 and 1000") {
    for (int resolution : {100, 1000}) {
        // 15^3 = 3,375 points at resolution 100, 7^3 = 343 at 1000 (grid steps off the terms' corners
        // and through them: yaw steps of 130/14 deg hit 0, distance hits 50 and 100).
        const int n = resolution == 100 ? 15 : 7;
        const auto yaws = grid(-65, 65, n), distances = grid(0, 100, n), angles = grid(-60, 60, n);
        for (auto kind : kinds) {
            const fz::defuzzifier d{kind, resolution};
            const auto engine = fz::mamdani(fz::inputs(cr::yaw, cr::distance, cr::angle), fz::outputs(cr::risk.with(d)),
                                            fz::rules(cr::three_input_rules()));
            const auto runtime = fz::to_engine(engine, "risk45");
            vigil_test::fuzzylite_engine peer(fz::to_fll(runtime));
            int same = 0, total = 0, runtime_same = 0;
            double worst = 0;
            for (double y : yaws)
                for (double dist : distances)
                    for (double a : angles) {
                        const double ours = engine.evaluate({y, dist, a})[0];
                        const double theirs = peer.evaluate({y, dist, a})[0];
                        const double rt = runtime.evaluate(std::vector<double>{y, dist, a})[0];
                        ++total;
                        same += agree(ours, theirs);
                        runtime_same += (ours == rt || (std::isnan(ours) && std::isnan(rt)));
                        if (!std::isnan(ours) && !std::isnan(theirs)) worst = std::max(worst, std::abs(ours - theirs));
                    }
            INFO(fz::fll_name(kind) << " " << resolution << ": " << same << "/" << total << " agree, worst " << worst);
            CHECK(total == n * n * n);
            CHECK(same == total);
            CHECK(runtime_same == total);  // the run-time engine is the same arithmetic, bit for bit
        }
    }
}

TEST_CASE("fuzzy vs fuzzylite: the book's sample input of Fig. 8.3 and the Sect. 8.6 scenario points") {
    vigil_test::fuzzylite_engine peer(fz::to_fll(fz::to_engine(cr::three_input_engine)));
    for (const auto& [in, reference] : vigil_test::book_risk_points) {
        const double ours = cr::three_input_engine.evaluate(in)[0];
        const double theirs = peer.evaluate({in[0], in[1], in[2]})[0];
        INFO("yaw " << in[0] << " distance " << in[1] << " angle " << in[2] << ": vigil " << ours << " fuzzylite " << theirs);
        CHECK(agree(ours, theirs, 1e-12));
        CHECK(agree(theirs, reference, 1e-12));  // the stored values (fuzzy_reference.hpp) are fuzzylite's
    }
}

TEST_CASE("fuzzy vs fuzzylite: the complete 8-input knowledge base on 2,000 random inputs") {
    // Boolean inputs exactly 0 or 1, where vigil's singleton and fuzzylite's Triangle v v v agree.
    const auto runtime = fz::to_engine(cr::eight_input_engine, "risk8");
    vigil_test::fuzzylite_engine peer(fz::to_fll(runtime, /*singleton_as_triangle=*/true));
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> deg(-70, 70), pitch(-50, 50), dist(-5, 105), coin(0, 1);
    int same = 0, total = 0;
    for (int k = 0; k < 2000; ++k) {
        const std::array<double, 8> in{deg(rng),           pitch(rng),          pitch(rng),          coin(rng) < 0.2 ? 1.0 : 0.0,
                                       coin(rng) < 0.2 ? 1.0 : 0.0, coin(rng) < 0.2 ? 1.0 : 0.0, dist(rng), deg(rng)};
        const double ours = cr::eight_input_engine.evaluate(in)[0];
        const double theirs = peer.evaluate(std::vector<double>(in.begin(), in.end()))[0];
        ++total;
        same += agree(ours, theirs);
    }
    CHECK(same == total);
}

TEST_CASE("fuzzy vs fuzzylite: vigil's FLL test engines (all term classes, norms, weights, not, no-rule-fired)") {
    struct engine_case {
        const char* file;
        std::vector<std::vector<double>> axes;
    };
    const std::vector<engine_case> cases = {
        {"tipping.fll", {grid(-1, 11, 49), grid(-1, 11, 49)}},
        {"shapes.fll", {grid(-6, 6, 97), grid(-0.1, 1.1, 25)}},
        {"gaps.fll", {grid(-2, 12, 281)}},
    };
    // At resolution 1000 every 4th grid point (fuzzylite takes ~10x longer there).
    const auto thin = [](const std::vector<double>& axis) {
        std::vector<double> t;
        for (std::size_t i = 0; i < axis.size(); i += 4) t.push_back(axis[i]);
        return t;
    };
    for (const auto& c : cases) {
        const std::string text = vigil_test::fusion_data(c.file);
        REQUIRE(!text.empty());
        for (int resolution : {100, 1000}) {
            std::vector<std::vector<double>> axes = c.axes;
            if (resolution == 1000)
                for (auto& axis : axes) axis = thin(axis);
            for (auto kind : kinds) {
                const std::string fll = vigil_test::with_defuzzifier(text, std::string(fz::fll_name(kind)), resolution);
                const fz::runtime_engine ours(fz::parse_fll(fll, c.file));
                vigil_test::fuzzylite_engine peer(fll);
                fz::runtime_engine::workspace ws;
                std::vector<double> values(ours.output_count(), std::nan(""));
                int same = 0, total = 0, unfired = 0, documented = 0;
                std::vector<std::size_t> idx(axes.size(), 0);
                for (;;) {
                    std::vector<double> in;
                    for (std::size_t a = 0; a < axes.size(); ++a) in.push_back(axes[a][idx[a]]);
                    const std::vector<double> previous = values;
                    ours.evaluate(in, values, ws);  // values carry the previous results (lock-previous)
                    const auto theirs = peer.evaluate(in);
                    for (std::size_t o = 0; o < values.size(); ++o) {
                        ++total;
                        same += agree(values[o], theirs[o]);
                        if (!ws.fired[o]) {
                            ++unfired;
                            // Documented: previous value when lock-previous and it is not NaN, else the default.
                            const auto& s = ours.spec().outputs[o].settings;
                            const double expected = s.lock_previous && !std::isnan(previous[o]) ? previous[o] : s.default_value;
                            documented += agree(values[o], expected, 0);
                        }
                    }
                    std::size_t a = 0;
                    while (a < idx.size() && ++idx[a] == axes[a].size()) idx[a++] = 0;
                    if (a == idx.size()) break;
                }
                INFO(c.file << " " << fz::fll_name(kind) << " " << resolution << ": " << same << "/" << total
                            << " agree, " << unfired << " outputs with no rule fired");
                CHECK(same == total);
                CHECK(documented == unfired);
                if (std::string(c.file) == "gaps.fll") CHECK(unfired > 0);
            }
        }
    }
}

namespace {
/// fuzzylite's own defuzzifier object for `d` (set through its API, not through vigil's FLL text).
fl::Defuzzifier* fuzzylite_defuzzifier(fz::defuzzifier d) {
    switch (d.kind) {
        case fz::defuzzifier_kind::centroid: return new fl::Centroid(d.resolution);
        case fz::defuzzifier_kind::bisector: return new fl::Bisector(d.resolution);
        case fz::defuzzifier_kind::smallest_of_maximum: return new fl::SmallestOfMaximum(d.resolution);
        case fz::defuzzifier_kind::largest_of_maximum: return new fl::LargestOfMaximum(d.resolution);
        case fz::defuzzifier_kind::mean_of_maximum: return new fl::MeanOfMaximum(d.resolution);
    }
    return nullptr;
}
}  // namespace

TEST_CASE("fuzzy vs fuzzylite: runtime_engine::set_defuzzifier and try_make(spec, defuzzifier), fuzzylite set by its API") {
    // The engines are built with the default centroid 100, then switched; fuzzylite gets the same
    // defuzzifier through OutputVariable::setDefuzzifier. Bit for bit: the sampled terms are
    // fuzzylite's memberships at fuzzylite's sample points, aggregated and summed in its order.
    const fz::defuzzifier choices[] = {fz::bisector(1000), fz::mean_of_maximum(100), fz::centroid(1000),
                                       fz::smallest_of_maximum(37), fz::largest_of_maximum(250), fz::centroid(7)};
    const auto yaws = grid(-65, 65, 9), distances = grid(0, 100, 11), angles = grid(-60, 60, 9);
    const auto spec = fz::to_engine(cr::three_input_engine, "risk45");
    fz::runtime_engine switched(spec);
    for (const auto d : choices) {
        switched.set_defuzzifier(0, d);
        CHECK(switched.defuzzification(0) == d);
        CHECK(switched.spec().outputs[0].settings.defuzzification == d);
        const fz::runtime_engine built(spec, d);  // the option when building
        vigil_test::fuzzylite_engine peer(fz::to_fll(spec));
        peer.get().getOutputVariable(0)->setDefuzzifier(fuzzylite_defuzzifier(d));
        auto ws = switched.make_workspace();
        int identical = 0, total = 0;
        for (double y : yaws)
            for (double dist : distances)
                for (double a : angles) {
                    const std::vector<double> in{y, dist, a};
                    const double theirs = peer.evaluate(in)[0];
                    const double ours = switched.evaluate(in, ws)[0];
                    const double ours_built = built.evaluate(in)[0];
                    ++total;
                    identical += (ours == theirs || (std::isnan(ours) && std::isnan(theirs))) && ours_built == ours;
                }
        INFO(fz::fll_name(d.kind) << " " << d.resolution);
        CHECK(identical == total);
    }
    // The FLL engine with algebraic-sum aggregation (no merging per term) and every term class.
    const std::string shapes = vigil_test::fusion_data("shapes.fll");
    REQUIRE(!shapes.empty());
    fz::runtime_engine ours(fz::parse_fll(shapes, "shapes.fll"));
    for (const auto d : {fz::bisector(300), fz::mean_of_maximum(1000), fz::centroid(1000)}) {
        REQUIRE(ours.try_set_defuzzifier(d).has_value());  // every output
        vigil_test::fuzzylite_engine peer(shapes);
        for (std::size_t o = 0; o < ours.output_count(); ++o)
            peer.get().getOutputVariable(o)->setDefuzzifier(fuzzylite_defuzzifier(d));
        int same = 0, total = 0;
        for (double x : grid(-6, 6, 49))
            for (double z : grid(-0.1, 1.1, 13)) {
                const auto theirs = peer.evaluate({x, z});
                const auto mine = ours.evaluate(std::vector<double>{x, z});
                for (std::size_t o = 0; o < mine.size(); ++o, ++total) same += agree(mine[o], theirs[o]);
            }
        INFO(fz::fll_name(d.kind) << " " << d.resolution);
        CHECK(same == total);
    }
}

TEST_CASE("fuzzy vs fuzzylite: every membership function on a dense grid, bit for bit") {
    const std::string text = vigil_test::fusion_data("shapes.fll");
    const auto ours = fz::parse_fll(text, "shapes.fll");
    vigil_test::fuzzylite_engine peer(text);
    int same = 0, total = 0;
    for (std::size_t v = 0; v < ours.inputs.size(); ++v)
        for (std::size_t t = 0; t < ours.inputs[v].terms.size(); ++t)
            for (double x : grid(-7, 7, 1401)) {
                ++total;
                const double a = ours.inputs[v].terms[t].function(x);
                const double b = peer.get().getInputVariable(v)->getTerm(t)->membership(x);
                same += a == b;
            }
    for (std::size_t v = 0; v < ours.outputs.size(); ++v)
        for (std::size_t t = 0; t < ours.outputs[v].terms.size(); ++t)
            for (double x : grid(-1.5, 1.5, 601)) {
                ++total;
                same += ours.outputs[v].terms[t].function(x) == peer.get().getOutputVariable(v)->getTerm(t)->membership(x);
            }
    CHECK(same == total);
}

#else
TEST_CASE("fuzzy vs fuzzylite: skipped") { vigil_test::skipped("fuzzylite not installed"); }
#endif
