// vigil/fusion/fuzzy/engine.hpp — a Mamdani engine built at run time (from an FLL file, see
// fll.hpp, or in code), for users who tune rules without recompiling. Same arithmetic as
// static_engine: both give identical results for the same rule base.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/detail/inference.hpp"
#include "vigil/fusion/fuzzy/detail/messages.hpp"
#include "vigil/fusion/fuzzy/mamdani_operators.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"
#include "vigil/fusion/fuzzy/output_settings.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

struct named_term {
    std::string name;
    membership_function function;
};

struct input_spec {
    std::string name;
    double minimum = 0, maximum = 1;
    std::vector<named_term> terms;
    out_of_range range_policy = out_of_range::clamp;
};

struct output_spec {
    std::string name;
    double minimum = 0, maximum = 1;
    std::vector<named_term> terms;
    output_settings settings{};
};

/// One rule: the antecedent as a postfix program over input propositions, its consequents and
/// weight. Node kinds: proposition (input `variable` is term `term`), negate (1 - top),
/// conjunction / disjunction (pop two, push t-norm / s-norm).
struct rule_spec {
    enum class op : unsigned char { proposition, negate, conjunction, disjunction };
    struct node {
        op kind = op::proposition;
        std::size_t variable = 0, term = 0;
    };
    struct conclusion {
        std::size_t output = 0, term = 0;
    };
    std::vector<node> antecedent;
    std::vector<conclusion> consequents;
    double weight = 1.0;
};

struct rule_block_spec {
    std::string name;
    mamdani_operators operators{};
    bool has_conjunction = true, has_disjunction = true;  // FLL "none" leaves them out
    std::vector<rule_spec> rules;
};

namespace detail {
/// Why `r` is not a well-formed rule over `inputs` and `outputs` (nullptr when it is): variable and
/// term indices in range, a postfix program that leaves one degree, a consequent, a weight in
/// [0, 1]. What engine::try_validate and try_rule_text (fll.hpp) check of each rule.
inline const char* rule_error(const std::vector<input_spec>& inputs, const std::vector<output_spec>& outputs,
                              const rule_spec& r) {
    std::size_t depth = 0;
    for (const auto& n : r.antecedent) {
        if (n.kind == rule_spec::op::proposition) {
            if (n.variable >= inputs.size() || n.term >= inputs[n.variable].terms.size())
                return "fuzzy engine: a rule names an input term that does not exist";
            ++depth;
        } else {
            const std::size_t operands = n.kind == rule_spec::op::negate ? 1 : 2;
            if (depth < operands) return "fuzzy engine: malformed rule program";
            depth -= operands - 1;
        }
    }
    if (depth != 1) return "fuzzy engine: malformed rule program";
    if (r.consequents.empty()) return "fuzzy engine: a rule has no consequent";
    if (!(r.weight >= 0 && r.weight <= 1)) return "fuzzy engine: a rule weight is not in [0, 1]";
    for (const auto& c : r.consequents)
        if (c.output >= outputs.size() || c.term >= outputs[c.output].terms.size())
            return "fuzzy engine: a rule names an output term that does not exist";
    return nullptr;
}
}  // namespace detail

class engine {
public:
    std::string name;
    std::vector<input_spec> inputs;
    std::vector<output_spec> outputs;
    std::vector<rule_block_spec> rule_blocks;

    /// Checks the engine: variables with names, finite ranges and terms with valid parameters, a
    /// non-empty rule base, well-formed rules (detail::rule_error), operators present where rules
    /// use them, one implication per output. An engine is data (read from a file, built by a
    /// caller): what is wrong is returned as the error, naming it.
    result<void> try_validate() const {
        if (inputs.empty()) return error("fuzzy engine '" + name + "': no input variables");
        if (outputs.empty()) return error("fuzzy engine '" + name + "': no output variables");
        for (const auto& v : inputs)
            if (auto checked = check_variable("input", v.name, v.minimum, v.maximum, v.terms); !checked) return checked;
        for (const auto& v : outputs) {
            if (auto checked = check_variable("output", v.name, v.minimum, v.maximum, v.terms); !checked) return checked;
            if (v.settings.defuzzification.resolution < 1)
                return error("fuzzy engine: output '" + v.name + "' has a resolution below 1");
        }
        std::size_t n_rules = 0;
        std::vector<int> implication(outputs.size(), -1);
        for (const auto& b : rule_blocks) {
            for (const auto& r : b.rules) {
                ++n_rules;
                if (const char* why = detail::rule_error(inputs, outputs, r)) return error(why);
                for (const auto& n : r.antecedent) {
                    if (n.kind == rule_spec::op::conjunction && !b.has_conjunction)
                        return error("fuzzy engine: rule block '" + b.name + "' has a rule with 'and' but no conjunction");
                    if (n.kind == rule_spec::op::disjunction && !b.has_disjunction)
                        return error("fuzzy engine: rule block '" + b.name + "' has a rule with 'or' but no disjunction");
                }
                for (const auto& c : r.consequents) {
                    const int imp = static_cast<int>(b.operators.implication);
                    if (implication[c.output] >= 0 && implication[c.output] != imp)
                        return error("fuzzy engine: output '" + outputs[c.output].name +
                                     "' is concluded by rule blocks with different implications (unsupported)");
                    implication[c.output] = imp;
                }
            }
        }
        if (n_rules == 0) return error("fuzzy engine '" + name + "': the rule base is empty, expected at least one rule");
        return {};
    }
    /// try_validate().value(): fails (throws vigil::error) with the same message.
    void validate() const { try_validate().value(); }

    /// The position of the input (output) variable called `n`. The engine may come from a file, so
    /// a name it lacks is bad data: the error names the engine, `n` and the names it has.
    result<std::size_t> try_input_index(std::string_view n) const { return index_of(inputs, n, "input"); }
    result<std::size_t> try_output_index(std::string_view n) const { return index_of(outputs, n, "output"); }
    /// try_input_index(n).value(), try_output_index(n).value().
    std::size_t input_index(std::string_view n) const { return try_input_index(n).value(); }
    std::size_t output_index(std::string_view n) const { return try_output_index(n).value(); }

    /// Evaluates for crisp inputs (one per input variable, in order); returns one value per
    /// output. Validates the engine first; for repeated evaluations build a runtime_engine once.
    /// Errors: try_validate's and runtime_engine::try_evaluate's.
    result<std::vector<double>> try_evaluate(std::span<const double> crisp) const;
    /// try_evaluate(crisp).value().
    std::vector<double> evaluate(std::span<const double> crisp) const;

private:
    template <class Spec>
    result<std::size_t> index_of(const std::vector<Spec>& variables, std::string_view n, const char* kind) const {
        for (std::size_t i = 0; i < variables.size(); ++i)
            if (variables[i].name == n) return i;
        return error("fuzzy engine " + in_quotes(name) + ": no " + kind + " variable " + in_quotes(n) +
                     " (expected one of: " + detail::name_list(variables) + ")");
    }
    static result<void> check_variable(const char* kind, const std::string& n, double lo, double hi,
                                       const std::vector<named_term>& terms) {
        if (n.empty()) return error(std::string("fuzzy engine: an ") + kind + " variable has no name");
        if (!detail::is_finite(lo) || !detail::is_finite(hi) || !(lo < hi))
            return error(std::string("fuzzy engine: ") + kind + " '" + n + "' needs a finite range with minimum < maximum");
        if (terms.empty()) return error(std::string("fuzzy engine: ") + kind + " '" + n + "' has no terms");
        for (const auto& t : terms)
            if (const char* why = detail::parameter_error(t.function))
                return error(std::string("fuzzy engine: ") + kind + " '" + n + "' term " + in_quotes(t.name) + ": " + why);
        return {};
    }
};

/// A validated, immutable engine ready for fast repeated evaluation: rule programs flattened to
/// membership indices, operators resolved per output. Build it once from an engine (e.g. from
/// parse_fll); evaluate() is const and thread-safe with one workspace per thread.
class runtime_engine {
public:
    /// Scratch memory for evaluations without allocation; reuse one per thread.
    struct workspace {
        std::vector<double> mu, stack;
        std::vector<std::vector<detail::activation>> acts;
        std::vector<bool> fired;
    };

    /// The engine for `spec`, or try_validate's error: a spec is data (an FLL file, a caller's
    /// vectors), so an invalid one is returned, not failed.
    static result<runtime_engine> try_make(engine spec) {
        if (auto valid = spec.try_validate(); !valid) return valid.error();
        return runtime_engine(std::move(spec), validated{});
    }
    /// try_make(std::move(spec)).value(): fails (throws vigil::error) with the same message.
    explicit runtime_engine(engine spec) : runtime_engine(try_make(std::move(spec)).value()) {}

    const engine& spec() const { return spec_; }
    std::size_t input_count() const { return spec_.inputs.size(); }
    std::size_t output_count() const { return spec_.outputs.size(); }

    /// The outputs for `crisp` (one value per output), or the error of a rejected input (NaN, or
    /// outside the range under out_of_range::error: bad data). A wrong input count is a broken
    /// precondition (the caller sizes `crisp` by input_count()) and fails.
    result<std::vector<double>> try_evaluate(std::span<const double> crisp) const {
        workspace ws;
        std::vector<double> values(spec_.outputs.size(), detail::nan);
        if (auto done = try_evaluate(crisp, values, ws); !done) return done.error();
        return values;
    }
    /// try_evaluate(crisp).value().
    std::vector<double> evaluate(std::span<const double> crisp) const { return try_evaluate(crisp).value(); }

    /// Evaluates into `values` (one per output). On entry `values` holds the previous results,
    /// used by outputs with lock_previous when no rule fires (NaN: none); ws.fired tells which
    /// outputs had a rule fire. A rejected input (NaN; outside the range under out_of_range::error)
    /// is bad data: its error is returned and `values` and `ws` are left as they were. Spans of
    /// the wrong sizes are a broken precondition (sized by input_count(), output_count()): fail().
    result<void> try_evaluate(std::span<const double> crisp, std::span<double> values, workspace& ws) const {
        const auto& in = spec_.inputs;
        const auto& out = spec_.outputs;
        if (crisp.size() != in.size())
            fail("fuzzy engine '" + spec_.name + "': got " + std::to_string(crisp.size()) + " inputs, expected " +
                 std::to_string(in.size()));
        if (values.size() != out.size())
            fail("fuzzy engine '" + spec_.name + "': got room for " + std::to_string(values.size()) +
                 " outputs, expected " + std::to_string(out.size()));
        for (std::size_t i = 0; i < in.size(); ++i)
            if (detail::rejected(crisp[i], in[i].minimum, in[i].maximum, in[i].range_policy))
                return detail::input_error(in[i].name, crisp[i], in[i].minimum, in[i].maximum);
        ws.mu.resize(input_functions_.size());
        ws.stack.resize(depth_ + 1);
        ws.acts.resize(out.size());
        ws.fired.assign(out.size(), false);
        // Fuzzification.
        for (std::size_t i = 0; i < in.size(); ++i) {
            const auto& v = in[i];
            const double x = detail::fuzzified_at(crisp[i], v.minimum, v.maximum, v.range_policy);
            const std::size_t first = input_offsets_[i], last = first + v.terms.size();
            for (std::size_t t = first; t < last; ++t) ws.mu[t] = input_functions_[t](x);
        }
        // Firing (Eq. 8.17) in rule order, as fuzzylite's General activation.
        for (auto& a : ws.acts) a.clear();
        double* stack = ws.stack.data();
        for (const auto& r : rules_) {
            const double strength =
                r.conjunction == t_norm::minimum && r.disjunction == s_norm::maximum  // the book's operators
                    ? run_antecedent(r, ws.mu.data(), stack, [](double a, double b) { return detail::nan_min(a, b); },
                                 [](double a, double b) { return detail::nan_max(a, b); })
                    : run_antecedent(r, ws.mu.data(), stack, [&r](double a, double b) { return apply(r.conjunction, a, b); },
                                 [&r](double a, double b) { return apply(r.disjunction, a, b); });
            const double degree = r.weight * strength;
            if (!detail::fires(degree)) continue;
            for (std::size_t c = r.consequents_begin; c < r.consequents_end; ++c)
                ws.acts[consequents_[c].output].push_back({consequents_[c].term, degree});
        }
        for (std::size_t o = 0; o < out.size(); ++o) {
            const auto& v = out[o];
            const auto inferred = detail::infer_output(output_functions_.data() + output_offsets_[o], ws.acts[o].data(),
                                                       ws.acts[o].size(), v.minimum, v.maximum, v.settings,
                                                       implication_[o], values[o]);
            values[o] = inferred.value;
            ws.fired[o] = inferred.fired;
        }
        return {};
    }
    /// try_evaluate(crisp, values, ws).value().
    void evaluate(std::span<const double> crisp, std::span<double> values, workspace& ws) const {
        try_evaluate(crisp, values, ws).value();
    }

private:
    struct validated {};
    /// Flattens a spec that try_validate accepted.
    runtime_engine(engine spec, validated) : spec_(std::move(spec)) {
        std::size_t n = 0;
        for (const auto& v : spec_.inputs) {
            input_offsets_.push_back(n);
            n += v.terms.size();
            for (const auto& t : v.terms) input_functions_.push_back(t.function);
        }
        for (const auto& v : spec_.outputs) {
            output_offsets_.push_back(output_functions_.size());
            for (const auto& t : v.terms) output_functions_.push_back(t.function);
        }
        implication_.assign(spec_.outputs.size(), t_norm::minimum);
        for (const auto& b : spec_.rule_blocks) {
            for (const auto& r : b.rules) {
                flat_rule fr;
                fr.begin = program_.size();
                for (const auto& node : r.antecedent)
                    program_.push_back({node.kind, node.kind == rule_spec::op::proposition ? input_offsets_[node.variable] + node.term : 0});
                fr.end = program_.size();
                fr.consequents_begin = consequents_.size();
                for (const auto& c : r.consequents) {
                    consequents_.push_back(c);
                    implication_[c.output] = b.operators.implication;
                }
                fr.consequents_end = consequents_.size();
                fr.weight = r.weight;
                fr.conjunction = b.operators.conjunction;
                fr.disjunction = b.operators.disjunction;
                depth_ = depth_ > r.antecedent.size() ? depth_ : r.antecedent.size();
                rules_.push_back(fr);
            }
        }
    }

    struct flat_node {
        rule_spec::op kind;
        std::size_t index;
    };
    struct flat_rule {
        std::size_t begin = 0, end = 0, consequents_begin = 0, consequents_end = 0;
        double weight = 1;
        t_norm conjunction = t_norm::minimum;
        s_norm disjunction = s_norm::maximum;
    };
    /// Runs the postfix program of rule `r` over the membership degrees `mu` on `stack` and returns
    /// the antecedent's degree. The operators are parameters so that the book's min / max are
    /// inlined rather than dispatched per node.
    template <class Conjunction, class Disjunction>
    double run_antecedent(const flat_rule& r, const double* mu, double* stack, Conjunction conjunction,
                          Disjunction disjunction) const {
        std::size_t top = 0;
        for (std::size_t k = r.begin; k < r.end; ++k) {
            const auto& n = program_[k];
            switch (n.kind) {
                case rule_spec::op::proposition: stack[top++] = mu[n.index]; break;
                case rule_spec::op::negate: stack[top - 1] = 1.0 - stack[top - 1]; break;
                case rule_spec::op::conjunction:
                    --top;
                    stack[top - 1] = conjunction(stack[top - 1], stack[top]);
                    break;
                case rule_spec::op::disjunction:
                    --top;
                    stack[top - 1] = disjunction(stack[top - 1], stack[top]);
                    break;
            }
        }
        return stack[0];
    }

    engine spec_;
    std::vector<std::size_t> input_offsets_, output_offsets_;
    std::vector<membership_function> input_functions_, output_functions_;
    std::vector<flat_node> program_;
    std::vector<rule_spec::conclusion> consequents_;
    std::vector<flat_rule> rules_;
    std::vector<t_norm> implication_;
    std::size_t depth_ = 0;
};

inline result<std::vector<double>> engine::try_evaluate(std::span<const double> crisp) const {
    auto compiled = runtime_engine::try_make(*this);
    if (!compiled) return compiled.error();
    return compiled->try_evaluate(crisp);
}
inline std::vector<double> engine::evaluate(std::span<const double> crisp) const { return try_evaluate(crisp).value(); }

}  // namespace vigil::inline VIGIL_ABI::fuzzy
