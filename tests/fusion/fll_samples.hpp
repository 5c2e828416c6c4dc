// FLL texts shared by the FLL tests (tests/fusion/fuzzy_fll.cpp, with and through exceptions) and the
// no-exceptions test (tests/noexcept/fusion.cpp): a valid engine head and malformed variants of
// it, each with the complete message the reader must give (source "t.fll").
#pragma once

#include <string>
#include <vector>

namespace vigil_test {

/// A valid FLL engine without rules: 19 lines; rules appended start on line 20.
inline const std::string fll_head = R"(Engine: test
InputVariable: speed
  enabled: true
  range: 0 100
  lock-range: true
  term: slow Triangle 0 0 50
  term: fast Ramp 30 100
OutputVariable: brake
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: soft Triangle 0 0.25 0.5
  term: hard Triangle 0.5 0.75 1
RuleBlock: rules
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
)";

struct fll_error_case {
    std::string text;
    std::string message;  // parse_fll(text, "t.fll")'s error, in full
};

/// fll_head with the first `from` replaced by `to`.
inline std::string fll_head_with(const std::string& from, const std::string& to) {
    std::string text = fll_head;
    text.replace(text.find(from), from.size(), to);
    return text;
}

/// Malformed FLL texts and their errors: each names line, column and what was expected.
inline std::vector<fll_error_case> fll_error_cases() {
    const std::string& head = fll_head;
    return {
        // Unknown names in rules.
        {head + "  rule: if speed is medium then brake is soft\n",
         "t.fll:20:21: unknown term 'medium' of input variable 'speed' (expected one of: slow, fast)"},
        {head + "  rule: if rpm is slow then brake is soft\n",
         "t.fll:20:12: unknown variable 'rpm' (expected an input variable: speed)"},
        {head + "  rule: if speed is slow then brakes is soft\n",
         "t.fll:20:31: unknown output variable 'brakes' (expected one of: brake)"},
        {head + "  rule: if brake is soft then brake is soft\n",
         "t.fll:20:12: 'brake' is an output variable; antecedents name input variables"},
        // Bad numbers.
        {fll_head_with("Ramp 30 100", "Ramp 30 1O0"), "t.fll:7:22: expected a number, got '1O0'"},
        {fll_head_with("range: 0 100", "range: 0 1e"), "t.fll:4:12: expected a number, got '1e'"},
        {fll_head_with("range: 0 100", "range: 100 0"), "t.fll:4:10: expected a finite range with minimum < maximum"},
        {head + "  rule: if speed is slow then brake is soft with 1.5\n",
         "t.fll:20:50: expected a weight in [0, 1], got '1.5'"},
        // An empty rule base.
        {head, "t.fll: the rule base is empty: expected at least one 'rule:' in a RuleBlock"},
        // Wrong structure.
        {head + "  rule: if speed is slow brake is soft\n", "t.fll:20:26: expected 'then', got 'brake'"},
        {head + "  rule: if speed is slow then\n", "t.fll:20:30: expected an output variable name, got the end of the rule"},
        {head + "  rule: if (speed is slow then brake is soft\n", "t.fll:20:27: expected ')', got 'then'"},
        {head + "  rule: if speed is very slow then brake is soft\n",
         "t.fll:20:21: unsupported hedge 'very' (only 'not' is supported)"},
        {head + "  rule: if speed is slow then brake is soft soft\n", "t.fll:20:45: expected the end of the rule, got 'soft'"},
        // Terms.
        {fll_head_with("Triangle 0 0 50", "Triangel 0 0 50"),
         "t.fll:6:14: unsupported term class 'Triangel' (expected Triangle, Trapezoid, Ramp, Rectangle, Gaussian, Sigmoid, "
         "Bell, PiShape, SShape, ZShape, SigmoidDifference or Singleton)"},
        {fll_head_with("Triangle 0 0 50", "Triangle 0 50"),
         "t.fll:6:14: term 'slow': Triangle takes 3 parameters (and an optional height), got 2"},
        {fll_head_with("Triangle 0 0 50", "Triangle 0 60 50"),
         "t.fll:6:14: term 'slow': fuzzy triangle: expected vertices a <= b <= c"},
        {fll_head_with("Triangle 0 0 50", "Triangle 0 0 50 1.5"),
         "t.fll:6:14: term 'slow': fuzzy membership function: height must be in [0, 1]"},
        // Operators.
        {fll_head_with("  conjunction: Minimum", "  conjunction: none") +
             "  rule: if speed is slow and speed is fast then brake is soft\n",
         "t.fll:20:26: 'and' needs a conjunction in the rule block, which is missing or none"},
        {fll_head_with("  implication: Minimum", "  implication: Maximum") + "  rule: if speed is slow then brake is soft\n",
         "t.fll:18:16: unsupported t-norm 'Maximum' (expected Minimum, AlgebraicProduct or BoundedDifference)"},
        // Keys and sections.
        {"Engine: x\nInputVariable: a\n  colour: red\n",
         "t.fll:3:3: unknown key 'colour' in InputVariable 'a' (expected description, enabled, range, lock-range or term)"},
        {"Engine: x\nInputVariable a\n", "t.fll:2:1: expected 'key: value', got 'InputVariable a'"},
        {"Engine: x\nInputVariable: a\n  term: t Triangle 0 1 2\n  term: t Triangle 0 1 2\n",
         "t.fll:4:9: a second term named 't'"},
        {fll_head_with("  enabled: true", "  enabled: false"),
         "t.fll:3:12: disabled variables are not supported (expected 'enabled: true')"},
        {"", "t.fll: no 'Engine:' found"},
    };
}

}  // namespace vigil_test
