// The FLL reader and writer: malformed files get errors naming line, column and what was
// expected, the same from the try_ forms (returned) and the plain ones (thrown); written files
// read back to the same engine.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vigil/fusion/fuzzy/collision_risk.hpp>
#include <vigil/fusion/fuzzy/fll.hpp>
#include <vigil/fusion/fuzzy/to_engine.hpp>

#include "error_forms.hpp"
#include "fll_samples.hpp"
#include "fuzzylite_peer.hpp"

namespace fz = vigil::fuzzy;
using vigil_test::check_same_error;

namespace {

const std::string& head = vigil_test::fll_head;  // 19 lines; rules start on line 20

/// parse_fll's error message for `text`, after checking that try_parse_fll returns the same one.
std::string error_of(const std::string& text) {
    const std::string thrown = vigil_test::thrown_by([&] { return fz::parse_fll(text, "t.fll"); });
    CHECK(vigil_test::message_of(fz::try_parse_fll(text, "t.fll")) == thrown);
    return thrown;
}

}  // namespace

TEST_CASE("fuzzy fll: a valid file reads and evaluates") {
    const auto e = fz::parse_fll(head + "  rule: if speed is slow then brake is soft\n  rule: if speed is fast then brake is hard\n");
    REQUIRE(e.inputs.size() == 1);
    REQUIRE(e.outputs.size() == 1);
    REQUIRE(e.rule_blocks.at(0).rules.size() == 2);
    CHECK(e.inputs[0].terms[1].function(65) == 0.5);  // Ramp 30 100 at 65: 35 / 70
    CHECK(e.inputs[0].range_policy == fz::out_of_range::clamp);
    // At speed 0 only "slow" fires (degree 1): soft = triangle(0, 0.25, 0.5) alone, centroid 0.25
    // by symmetry of the samples 0.005 + 0.01 i around 0.25.
    CHECK(e.evaluate(std::vector<double>{0})[0] == Approx(0.25).epsilon(1e-12));
}

TEST_CASE("fuzzy fll: errors name line, column and what was expected") {
    for (const auto& c : vigil_test::fll_error_cases()) {
        INFO(c.text);
        CHECK(error_of(c.text) == c.message);  // error_of checks that try_parse_fll returns it too
    }
}

TEST_CASE("fuzzy fll: try_parse_fll gives the engine parse_fll gives") {
    for (const char* file : {"tipping.fll", "shapes.fll", "gaps.fll"}) {
        const std::string text = vigil_test::fusion_data(file);
        const auto tried = fz::try_parse_fll(text, file);
        REQUIRE(tried.has_value());
        CHECK(fz::to_fll(*tried) == fz::to_fll(fz::parse_fll(text, file)));  // FLL writes every field
    }
}

TEST_CASE("fuzzy fll: try_load_fll and load_fll report missing, unreadable and malformed files alike") {
    const auto data = std::filesystem::path(__FILE__).parent_path() / "data";
    check_same_error([] { return fz::try_load_fll("/nonexistent/risk.fll"); }, [] { return fz::load_fll("/nonexistent/risk.fll"); },
                     "load_fll: cannot open '/nonexistent/risk.fll': no such file");
    check_same_error([&] { return fz::try_load_fll(data.string()); }, [&] { return fz::load_fll(data.string()); },
                     "load_fll: cannot open '" + data.string() + "': not a regular file");
    // A malformed file: the message names the path as the source.
    const auto bad = std::filesystem::temp_directory_path() / "vigil_test_fuzzy_bad.fll";
    std::ofstream(bad) << head << "  rule: if speed is medium then brake is soft\n";
    check_same_error([&] { return fz::try_load_fll(bad.string()); }, [&] { return fz::load_fll(bad.string()); },
                     bad.string() + ":20:21: unknown term 'medium' of input variable 'speed' (expected one of: slow, fast)");
    std::filesystem::remove(bad);
    // A valid file: the engine parse_fll makes of its text.
    const auto loaded = fz::try_load_fll((data / "tipping.fll").string());
    REQUIRE(loaded.has_value());
    CHECK(fz::to_fll(*loaded) == fz::to_fll(fz::parse_fll(vigil_test::fusion_data("tipping.fll"))));
    CHECK(fz::to_fll(fz::load_fll((data / "tipping.fll").string())) == fz::to_fll(*loaded));
}

TEST_CASE("fuzzy fll: try_to_fll and try_rule_text return what FLL cannot express") {
    auto e = fz::parse_fll(head + "  rule: if speed is slow and speed is not fast then brake is soft with 0.5\n");
    const auto& rule = e.rule_blocks[0].rules[0];
    // Valid: the text as written (parenthesised), the same from both forms.
    CHECK(fz::try_rule_text(e, rule).value() == "if (speed is slow and speed is not fast) then brake is soft with 0.5");
    CHECK(fz::rule_text(e, rule) == "if (speed is slow and speed is not fast) then brake is soft with 0.5");
    CHECK(fz::try_to_fll(e).value() == fz::to_fll(e));
    // "not (a and b)" has no FLL spelling.
    fz::rule_spec negated = rule;
    negated.antecedent.push_back({fz::rule_spec::op::negate, 0, 0});
    const std::string no_compound_not = "rule_text: FLL can negate only a proposition ('x is not t'), not a compound expression";
    check_same_error([&] { return fz::try_rule_text(e, negated); }, [&] { return fz::rule_text(e, negated); }, no_compound_not);
    // A rule that is not well-formed over the engine is an error, not an out-of-bounds read.
    fz::rule_spec dangling = rule;
    dangling.consequents[0].term = 7;
    check_same_error([&] { return fz::try_rule_text(e, dangling); }, [&] { return fz::rule_text(e, dangling); },
                     "fuzzy engine: a rule names an output term that does not exist");
    auto with_negated = e;
    with_negated.rule_blocks[0].rules.push_back(negated);
    check_same_error([&] { return fz::try_to_fll(with_negated); }, [&] { return fz::to_fll(with_negated); }, no_compound_not);
    e.inputs[0].range_policy = fz::out_of_range::error;
    check_same_error([&] { return fz::try_to_fll(e); }, [&] { return fz::to_fll(e); },
                     "to_fll: input 'speed' uses out_of_range::error, which FLL cannot express");
}

TEST_CASE("fuzzy fll: written and read back, the engine evaluates identically") {
    for (const char* file : {"tipping.fll", "shapes.fll", "gaps.fll"}) {
        const auto a = fz::parse_fll(vigil_test::fusion_data(file), file);
        const auto b = fz::parse_fll(fz::to_fll(a), "round trip");
        CHECK(fz::to_fll(b) == fz::to_fll(a));
        for (double x = -6; x <= 12; x += 0.37) {
            std::vector<double> in(a.inputs.size(), 0.3);
            in[0] = x;
            const auto va = a.evaluate(in), vb = b.evaluate(in);
            for (std::size_t o = 0; o < va.size(); ++o) CHECK(vigil_test::agree(va[o], vb[o], 0));
        }
    }
    // The book's 8-input engine: compile-time engine == FLL round trip of its run-time twin.
    namespace cr = fz::collision_risk;
    const auto back = fz::parse_fll(fz::to_fll(fz::to_engine(cr::eight_input_engine)));
    CHECK(back.rule_blocks[0].rules.size() == 63);
    const std::array<double, 8> in{12, -20, 5, 0, 1, 0, 18, 3};
    CHECK(back.evaluate(std::vector<double>(in.begin(), in.end()))[0] == cr::eight_input_engine.evaluate(in)[0]);
}
