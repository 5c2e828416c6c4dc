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
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/fusion/fuzzy/detail/messages.hpp"
#include "vigil/fusion/fuzzy/engine.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

namespace detail {

struct fll_token {
    std::string text;
    std::size_t column;  // 1-based
};

/// The FLL reader. Every step returns a result and the first error returns from parse(), so it
/// works the same with and without exceptions; the messages name source, line and column.
class fll_reader {
public:
    fll_reader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

    result<engine> parse() {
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
            if (colon == std::string_view::npos)
                return error_here(first, "expected 'key: value', got '" + std::string(trim(line)) + "'");
            const std::string key(trim(line.substr(first, colon - first)));
            const std::size_t value_start = colon + 1;
            const std::string_view value = line.substr(value_start);
            const std::size_t value_col = value_start + 1;  // 1-based column of value[0]
            result<void> done;
            if (key == "Engine") {
                if (seen_engine) return error_here(first, "a second 'Engine:' section");
                seen_engine = true;
                e.name = std::string(trim(value));
                current = section::engine;
            } else if (key == "InputVariable") {
                e.inputs.push_back({});
                e.inputs.back().range_policy = out_of_range::extrapolate;  // fuzzylite's lock-range default: false
                done = variable_name(e, e.inputs.back().name, value, value_col, "an input variable name");
                current = section::input;
            } else if (key == "OutputVariable") {
                e.outputs.push_back({});
                done = variable_name(e, e.outputs.back().name, value, value_col, "an output variable name");
                current = section::output;
            } else if (key == "RuleBlock") {
                e.rule_blocks.push_back({});
                e.rule_blocks.back().name = std::string(trim(value));
                e.rule_blocks.back().has_conjunction = e.rule_blocks.back().has_disjunction = false;
                current = section::rule_block;
            } else if (key == "description") {
                if (current == section::none) return error_here(first, "expected 'Engine:' before 'description:'");
            } else {
                switch (current) {
                    case section::none:
                    case section::engine:
                        return error_here(first, "unexpected key '" + key + "', expected InputVariable:, OutputVariable: or RuleBlock:");
                    case section::input: done = input_key(e.inputs.back(), key, first, value, value_col); break;
                    case section::output: done = output_key(e.outputs.back(), key, first, value, value_col); break;
                    case section::rule_block: done = rule_block_key(e, key, first, value, value_col); break;
                }
            }
            if (!done) return done.error();
            if (end == text_.size()) break;
        }
        line_no_ = 0;
        if (!seen_engine && e.inputs.empty() && e.outputs.empty()) return error_at_end("no 'Engine:' found");
        // Rules may name variables declared after them in fuzzylite files: resolve now.
        for (const auto& p : pending_)
            if (auto resolved = resolve_rule(e, p); !resolved) return resolved.error();
        if (e.inputs.empty()) return error_at_end("the engine has no InputVariable");
        if (e.outputs.empty()) return error_at_end("the engine has no OutputVariable");
        std::size_t n = 0;
        for (const auto& b : e.rule_blocks) n += b.rules.size();
        if (n == 0) return error_at_end("the rule base is empty: expected at least one 'rule:' in a RuleBlock");
        if (auto valid = e.try_validate(); !valid) return error_at_end(valid.message());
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
    std::vector<std::size_t> disabled_blocks_;

    vigil::error error_at(std::size_t line, std::size_t col, const std::string& what) const {
        return vigil::error(source_ + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
    }
    /// An error on the current line at a 0-based column.
    vigil::error error_here(std::size_t zero_based_col, const std::string& what) const {
        return error_at(line_no_, zero_based_col + 1, what);
    }
    vigil::error error_at_end(const std::string& what) const { return vigil::error(source_ + ": " + what); }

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
    /// Reads the name of the variable just added to `e` into `name`: one word, unique in `e`.
    result<void> variable_name(const engine& e, std::string& name, std::string_view value, std::size_t col,
                               const char* what) const {
        const auto t = split(value, col);
        if (t.size() != 1)
            return error_here(col - 1, std::string("expected ") + what + " (one word), got '" + std::string(trim(value)) + "'");
        for (char c : t[0].text)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'))
                return error_here(t[0].column - 1,
                                  std::string("expected ") + what + " of letters, digits and '_', got '" + t[0].text + "'");
        std::size_t count = 0;
        for (const auto& v : e.inputs) count += v.name == t[0].text;
        for (const auto& v : e.outputs) count += v.name == t[0].text;
        if (count > 0) return error_here(col - 1, "a second variable named '" + t[0].text + "'");
        name = t[0].text;
        return {};
    }
    result<double> number(const fll_token& t) const {
        const std::string& s = t.text;
        if (s == "nan" || s == "NaN") return nan;
        if (s == "inf" || s == "+inf") return inf;
        if (s == "-inf") return -inf;
        double v = 0;
        const char* b = s.data();
        const char* e = s.data() + s.size();
        if (b != e && *b == '+') ++b;
        const auto r = std::from_chars(b, e, v);
        if (r.ec != std::errc{} || r.ptr != e) return error_here(t.column - 1, "expected a number, got '" + s + "'");
        return v;
    }
    result<std::vector<fll_token>> values(std::string_view value, std::size_t col, std::size_t expected_min,
                                          std::size_t expected_max, const std::string& what) const {
        auto t = split(value, col);
        if (t.size() < expected_min || t.size() > expected_max)
            return error_here(col - 1, "expected " + what + ", got '" + std::string(trim(value)) + "'");
        return t;
    }
    /// The one word of a value such as "conjunction: Minimum".
    result<fll_token> word(std::string_view value, std::size_t col, const std::string& what) const {
        auto t = values(value, col, 1, 1, what);
        if (!t) return t.error();
        return std::move(t->front());
    }
    result<bool> boolean(const fll_token& t) const {
        if (t.text == "true") return true;
        if (t.text == "false") return false;
        return error_here(t.column - 1, "expected true or false, got '" + t.text + "'");
    }
    /// A value "true" or "false".
    result<bool> flag(std::string_view value, std::size_t col) const {
        const auto t = word(value, col, "true or false");
        if (!t) return t.error();
        return boolean(*t);
    }
    result<void> range(std::string_view value, std::size_t col, double& lo, double& hi) const {
        const auto t = values(value, col, 2, 2, "two numbers 'minimum maximum'");
        if (!t) return t.error();
        const auto a = number((*t)[0]);
        if (!a) return a.error();
        const auto b = number((*t)[1]);
        if (!b) return b.error();
        if (!is_finite(*a) || !is_finite(*b) || !(*a < *b))
            return error_here((*t)[0].column - 1, "expected a finite range with minimum < maximum");
        lo = *a;
        hi = *b;
        return {};
    }
    result<void> enabled(std::string_view value, std::size_t col) const {
        const auto t = word(value, col, "true or false");
        if (!t) return t.error();
        const auto on = boolean(*t);
        if (!on) return on.error();
        if (!*on) return error_here(t->column - 1, "disabled variables are not supported (expected 'enabled: true')");
        return {};
    }
    result<named_term> parse_term(std::string_view value, std::size_t col, const std::vector<named_term>& existing) const {
        const auto t = split(value, col);
        if (t.size() < 2) return error_here(col - 1, "expected 'term: name Class parameters...'");
        named_term nt;
        nt.name = t[0].text;
        for (const auto& other : existing)
            if (other.name == nt.name) return error_here(t[0].column - 1, "a second term named '" + nt.name + "'");
        const std::string& cls = t[1].text;
        struct kind_info {
            const char* name;
            shape kind;
            int count;
        };
        static constexpr kind_info kinds[] = {
            {"Triangle", shape::triangle, 3},   {"Trapezoid", shape::trapezoid, 4}, {"Ramp", shape::ramp, 2},
            {"Rectangle", shape::rectangle, 2}, {"Gaussian", shape::gaussian, 2},   {"Sigmoid", shape::sigmoid, 2},
            {"Bell", shape::bell, 3},           {"PiShape", shape::pi_shape, 4},    {"SShape", shape::s_shape, 2},
            {"ZShape", shape::z_shape, 2},      {"SigmoidDifference", shape::sigmoid_difference, 4},
            {"Singleton", shape::singleton, 1}};
        const kind_info* kind = nullptr;
        for (const auto& k : kinds)
            if (cls == k.name) kind = &k;
        if (!kind)
            return error_here(t[1].column - 1, "unsupported term class '" + cls +
                                                   "' (expected Triangle, Trapezoid, Ramp, Rectangle, Gaussian, Sigmoid, Bell, "
                                                   "PiShape, SShape, ZShape, SigmoidDifference or Singleton)");
        const std::size_t count = static_cast<std::size_t>(kind->count), n = t.size() - 2;
        if (n != count && n != count + 1)
            return error_here(t[1].column - 1, "term '" + nt.name + "': " + cls + " takes " + std::to_string(count) +
                                                   " parameters (and an optional height), got " + std::to_string(n));
        // The shape's parameters, 0 where it has fewer than four (as the factories store them).
        nt.function = {kind->kind, {0, 0, 0, 0}, 1.0};
        for (std::size_t i = 0; i < n; ++i) {
            const auto v = number(t[2 + i]);
            if (!v) return v.error();
            (i < count ? nt.function.p[i] : nt.function.height) = *v;
        }
        // The factories' own check (membership.hpp), reported here with the term and its position.
        if (const char* why = parameter_error(nt.function)) return error_here(t[1].column - 1, "term '" + nt.name + "': " + why);
        return nt;
    }
    result<void> input_key(input_spec& v, const std::string& key, std::size_t kcol, std::string_view value,
                           std::size_t col) const {
        if (key == "enabled") return enabled(value, col);
        if (key == "range") return range(value, col, v.minimum, v.maximum);
        if (key == "lock-range") {
            const auto lock = flag(value, col);
            if (!lock) return lock.error();
            v.range_policy = *lock ? out_of_range::clamp : out_of_range::extrapolate;
            return {};
        }
        if (key == "term") return add_term(v.terms, value, col);
        return error_here(kcol, "unknown key '" + key + "' in InputVariable '" + v.name +
                                    "' (expected description, enabled, range, lock-range or term)");
    }
    result<void> add_term(std::vector<named_term>& terms, std::string_view value, std::size_t col) const {
        auto t = parse_term(value, col, terms);
        if (!t) return t.error();
        terms.push_back(std::move(*t));
        return {};
    }
    /// Reads a flag into `target`.
    result<void> set_flag(bool& target, std::string_view value, std::size_t col) const {
        const auto f = flag(value, col);
        if (!f) return f.error();
        target = *f;
        return {};
    }
    result<void> output_key(output_spec& v, const std::string& key, std::size_t kcol, std::string_view value,
                            std::size_t col) const {
        if (key == "enabled") return enabled(value, col);
        if (key == "range") return range(value, col, v.minimum, v.maximum);
        if (key == "lock-range") return set_flag(v.settings.lock_range, value, col);
        if (key == "lock-previous") return set_flag(v.settings.lock_previous, value, col);
        if (key == "default") {
            const auto t = word(value, col, "a number or nan");
            if (!t) return t.error();
            const auto d = number(*t);
            if (!d) return d.error();
            v.settings.default_value = *d;
            return {};
        }
        if (key == "aggregation" || key == "accumulation") {
            const auto t = word(value, col, "an s-norm");
            if (!t) return t.error();
            const auto a = snorm(*t);
            if (!a) return a.error();
            v.settings.aggregation = *a;
            return {};
        }
        if (key == "defuzzifier") return defuzzifier_key(v.settings.defuzzification, value, col);
        if (key == "term") return add_term(v.terms, value, col);
        return error_here(kcol, "unknown key '" + key + "' in OutputVariable '" + v.name +
                                    "' (expected description, enabled, range, lock-range, aggregation, defuzzifier, "
                                    "default, lock-previous or term)");
    }
    result<void> defuzzifier_key(defuzzifier& out, std::string_view value, std::size_t col) const {
        const auto t = values(value, col, 1, 2, "'Defuzzifier resolution'");
        if (!t) return t.error();
        const std::string& n = (*t)[0].text;
        defuzzifier d;
        if (n == "Centroid") d.kind = defuzzifier_kind::centroid;
        else if (n == "Bisector") d.kind = defuzzifier_kind::bisector;
        else if (n == "SmallestOfMaximum") d.kind = defuzzifier_kind::smallest_of_maximum;
        else if (n == "LargestOfMaximum") d.kind = defuzzifier_kind::largest_of_maximum;
        else if (n == "MeanOfMaximum") d.kind = defuzzifier_kind::mean_of_maximum;
        else
            return error_here((*t)[0].column - 1, "unsupported defuzzifier '" + n +
                                                      "' (expected Centroid, Bisector, SmallestOfMaximum, "
                                                      "LargestOfMaximum or MeanOfMaximum)");
        if (t->size() == 2) {
            const auto r = number((*t)[1]);
            if (!r) return r.error();
            if (!(*r >= 1 && *r <= 1e8) || *r != std::floor(*r))
                return error_here((*t)[1].column - 1, "expected a whole resolution >= 1, got '" + (*t)[1].text + "'");
            d.resolution = static_cast<int>(*r);
        }
        out = d;
        return {};
    }
    result<t_norm> tnorm(const fll_token& t) const {
        if (t.text == "Minimum") return t_norm::minimum;
        if (t.text == "AlgebraicProduct") return t_norm::algebraic_product;
        if (t.text == "BoundedDifference") return t_norm::bounded_difference;
        return error_here(t.column - 1, "unsupported t-norm '" + t.text + "' (expected Minimum, AlgebraicProduct or BoundedDifference)");
    }
    result<s_norm> snorm(const fll_token& t) const {
        if (t.text == "Maximum") return s_norm::maximum;
        if (t.text == "AlgebraicSum") return s_norm::algebraic_sum;
        if (t.text == "BoundedSum") return s_norm::bounded_sum;
        return error_here(t.column - 1, "unsupported s-norm '" + t.text + "' (expected Maximum, AlgebraicSum or BoundedSum)");
    }
    result<void> rule_block_key(engine& e, const std::string& key, std::size_t kcol, std::string_view value, std::size_t col) {
        auto& b = e.rule_blocks.back();
        if (key == "enabled") {
            const auto on = flag(value, col);
            if (!on) return on.error();
            if (!*on) disabled_blocks_.push_back(e.rule_blocks.size() - 1);
            return {};
        }
        if (key == "conjunction" || key == "disjunction" || key == "implication") {
            const auto t = word(value, col, key == "disjunction" ? "an s-norm or none" : "a t-norm or none");
            if (!t) return t.error();
            if (t->text == "none") {
                if (key == "implication") return error_here(t->column - 1, "a Mamdani rule block needs an implication, got none");
                return {};
            }
            if (key == "disjunction") {
                const auto d = snorm(*t);
                if (!d) return d.error();
                b.operators.disjunction = *d;
                b.has_disjunction = true;
                return {};
            }
            const auto c = tnorm(*t);
            if (!c) return c.error();
            if (key == "conjunction") {
                b.operators.conjunction = *c;
                b.has_conjunction = true;
            } else {
                b.operators.implication = *c;
            }
            return {};
        }
        if (key == "activation") {
            const auto t = word(value, col, "an activation method");
            if (!t) return t.error();
            if (t->text != "General") return error_here(t->column - 1, "unsupported activation '" + t->text + "' (expected General)");
            return {};
        }
        if (key == "rule") {
            pending_.push_back({e.rule_blocks.size() - 1, line_no_, split(value, col, true)});
            return {};
        }
        return error_here(kcol, "unknown key '" + key + "' in RuleBlock (expected description, enabled, conjunction, "
                                "disjunction, implication, activation or rule)");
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
        vigil::error at(const fll_token& t, const std::string& what) const { return reader.error_at(p.line, t.column, what); }
        vigil::error expected(const std::string& what) const {
            if (const auto* t = peek()) return at(*t, "expected " + what + ", got '" + t->text + "'");
            const std::size_t col = p.tokens.empty() ? 1 : p.tokens.back().column + p.tokens.back().text.size();
            return reader.error_at(p.line, col, "expected " + what + ", got the end of the rule");
        }
        bool accept(const char* word) {
            if (const auto* t = peek(); t && t->text == word) {
                ++i;
                return true;
            }
            return false;
        }
        result<void> expect(const char* word) {
            if (!accept(word)) return expected(std::string("'") + word + "'");
            return {};
        }
        /// Whether the next word is the operator `word` (taken if so); an error where the block
        /// lacks the operator it needs.
        result<bool> operator_word(const char* word, bool available, const char* what) {
            const auto* t = peek();
            if (!t || t->text != word) return false;
            if (!available)
                return at(*t, std::string("'") + word + "' needs " + what + " in the rule block, which is missing or none");
            ++i;
            return true;
        }
        /// <operand> {word <operand>}, pushing `node` after each further operand: the or-chain of
        /// and-chains, the and-chain of primaries.
        result<void> parse_chain(result<void> (rule_parser::*operand)(), const char* word, bool available,
                                 const char* what, rule_spec::op node) {
            if (auto left = (this->*operand)(); !left) return left;
            for (;;) {
                const auto more = operator_word(word, available, what);
                if (!more) return more.error();
                if (!*more) return {};
                if (auto right = (this->*operand)(); !right) return right;
                out.antecedent.push_back({node, 0, 0});
            }
        }
        result<void> parse_or() {
            return parse_chain(&rule_parser::parse_and, "or", e.rule_blocks[p.block].has_disjunction, "a disjunction",
                               rule_spec::op::disjunction);
        }
        result<void> parse_and() {
            return parse_chain(&rule_parser::parse_primary, "and", e.rule_blocks[p.block].has_conjunction,
                               "a conjunction", rule_spec::op::conjunction);
        }
        result<void> parse_primary() {
            if (accept("(")) {
                if (auto inner = parse_or(); !inner) return inner;
                return expect(")");
            }
            const auto* vt = peek();
            if (!vt || vt->text == "then" || vt->text == ")") return expected("an input variable name");
            std::size_t v = e.inputs.size();
            for (std::size_t k = 0; k < e.inputs.size(); ++k)
                if (e.inputs[k].name == vt->text) v = k;
            if (v == e.inputs.size()) {
                for (const auto& o : e.outputs)
                    if (o.name == vt->text)
                        return at(*vt, "'" + vt->text + "' is an output variable; antecedents name input variables");
                return at(*vt, "unknown variable '" + vt->text + "' (expected an input variable: " + name_list(e.inputs) + ")");
            }
            ++i;
            if (auto is = expect("is"); !is) return is;
            std::size_t negations = 0;
            while (accept("not")) ++negations;
            if (const auto* h = peek(); h && (h->text == "very" || h->text == "somewhat" || h->text == "extremely" ||
                                              h->text == "seldom" || h->text == "any"))
                return at(*h, "unsupported hedge '" + h->text + "' (only 'not' is supported)");
            const auto term = term_index(e.inputs[v], "input");
            if (!term) return term.error();
            out.antecedent.push_back({rule_spec::op::proposition, v, *term});
            for (std::size_t k = 0; k < negations; ++k) out.antecedent.push_back({rule_spec::op::negate, 0, 0});
            return {};
        }
        template <class Variable>
        result<std::size_t> term_index(const Variable& var, const char* kind) {
            const auto* tt = peek();
            if (!tt) return expected("a term of " + std::string(kind) + " variable '" + var.name + "'");
            for (std::size_t k = 0; k < var.terms.size(); ++k)
                if (var.terms[k].name == tt->text) {
                    ++i;
                    return k;
                }
            return at(*tt, "unknown term '" + tt->text + "' of " + kind + " variable '" + var.name +
                               "' (expected one of: " + name_list(var.terms) + ")");
        }
        result<void> parse_consequent() {
            do {
                const auto* vt = peek();
                if (!vt) return expected("an output variable name");
                std::size_t v = e.outputs.size();
                for (std::size_t k = 0; k < e.outputs.size(); ++k)
                    if (e.outputs[k].name == vt->text) v = k;
                if (v == e.outputs.size())
                    return at(*vt, "unknown output variable '" + vt->text + "' (expected one of: " + name_list(e.outputs) + ")");
                ++i;
                if (auto is = expect("is"); !is) return is;
                if (const auto* h = peek(); h && h->text == "not") return at(*h, "hedges are not supported in consequents");
                const auto term = term_index(e.outputs[v], "output");
                if (!term) return term.error();
                out.consequents.push_back({v, *term});
            } while (accept("and"));
            return {};
        }
        result<rule_spec> parse() {
            if (auto r = expect("if"); !r) return r.error();
            if (auto r = parse_or(); !r) return r.error();
            if (auto r = expect("then"); !r) return r.error();
            if (auto r = parse_consequent(); !r) return r.error();
            if (accept("with")) {
                const auto* wt = peek();
                if (!wt) return expected("a weight in [0, 1]");
                const auto w = reader.number(*wt);
                if (!w) return w.error();
                if (!(*w >= 0 && *w <= 1)) return at(*wt, "expected a weight in [0, 1], got '" + wt->text + "'");
                out.weight = *w;
                ++i;
            }
            if (peek()) return expected("the end of the rule");
            return std::move(out);
        }
    };
    result<void> resolve_rule(engine& e, const pending_rule& p) {
        // number() reports column-1 relative to line_no_: set the line for its messages.
        line_no_ = p.line;
        rule_parser rp{*this, e, p, 0, {}};
        auto r = rp.parse();
        if (!r) return r.error();
        bool disabled = false;
        for (auto b : disabled_blocks_) disabled |= b == p.block;
        if (!disabled) e.rule_blocks[p.block].rules.push_back(std::move(*r));
        return {};
    }
};

}  // namespace detail

/// Parses FLL text; `source` names it in messages. Malformed text is bad data: the error,
/// "<source>:<line>:<column>: <what was expected>" (or "<source>: <what>" for the whole file), is
/// returned.
inline result<engine> try_parse_fll(std::string_view text, std::string source = "fll") {
    return detail::fll_reader(text, std::move(source)).parse();
}
/// try_parse_fll(text, source).value(): fails (throws vigil::error) with the same message.
inline engine parse_fll(std::string_view text, std::string source = "fll") {
    return try_parse_fll(text, std::move(source)).value();
}

/// Reads an FLL file: try_read_file's errors ("load_fll: cannot open 'risk.fll': no such file")
/// or try_parse_fll's, with the path as the source.
inline result<engine> try_load_fll(const std::string& path) {
    const auto text = try_read_file(path, "load_fll");
    if (!text) return text.error();
    return try_parse_fll(*text, path);
}
/// try_load_fll(path).value().
inline engine load_fll(const std::string& path) { return try_load_fll(path).value(); }

namespace detail {
// Written as appends: g++ 12 warns falsely (-Wrestrict) on " " + std::string temporaries at -O2.
inline std::string fll_term(const named_term& t, bool singleton_as_triangle) {
    const auto& f = t.function;
    std::string s = "  term: ";
    s += t.name;
    const auto parameter = [&s](double v) {
        s += ' ';
        s += number_text(v);
    };
    if (f.kind == shape::singleton && singleton_as_triangle) {
        s += " Triangle";
        for (int i = 0; i < 3; ++i) parameter(f.p[0]);
    } else {
        s += ' ';
        s += fll_name(f.kind);
        if (f.kind == shape::left_trapezoid) {  // Ramp foot plateau
            parameter(f.p[1]);
            parameter(f.p[0]);
        } else {
            for (int i = 0; i < f.parameter_count(); ++i) parameter(f.p[i]);
        }
    }
    if (f.height != 1.0) parameter(f.height);
    s += '\n';
    return s;
}
}  // namespace detail

/// The text of rule `r` of engine `e` in FLL syntax (full parentheses around every and/or). The
/// engine is data, so what FLL cannot express is returned as an error: a rule that is not
/// well-formed over e's variables (detail::rule_error), or a negated compound expression.
inline result<std::string> try_rule_text(const engine& e, const rule_spec& r) {
    if (const char* why = detail::rule_error(e.inputs, e.outputs, r)) return error(why);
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
                    return error("rule_text: FLL can negate only a proposition ('x is not t'), not a compound expression");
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
    std::string text = "if " + stack.back() + " then ";
    for (std::size_t k = 0; k < r.consequents.size(); ++k) {
        const auto& c = r.consequents[k];
        text += (k ? " and " : "") + e.outputs[c.output].name + " is " + e.outputs[c.output].terms[c.term].name;
    }
    if (r.weight != 1.0) text += " with " + detail::number_text(r.weight);
    return text;
}
/// try_rule_text(e, r).value().
inline std::string rule_text(const engine& e, const rule_spec& r) { return try_rule_text(e, r).value(); }

/// Writes the engine in FLL (numbers in shortest round-trip form), loadable by parse_fll and by
/// fuzzylite 6. fuzzylite has no Singleton: with singleton_as_triangle, singletons are written as
/// fuzzylite's nearest term "Triangle v v v" (1 within 1e-6 of v instead of exactly at v). What FLL
/// cannot express is returned as an error: an input with out_of_range::error, try_rule_text's.
inline result<std::string> try_to_fll(const engine& e, bool singleton_as_triangle = false) {
    std::string s = "Engine: " + (e.name.empty() ? std::string("engine") : e.name) + "\n";
    for (const auto& v : e.inputs) {
        s += "InputVariable: " + v.name + "\n  enabled: true\n  range: " + detail::number_text(v.minimum) + " " +
             detail::number_text(v.maximum) + "\n";
        if (v.range_policy == out_of_range::error)
            return error("to_fll: input '" + v.name + "' uses out_of_range::error, which FLL cannot express");
        s += std::string("  lock-range: ") + (v.range_policy == out_of_range::clamp ? "true" : "false") + "\n";
        for (const auto& t : v.terms) s += detail::fll_term(t, singleton_as_triangle);
    }
    for (const auto& v : e.outputs) {
        const auto& st = v.settings;
        s += "OutputVariable: " + v.name + "\n  enabled: true\n  range: " + detail::number_text(v.minimum) + " " +
             detail::number_text(v.maximum) + "\n";
        s += std::string("  lock-range: ") + (st.lock_range ? "true" : "false") + "\n";
        s += "  aggregation: " + std::string(fll_name(st.aggregation)) + "\n";
        s += "  defuzzifier: " + std::string(fll_name(st.defuzzification.kind)) + " " +
             std::to_string(st.defuzzification.resolution) + "\n";
        s += "  default: " + detail::number_text(st.default_value) + "\n";
        s += std::string("  lock-previous: ") + (st.lock_previous ? "true" : "false") + "\n";
        for (const auto& t : v.terms) s += detail::fll_term(t, singleton_as_triangle);
    }
    for (const auto& b : e.rule_blocks) {
        s += "RuleBlock: " + (b.name.empty() ? std::string("rules") : b.name) + "\n  enabled: true\n";
        s += "  conjunction: " + (b.has_conjunction ? std::string(fll_name(b.operators.conjunction)) : "none") + "\n";
        s += "  disjunction: " + (b.has_disjunction ? std::string(fll_name(b.operators.disjunction)) : "none") + "\n";
        s += "  implication: " + std::string(fll_name(b.operators.implication)) + "\n  activation: General\n";
        for (const auto& r : b.rules) {
            const auto text = try_rule_text(e, r);
            if (!text) return text.error();
            s += "  rule: " + *text + "\n";
        }
    }
    return s;
}
/// try_to_fll(e, singleton_as_triangle).value().
inline std::string to_fll(const engine& e, bool singleton_as_triangle = false) {
    return try_to_fll(e, singleton_as_triangle).value();
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
