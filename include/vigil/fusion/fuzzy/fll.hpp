// vigil/fusion/fuzzy/fll.hpp — reads and writes rule bases in the FLL language of fuzzylite 6
// (the subset of Mamdani features vigil covers), so a user tunes rules in a text file:
//
//   Engine: risk
//   InputVariable: yaw
//     range: -65 65
//     lock-range: true
//     term: left Sigmoid -15 -0.3
//   OutputVariable: risk
//     range: 0 1
//     aggregation: Maximum
//     defuzzifier: Centroid 100
//     default: nan
//     term: high Triangle 0.5 0.75 1
//   RuleBlock: rules
//     conjunction: Minimum
//     disjunction: Maximum
//     implication: Minimum
//     activation: General
//     rule: if yaw is left and angle is not same_lane then risk is high with 0.8
//
// Supported: terms Triangle, Trapezoid, Ramp, Rectangle, Gaussian, Sigmoid, Bell, PiShape, SShape,
// ZShape, SigmoidDifference (each with an optional trailing height) and vigil's Singleton;
// t-norms Minimum, AlgebraicProduct, BoundedDifference; s-norms Maximum, AlgebraicSum,
// BoundedSum; defuzzifiers Centroid, Bisector, SmallestOfMaximum, LargestOfMaximum,
// MeanOfMaximum with a resolution; activation General; the hedge `not`; `and`, `or`,
// parentheses, `with` weights; numbers, nan, inf, -inf. Anything else is an error naming the
// line, the column and what was expected, e.g.
//   "risk.fll:14:23: unknown term 'lft' of input variable 'yaw' (expected one of: left, centre, right)".
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/fusion/fuzzy/engine.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

namespace detail {

struct fll_token {
    std::string text;
    std::size_t column;  // 1-based
};

class fll_reader {
public:
    fll_reader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

    engine parse() {
        engine e;
        std::size_t pos = 0;
        section current = section::none;
        bool seen_engine = false;
        while (pos <= text_.size()) {
            std::size_t end = text_.find('\n', pos);
            if (end == std::string_view::npos) end = text_.size();
            std::string_view line = text_.substr(pos, end - pos);
            ++line_no_;
            pos = end + 1;
            if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            const std::size_t first = line.find_first_not_of(" \t");
            if (first == std::string_view::npos) continue;
            const std::size_t colon = line.find(':', first);
            if (colon == std::string_view::npos) error(first, "expected 'key: value', got '" + std::string(trim(line)) + "'");
            const std::string key(trim(line.substr(first, colon - first)));
            const std::size_t value_start = colon + 1;
            const std::string_view value = line.substr(value_start);
            const std::size_t value_col = value_start + 1;  // 1-based column of value[0]
            if (key == "Engine") {
                if (seen_engine) error(first, "a second 'Engine:' section");
                seen_engine = true;
                e.name = std::string(trim(value));
                current = section::engine;
            } else if (key == "InputVariable") {
                e.inputs.push_back({});
                e.inputs.back().name = identifier(value, value_col, "an input variable name");
                e.inputs.back().range_policy = out_of_range::extrapolate;  // fuzzylite's lock-range default: false
                unique_variable(e, e.inputs.back().name, value_col);
                current = section::input;
            } else if (key == "OutputVariable") {
                e.outputs.push_back({});
                e.outputs.back().name = identifier(value, value_col, "an output variable name");
                unique_variable(e, e.outputs.back().name, value_col);
                current = section::output;
            } else if (key == "RuleBlock") {
                e.rule_blocks.push_back({});
                e.rule_blocks.back().name = std::string(trim(value));
                e.rule_blocks.back().has_conjunction = e.rule_blocks.back().has_disjunction = false;
                current = section::rule_block;
            } else if (key == "description") {
                if (current == section::none) error(first, "expected 'Engine:' before 'description:'");
            } else {
                switch (current) {
                    case section::none:
                    case section::engine:
                        error(first, "unexpected key '" + key + "', expected InputVariable:, OutputVariable: or RuleBlock:");
                    case section::input: input_key(e.inputs.back(), key, first, value, value_col); break;
                    case section::output: output_key(e.outputs.back(), key, first, value, value_col); break;
                    case section::rule_block: rule_block_key(e, key, first, value, value_col); break;
                }
            }
            if (end == text_.size()) break;
        }
        line_no_ = 0;
        if (!seen_engine && e.inputs.empty() && e.outputs.empty()) error_at_end("no 'Engine:' found");
        // Rules may name variables declared after them in fuzzylite files: resolve now.
        for (const auto& p : pending_) resolve_rule(e, p);
        if (e.inputs.empty()) error_at_end("the engine has no InputVariable");
        if (e.outputs.empty()) error_at_end("the engine has no OutputVariable");
        std::size_t n = 0;
        for (const auto& b : e.rule_blocks) n += b.rules.size();
        if (n == 0) error_at_end("the rule base is empty: expected at least one 'rule:' in a RuleBlock");
        try {
            e.validate();
        } catch (const vigil::error& ex) {
            error_at_end(ex.what());
        }
        return e;
    }

private:
    enum class section { none, engine, input, output, rule_block };
    struct pending_rule {
        std::size_t block, line;
        std::vector<fll_token> tokens;
    };

    std::string_view text_;
    std::string source_;
    std::size_t line_no_ = 0;
    std::vector<pending_rule> pending_;

    [[noreturn]] void error(std::size_t zero_based_col, const std::string& what) const {
        fail(source_ + ":" + std::to_string(line_no_) + ":" + std::to_string(zero_based_col + 1) + ": " + what);
    }
    [[noreturn]] void error_col(std::size_t line, std::size_t col, const std::string& what) const {
        fail(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
    }
    [[noreturn]] void error_at_end(const std::string& what) const { fail(source_ + ": " + what); }

    static std::string_view trim_left(std::string_view s) {
        const auto b = s.find_first_not_of(" \t");
        return b == std::string_view::npos ? std::string_view{} : s.substr(b);
    }
    static std::string_view trim(std::string_view s) {
        s = trim_left(s);
        const auto e = s.find_last_not_of(" \t");
        return e == std::string_view::npos ? std::string_view{} : s.substr(0, e + 1);
    }
    static std::vector<fll_token> split(std::string_view s, std::size_t col0, bool parens = false) {
        std::vector<fll_token> out;
        std::size_t i = 0;
        while (i < s.size()) {
            if (s[i] == ' ' || s[i] == '\t') {
                ++i;
                continue;
            }
            if (parens && (s[i] == '(' || s[i] == ')')) {
                out.push_back({std::string(1, s[i]), col0 + i});
                ++i;
                continue;
            }
            std::size_t j = i;
            while (j < s.size() && s[j] != ' ' && s[j] != '\t' && !(parens && (s[j] == '(' || s[j] == ')'))) ++j;
            out.push_back({std::string(s.substr(i, j - i)), col0 + i});
            i = j;
        }
        return out;
    }
    std::string identifier(std::string_view value, std::size_t col, const char* what) const {
        const auto t = split(value, col);
        if (t.size() != 1) error(col - 1, std::string("expected ") + what + " (one word), got '" + std::string(trim(value)) + "'");
        for (char c : t[0].text)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'))
                error(t[0].column - 1, std::string("expected ") + what + " of letters, digits and '_', got '" + t[0].text + "'");
        return t[0].text;
    }
    void unique_variable(const engine& e, const std::string& n, std::size_t col) const {
        std::size_t count = 0;
        for (const auto& v : e.inputs) count += v.name == n;
        for (const auto& v : e.outputs) count += v.name == n;
        if (count > 1) error(col - 1, "a second variable named '" + n + "'");
    }
    double number(const fll_token& t) const {
        const std::string& s = t.text;
        if (s == "nan" || s == "NaN") return nan;
        if (s == "inf" || s == "+inf") return inf;
        if (s == "-inf") return -inf;
        double v = 0;
        const char* b = s.data();
        const char* e = s.data() + s.size();
        if (b != e && *b == '+') ++b;
        const auto r = std::from_chars(b, e, v);
        if (r.ec != std::errc{} || r.ptr != e) error(t.column - 1, "expected a number, got '" + s + "'");
        return v;
    }
    bool boolean(const fll_token& t) const {
        if (t.text == "true") return true;
        if (t.text == "false") return false;
        error(t.column - 1, "expected true or false, got '" + t.text + "'");
    }
    std::vector<fll_token> values(std::string_view value, std::size_t col, std::size_t expected_min,
                                  std::size_t expected_max, const std::string& what) const {
        auto t = split(value, col);
        if (t.size() < expected_min || t.size() > expected_max)
            error(col - 1, "expected " + what + ", got '" + std::string(trim(value)) + "'");
        return t;
    }
    void range(std::string_view value, std::size_t col, double& lo, double& hi) const {
        const auto t = values(value, col, 2, 2, "two numbers 'minimum maximum'");
        lo = number(t[0]);
        hi = number(t[1]);
        if (!is_finite(lo) || !is_finite(hi) || !(lo < hi))
            error(t[0].column - 1, "expected a finite range with minimum < maximum");
    }
    void enabled(std::string_view value, std::size_t col) const {
        const auto t = values(value, col, 1, 1, "true or false");
        if (!boolean(t[0])) error(t[0].column - 1, "disabled variables are not supported (expected 'enabled: true')");
    }
    named_term parse_term(std::string_view value, std::size_t col, const std::vector<named_term>& existing) const {
        const auto t = split(value, col);
        if (t.size() < 2) error(col - 1, "expected 'term: name Class parameters...'");
        named_term nt;
        nt.name = t[0].text;
        for (const auto& other : existing)
            if (other.name == nt.name) error(t[0].column - 1, "a second term named '" + nt.name + "'");
        const std::string& cls = t[1].text;
        struct kind_info {
            const char* name;
            int count;
        };
        static constexpr kind_info kinds[] = {{"Triangle", 3}, {"Trapezoid", 4}, {"Ramp", 2},          {"Rectangle", 2},
                                              {"Gaussian", 2}, {"Sigmoid", 2},   {"Bell", 3},          {"PiShape", 4},
                                              {"SShape", 2},   {"ZShape", 2},    {"SigmoidDifference", 4}, {"Singleton", 1}};
        int count = -1;
        for (const auto& k : kinds)
            if (cls == k.name) count = k.count;
        if (count < 0)
            error(t[1].column - 1, "unsupported term class '" + cls +
                                       "' (expected Triangle, Trapezoid, Ramp, Rectangle, Gaussian, Sigmoid, Bell, PiShape, "
                                       "SShape, ZShape, SigmoidDifference or Singleton)");
        const std::size_t n = t.size() - 2;
        if (n != static_cast<std::size_t>(count) && n != static_cast<std::size_t>(count) + 1)
            error(t[1].column - 1, "term '" + nt.name + "': " + cls + " takes " + std::to_string(count) +
                                       " parameters (and an optional height), got " + std::to_string(n));
        double p[5] = {0, 0, 0, 0, 1};
        for (std::size_t i = 0; i < n; ++i) p[i] = number(t[2 + i]);
        const double h = n > static_cast<std::size_t>(count) ? p[count] : 1.0;
        try {
            if (cls == "Triangle") nt.function = triangle(p[0], p[1], p[2], h);
            else if (cls == "Trapezoid") nt.function = trapezoid(p[0], p[1], p[2], p[3], h);
            else if (cls == "Ramp") nt.function = ramp(p[0], p[1], h);
            else if (cls == "Rectangle") nt.function = rectangle(p[0], p[1], h);
            else if (cls == "Gaussian") nt.function = gaussian(p[0], p[1], h);
            else if (cls == "Sigmoid") nt.function = sigmoid(p[0], p[1], h);
            else if (cls == "Bell") nt.function = bell(p[0], p[1], p[2], h);
            else if (cls == "PiShape") nt.function = pi_shape(p[0], p[1], p[2], p[3], h);
            else if (cls == "SShape") nt.function = s_shape(p[0], p[1], h);
            else if (cls == "ZShape") nt.function = z_shape(p[0], p[1], h);
            else if (cls == "SigmoidDifference") nt.function = sigmoid_difference(p[0], p[1], p[2], p[3], h);
            else nt.function = singleton(p[0], h);
        } catch (const vigil::error& ex) {
            error(t[1].column - 1, "term '" + nt.name + "': " + ex.what());
        }
        return nt;
    }
    void input_key(input_spec& v, const std::string& key, std::size_t kcol, std::string_view value, std::size_t col) const {
        if (key == "enabled") enabled(value, col);
        else if (key == "range") range(value, col, v.minimum, v.maximum);
        else if (key == "lock-range") {
            const auto t = values(value, col, 1, 1, "true or false");
            v.range_policy = boolean(t[0]) ? out_of_range::clamp : out_of_range::extrapolate;
        } else if (key == "term") v.terms.push_back(parse_term(value, col, v.terms));
        else error(kcol, "unknown key '" + key + "' in InputVariable '" + v.name +
                              "' (expected description, enabled, range, lock-range or term)");
    }
    void output_key(output_spec& v, const std::string& key, std::size_t kcol, std::string_view value, std::size_t col) const {
        if (key == "enabled") enabled(value, col);
        else if (key == "range") range(value, col, v.minimum, v.maximum);
        else if (key == "lock-range") v.settings.lock_range = boolean(values(value, col, 1, 1, "true or false")[0]);
        else if (key == "lock-previous") v.settings.lock_previous = boolean(values(value, col, 1, 1, "true or false")[0]);
        else if (key == "default") v.settings.default_value = number(values(value, col, 1, 1, "a number or nan")[0]);
        else if (key == "aggregation" || key == "accumulation") {
            const auto t = values(value, col, 1, 1, "an s-norm");
            v.settings.aggregation = snorm(t[0]);
        } else if (key == "defuzzifier") {
            const auto t = values(value, col, 1, 2, "'Defuzzifier resolution'");
            const std::string& n = t[0].text;
            defuzzifier d;
            if (n == "Centroid") d.kind = defuzzifier_kind::centroid;
            else if (n == "Bisector") d.kind = defuzzifier_kind::bisector;
            else if (n == "SmallestOfMaximum") d.kind = defuzzifier_kind::smallest_of_maximum;
            else if (n == "LargestOfMaximum") d.kind = defuzzifier_kind::largest_of_maximum;
            else if (n == "MeanOfMaximum") d.kind = defuzzifier_kind::mean_of_maximum;
            else
                error(t[0].column - 1, "unsupported defuzzifier '" + n +
                                           "' (expected Centroid, Bisector, SmallestOfMaximum, LargestOfMaximum or MeanOfMaximum)");
            if (t.size() == 2) {
                const double r = number(t[1]);
                if (!(r >= 1 && r <= 1e8) || r != std::floor(r))
                    error(t[1].column - 1, "expected a whole resolution >= 1, got '" + t[1].text + "'");
                d.resolution = static_cast<int>(r);
            }
            v.settings.defuzzification = d;
        } else if (key == "term") v.terms.push_back(parse_term(value, col, v.terms));
        else error(kcol, "unknown key '" + key + "' in OutputVariable '" + v.name +
                              "' (expected description, enabled, range, lock-range, aggregation, defuzzifier, default, "
                              "lock-previous or term)");
    }
    t_norm tnorm(const fll_token& t) const {
        if (t.text == "Minimum") return t_norm::minimum;
        if (t.text == "AlgebraicProduct") return t_norm::algebraic_product;
        if (t.text == "BoundedDifference") return t_norm::bounded_difference;
        error(t.column - 1, "unsupported t-norm '" + t.text + "' (expected Minimum, AlgebraicProduct or BoundedDifference)");
    }
    s_norm snorm(const fll_token& t) const {
        if (t.text == "Maximum") return s_norm::maximum;
        if (t.text == "AlgebraicSum") return s_norm::algebraic_sum;
        if (t.text == "BoundedSum") return s_norm::bounded_sum;
        error(t.column - 1, "unsupported s-norm '" + t.text + "' (expected Maximum, AlgebraicSum or BoundedSum)");
    }
    void rule_block_key(engine& e, const std::string& key, std::size_t kcol, std::string_view value, std::size_t col) {
        auto& b = e.rule_blocks.back();
        if (key == "enabled") {
            if (!boolean(values(value, col, 1, 1, "true or false")[0])) disabled_blocks_.push_back(e.rule_blocks.size() - 1);
        } else if (key == "conjunction" || key == "disjunction" || key == "implication") {
            const auto t = values(value, col, 1, 1, key == "disjunction" ? "an s-norm or none" : "a t-norm or none");
            if (t[0].text == "none") {
                if (key == "implication") error(t[0].column - 1, "a Mamdani rule block needs an implication, got none");
                return;
            }
            if (key == "conjunction") {
                b.operators.conjunction = tnorm(t[0]);
                b.has_conjunction = true;
            } else if (key == "disjunction") {
                b.operators.disjunction = snorm(t[0]);
                b.has_disjunction = true;
            } else {
                b.operators.implication = tnorm(t[0]);
            }
        } else if (key == "activation") {
            const auto t = values(value, col, 1, 1, "an activation method");
            if (t[0].text != "General")
                error(t[0].column - 1, "unsupported activation '" + t[0].text + "' (expected General)");
        } else if (key == "rule") {
            pending_.push_back({e.rule_blocks.size() - 1, line_no_, split(value, col, true)});
        } else {
            error(kcol, "unknown key '" + key + "' in RuleBlock (expected description, enabled, conjunction, "
                        "disjunction, implication, activation or rule)");
        }
    }

    // Rule grammar (fuzzylite's): if <or> then <var> is <term> {and <var> is <term>} [with <w>]
    //   <or> := <and> {or <and>};  <and> := <primary> {and <primary>};
    //   <primary> := ( <or> ) | <var> is {not} <term>
    struct rule_parser {
        const fll_reader& reader;
        const engine& e;
        const pending_rule& p;
        std::size_t i = 0;
        rule_spec out;

        const fll_token* peek() const { return i < p.tokens.size() ? &p.tokens[i] : nullptr; }
        [[noreturn]] void expected(const std::string& what) const {
            if (const auto* t = peek()) reader.error_col(p.line, t->column, "expected " + what + ", got '" + t->text + "'");
            const std::size_t col = p.tokens.empty() ? 1 : p.tokens.back().column + p.tokens.back().text.size();
            reader.error_col(p.line, col, "expected " + what + ", got the end of the rule");
        }
        bool accept(const char* word) {
            if (const auto* t = peek(); t && t->text == word) {
                ++i;
                return true;
            }
            return false;
        }
        void expect(const char* word) {
            if (!accept(word)) expected(std::string("'") + word + "'");
        }
        bool operator_word(const char* word, bool available, const char* what) {
            const auto* t = peek();
            if (!t || t->text != word) return false;
            if (!available)
                reader.error_col(p.line, t->column, std::string("'") + word + "' needs " + what +
                                                        " in the rule block, which is missing or none");
            ++i;
            return true;
        }
        void parse_or() {
            parse_and();
            while (operator_word("or", e.rule_blocks[p.block].has_disjunction, "a disjunction")) {
                parse_and();
                out.antecedent.push_back({rule_spec::op::disjunction, 0, 0});
            }
        }
        void parse_and() {
            parse_primary();
            while (operator_word("and", e.rule_blocks[p.block].has_conjunction, "a conjunction")) {
                parse_primary();
                out.antecedent.push_back({rule_spec::op::conjunction, 0, 0});
            }
        }
        void parse_primary() {
            if (accept("(")) {
                parse_or();
                expect(")");
                return;
            }
            const auto* vt = peek();
            if (!vt || vt->text == "then" || vt->text == ")") expected("an input variable name");
            std::size_t v = e.inputs.size();
            for (std::size_t k = 0; k < e.inputs.size(); ++k)
                if (e.inputs[k].name == vt->text) v = k;
            if (v == e.inputs.size()) {
                for (const auto& o : e.outputs)
                    if (o.name == vt->text)
                        reader.error_col(p.line, vt->column, "'" + vt->text + "' is an output variable; antecedents name input variables");
                reader.error_col(p.line, vt->column, "unknown variable '" + vt->text + "' (expected an input variable: " + names(e.inputs) + ")");
            }
            ++i;
            expect("is");
            std::size_t negations = 0;
            while (accept("not")) ++negations;
            if (const auto* h = peek(); h && (h->text == "very" || h->text == "somewhat" || h->text == "extremely" ||
                                              h->text == "seldom" || h->text == "any"))
                reader.error_col(p.line, h->column, "unsupported hedge '" + h->text + "' (only 'not' is supported)");
            out.antecedent.push_back({rule_spec::op::proposition, v, term_index(e.inputs[v], "input")});
            for (std::size_t k = 0; k < negations; ++k) out.antecedent.push_back({rule_spec::op::negate, 0, 0});
        }
        template <class Variable>
        std::size_t term_index(const Variable& var, const char* kind) {
            const auto* tt = peek();
            if (!tt) expected("a term of " + std::string(kind) + " variable '" + var.name + "'");
            for (std::size_t k = 0; k < var.terms.size(); ++k)
                if (var.terms[k].name == tt->text) {
                    ++i;
                    return k;
                }
            std::string list;
            for (const auto& t : var.terms) list += (list.empty() ? "" : ", ") + t.name;
            reader.error_col(p.line, tt->column, "unknown term '" + tt->text + "' of " + kind + " variable '" + var.name +
                                                     "' (expected one of: " + list + ")");
        }
        template <class Vs>
        static std::string names(const Vs& vs) {
            std::string list;
            for (const auto& v : vs) list += (list.empty() ? "" : ", ") + v.name;
            return list;
        }
        void parse_consequent() {
            do {
                const auto* vt = peek();
                if (!vt) expected("an output variable name");
                std::size_t v = e.outputs.size();
                for (std::size_t k = 0; k < e.outputs.size(); ++k)
                    if (e.outputs[k].name == vt->text) v = k;
                if (v == e.outputs.size())
                    reader.error_col(p.line, vt->column, "unknown output variable '" + vt->text + "' (expected one of: " + names(e.outputs) + ")");
                ++i;
                expect("is");
                if (const auto* h = peek(); h && h->text == "not")
                    reader.error_col(p.line, h->column, "hedges are not supported in consequents");
                out.consequents.push_back({v, term_index(e.outputs[v], "output")});
            } while (accept("and"));
        }
        rule_spec parse() {
            expect("if");
            parse_or();
            expect("then");
            parse_consequent();
            if (accept("with")) {
                const auto* wt = peek();
                if (!wt) expected("a weight in [0, 1]");
                const double w = reader.number(*wt);
                if (!(w >= 0 && w <= 1)) reader.error_col(p.line, wt->column, "expected a weight in [0, 1], got '" + wt->text + "'");
                out.weight = w;
                ++i;
            }
            if (peek()) expected("the end of the rule");
            return out;
        }
    };
    void resolve_rule(engine& e, const pending_rule& p) {
        // number() reports column-1 relative to line_no_: set the line for its messages.
        line_no_ = p.line;
        rule_parser rp{*this, e, p, 0, {}};
        auto r = rp.parse();
        bool disabled = false;
        for (auto b : disabled_blocks_) disabled |= b == p.block;
        if (!disabled) e.rule_blocks[p.block].rules.push_back(std::move(r));
    }
    std::vector<std::size_t> disabled_blocks_;
};

}  // namespace detail

/// Parses FLL text; `source` names it in error messages ("<file>:<line>:<column>: ...").
inline engine parse_fll(std::string_view text, std::string source = "fll") {
    return detail::fll_reader(text, std::move(source)).parse();
}

/// Reads an FLL file.
inline engine load_fll(const std::string& path) {
    return parse_fll(read_file(path, "load_fll"), path);
}

namespace detail {
inline std::string fll_number(double v) {
    if (v != v) return "nan";
    if (v == inf) return "inf";
    if (v == -inf) return "-inf";
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
inline std::string fll_term(const named_term& t, bool singleton_as_triangle) {
    const auto& f = t.function;
    if (f.kind == shape::singleton && singleton_as_triangle) {
        const std::string v = fll_number(f.p[0]);
        return "  term: " + t.name + " Triangle " + v + " " + v + " " + v +
               (f.height != 1.0 ? " " + fll_number(f.height) : std::string()) + "\n";
    }
    std::string s = "  term: " + t.name + " " + std::string(fll_name(f.kind));
    if (f.kind == shape::left_trapezoid) s += " " + fll_number(f.p[1]) + " " + fll_number(f.p[0]);  // Ramp foot plateau
    else
        for (int i = 0; i < f.parameter_count(); ++i) s += " " + fll_number(f.p[i]);
    if (f.height != 1.0) s += " " + fll_number(f.height);
    return s + "\n";
}
}  // namespace detail

/// The text of one rule in FLL syntax (full parentheses around every and/or).
inline std::string rule_text(const engine& e, const rule_spec& r) {
    std::vector<std::string> stack;
    for (const auto& n : r.antecedent) {
        switch (n.kind) {
            case rule_spec::op::proposition:
                stack.push_back(e.inputs[n.variable].name + " is " + e.inputs[n.variable].terms[n.term].name);
                break;
            case rule_spec::op::negate: {
                auto& top = stack.back();
                const auto is = top.find(" is ");
                if (top.front() == '(' || is == std::string::npos)
                    fail("rule_text: FLL can negate only a proposition ('x is not t'), not a compound expression");
                top.insert(is + 4, "not ");
                break;
            }
            case rule_spec::op::conjunction:
            case rule_spec::op::disjunction: {
                std::string rhs = std::move(stack.back());
                stack.pop_back();
                stack.back() = "(" + stack.back() + (n.kind == rule_spec::op::conjunction ? " and " : " or ") + rhs + ")";
                break;
            }
        }
    }
    std::string text = "if " + (stack.empty() ? std::string() : stack.back()) + " then ";
    for (std::size_t k = 0; k < r.consequents.size(); ++k) {
        const auto& c = r.consequents[k];
        text += (k ? " and " : "") + e.outputs[c.output].name + " is " + e.outputs[c.output].terms[c.term].name;
    }
    if (r.weight != 1.0) text += " with " + detail::fll_number(r.weight);
    return text;
}

/// Writes the engine in FLL (numbers in shortest round-trip form), loadable by parse_fll and by
/// fuzzylite 6. fuzzylite has no Singleton: with singleton_as_triangle, singletons are written as
/// fuzzylite's nearest term "Triangle v v v" (1 within 1e-6 of v instead of exactly at v).
inline std::string to_fll(const engine& e, bool singleton_as_triangle = false) {
    std::string s = "Engine: " + (e.name.empty() ? std::string("engine") : e.name) + "\n";
    for (const auto& v : e.inputs) {
        s += "InputVariable: " + v.name + "\n  enabled: true\n  range: " + detail::fll_number(v.minimum) + " " +
             detail::fll_number(v.maximum) + "\n";
        if (v.range_policy == out_of_range::error)
            fail("to_fll: input '" + v.name + "' uses out_of_range::error, which FLL cannot express");
        s += std::string("  lock-range: ") + (v.range_policy == out_of_range::clamp ? "true" : "false") + "\n";
        for (const auto& t : v.terms) s += detail::fll_term(t, singleton_as_triangle);
    }
    for (const auto& v : e.outputs) {
        const auto& st = v.settings;
        s += "OutputVariable: " + v.name + "\n  enabled: true\n  range: " + detail::fll_number(v.minimum) + " " +
             detail::fll_number(v.maximum) + "\n";
        s += std::string("  lock-range: ") + (st.lock_range ? "true" : "false") + "\n";
        s += "  aggregation: " + std::string(fll_name(st.aggregation)) + "\n";
        s += "  defuzzifier: " + std::string(fll_name(st.defuzzification.kind)) + " " +
             std::to_string(st.defuzzification.resolution) + "\n";
        s += "  default: " + detail::fll_number(st.default_value) + "\n";
        s += std::string("  lock-previous: ") + (st.lock_previous ? "true" : "false") + "\n";
        for (const auto& t : v.terms) s += detail::fll_term(t, singleton_as_triangle);
    }
    for (const auto& b : e.rule_blocks) {
        s += "RuleBlock: " + (b.name.empty() ? std::string("rules") : b.name) + "\n  enabled: true\n";
        s += "  conjunction: " + (b.has_conjunction ? std::string(fll_name(b.operators.conjunction)) : "none") + "\n";
        s += "  disjunction: " + (b.has_disjunction ? std::string(fll_name(b.operators.disjunction)) : "none") + "\n";
        s += "  implication: " + std::string(fll_name(b.operators.implication)) + "\n  activation: General\n";
        for (const auto& r : b.rules) s += "  rule: " + rule_text(e, r) + "\n";
    }
    return s;
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
