// The fuzzy layer without exceptions or RTTI: every try_ form returns the message its throwing
// form gives in the normal tests (tests/fusion/), and the book's rule base read from FLL evaluates
// to fuzzylite's outputs. No Catch2 (it needs exceptions): NOEXCEPT_CHECK from check.hpp.
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>
#include <vigil/fusion.hpp>

#include "../fusion/fll_samples.hpp"
#include "../fusion/fuzzy_reference.hpp"
#include "check.hpp"

static_assert(!VIGIL_EXCEPTIONS, "vigil detects -fno-exceptions");

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;

namespace {

void malformed_fll() {
    // The same texts and messages as tests/fusion/fuzzy_fll.cpp, where parse_fll throws them.
    for (const auto& c : vigil_test::fll_error_cases()) {
        const auto r = fz::try_parse_fll(c.text, "t.fll");
        NOEXCEPT_CHECK(!r.has_value());
        NOEXCEPT_CHECK_EQUAL(r.message(), c.message);
    }
    const auto missing = fz::try_load_fll("/nonexistent/risk.fll");
    NOEXCEPT_CHECK_EQUAL(missing.message(), "load_fll: cannot open '/nonexistent/risk.fll': no such file");
    const auto folder = std::filesystem::path(__FILE__).parent_path().string();
    NOEXCEPT_CHECK_EQUAL(fz::try_load_fll(folder).message(), "load_fll: cannot open '" + folder + "': not a regular file");
    const auto file = vigil::try_read_file("/nonexistent/risk.fll", "test");
    NOEXCEPT_CHECK_EQUAL(file.message(), "test: cannot open '/nonexistent/risk.fll': no such file");
}

void book_rule_base() {
    // The 45 rules of Sect. 8.6 through FLL: written, read back, built, evaluated, each by its try_ form.
    // (A failed check returns: going on would reach value() on an error, which aborts.)
    const auto text = fz::try_to_fll(fz::to_engine(cr::three_input_engine, "risk45"));
    if (!NOEXCEPT_CHECK(text.has_value())) return;
    const auto spec = fz::try_parse_fll(*text, "risk45.fll");
    if (!NOEXCEPT_CHECK_EQUAL(spec.message(), "")) return;
    NOEXCEPT_CHECK(spec->rule_blocks.size() == 1 && spec->rule_blocks[0].rules.size() == 45);
    const auto engine = fz::runtime_engine::try_make(*spec);
    if (!NOEXCEPT_CHECK(engine.has_value())) return;
    for (const auto& [in, fuzzylite_risk] : vigil_test::book_risk_points) {
        const auto risk = engine->try_evaluate(in);
        if (!NOEXCEPT_CHECK(risk.has_value())) return;
        // fuzzylite's output (stored in fuzzy_reference.hpp, checked against fuzzylite by
        // tests/fusion/fuzzy_vs_fuzzylite.cpp), to the rounding of vigil's centroid sums.
        NOEXCEPT_CHECK(std::abs((*risk)[0] - fuzzylite_risk) <= 1e-12);
        // The compile-time engine is the same arithmetic, bit for bit.
        const auto compiled = cr::three_input_engine.try_evaluate(in);
        NOEXCEPT_CHECK(compiled.has_value() && compiled->values[0] == (*risk)[0]);
    }
    // From the shared test file too (its path: beside this one).
    const auto tipping = std::filesystem::path(__FILE__).parent_path() / ".." / "fusion" / "data" / "tipping.fll";
    const auto loaded = fz::try_load_fll(tipping.string());
    NOEXCEPT_CHECK_EQUAL(loaded.message(), "");
    NOEXCEPT_CHECK(loaded.has_value() && loaded->name == "tipping" && loaded->inputs.size() == 2);
}

void rejected_inputs() {
    // The compile-time engine (its error policy: out_of_range::error on distance).
    const auto strict = fz::mamdani(fz::inputs(cr::yaw, cr::distance.with(fz::out_of_range::error), cr::angle),
                                    fz::outputs(cr::risk), fz::rules(cr::three_input_rules()));
    NOEXCEPT_CHECK_EQUAL(strict.try_evaluate({0, 120, 0}).message(),
                         "fuzzy engine: input 'distance' = 120 is outside its range [0, 100]");
    NOEXCEPT_CHECK_EQUAL(strict.try_evaluate({std::nan(""), 50, 0}).message(),
                         "fuzzy engine: input 'yaw' is NaN, expected a number");
    NOEXCEPT_CHECK_EQUAL(strict.try_rule_degrees({0, -1, 0}).message(),
                         "fuzzy engine: input 'distance' = -1 is outside its range [0, 100]");
    // The run-time engine: the same message, and the previous values left as they were.
    const auto runtime = fz::runtime_engine::try_make(fz::to_engine(strict, "strict"));
    if (!NOEXCEPT_CHECK(runtime.has_value())) return;
    fz::runtime_engine::workspace ws;
    std::vector<double> values{0.5};
    const std::array<double, 3> far_away{0, 120, 0};
    NOEXCEPT_CHECK_EQUAL(runtime->try_evaluate(far_away, values, ws).message(),
                         "fuzzy engine: input 'distance' = 120 is outside its range [0, 100]");
    NOEXCEPT_CHECK(values[0] == 0.5);
    // FLL cannot say out_of_range::error.
    NOEXCEPT_CHECK_EQUAL(fz::try_to_fll(runtime->spec()).message(),
                         "to_fll: input 'distance' uses out_of_range::error, which FLL cannot express");
    NOEXCEPT_CHECK_EQUAL(runtime->spec().try_input_index("speed").message(),
                         "fuzzy engine 'strict': no input variable 'speed' (expected one of: yaw, distance, angle)");
    NOEXCEPT_CHECK(runtime->spec().try_input_index("angle").value_or(0) == 2);
}

void invalid_specs() {
    fz::engine e = fz::to_engine(cr::three_input_engine, "risk45");
    e.rule_blocks[0].rules.clear();
    NOEXCEPT_CHECK_EQUAL(fz::runtime_engine::try_make(e).message(),
                         "fuzzy engine 'risk45': the rule base is empty, expected at least one rule");
    e = fz::to_engine(cr::three_input_engine, "risk45");
    e.inputs[1].terms[0].function.p[1] = 1;  // very_close: plateau end 5, foot 1
    NOEXCEPT_CHECK_EQUAL(e.try_validate().message(),
                         "fuzzy engine: input 'distance' term 'very_close': fuzzy left_trapezoid: expected plateau_end < foot");
}

}  // namespace

int main() {
    malformed_fll();
    book_rule_base();
    rejected_inputs();
    invalid_specs();
    return noexcept_report();
}
