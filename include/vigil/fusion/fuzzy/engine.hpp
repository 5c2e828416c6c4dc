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

/// A validated engine ready for fast repeated evaluation: rule programs flattened to membership
/// indices (a rule whose operators are all `and`, or all `or`, the common form, also to the list
/// of its propositions, whose minimum or maximum it is under the book's operators),
/// operators resolved per output, and every output term sampled once on its defuzzifier's grid.
/// Build it once from an engine (e.g. from parse_fll); evaluate() is const and thread-safe with
/// one workspace per thread. set_defuzzifier() changes an output's defuzzifier and resolution
/// (and resamples its terms); it is not const: not concurrently with evaluations.
///
/// What bounds an evaluation (book Sect. 8.4-8.5): the defuzzifier's grid. Fuzzification is one
/// membership evaluation per input term and firing a few min / max per rule, but the aggregated
/// set is needed at every sample: with fuzzylite's centroid at resolution 100 over 5 output terms
/// that is up to 500 membership evaluations. The engine evaluates them once, when it is built:
/// a table holds mu_t(x_i) for each output term t and sample x_i, so that an evaluation takes, for
/// each term that fired with degree d_t and each sample of its support, one load, one min and one
/// max: y_i = max_t min(d_t, mu_t(x_i)) (Eq. 8.17 and Sect. 8.4.2), then fuzzylite's sums.
class runtime_engine {
public:
    /// Scratch memory for evaluations without allocation; reuse one per thread. The first
    /// evaluation sizes it (make_workspace() sizes it at once); results never depend on its history.
    struct workspace {
        std::vector<double> mu, stack, degrees, samples, values;
        std::vector<std::vector<detail::activation>> acts;
        std::vector<bool> fired;
    };

    /// The engine for `spec`, or try_validate's error: a spec is data (an FLL file, a caller's
    /// vectors), so an invalid one is returned, not failed.
    static result<runtime_engine> try_make(engine spec) {
        if (auto valid = spec.try_validate(); !valid) return valid.error();
        return runtime_engine(std::move(spec), validated{});
    }
    /// try_make(spec) with every output's defuzzifier set to `d` (e.g. centroid(1000), bisector()):
    /// the option to pick defuzzifier and resolution when building. A resolution below 1 is
    /// returned as an error, as try_set_defuzzifier does.
    static result<runtime_engine> try_make(engine spec, defuzzifier d) {
        if (auto checked = check_resolution(d); !checked) return checked.error();
        for (auto& o : spec.outputs) o.settings.defuzzification = d;
        return try_make(std::move(spec));
    }
    /// try_make(std::move(spec)).value(): fails (throws vigil::error) with the same message.
    explicit runtime_engine(engine spec) : runtime_engine(try_make(std::move(spec)).value()) {}
    /// try_make(std::move(spec), d).value().
    runtime_engine(engine spec, defuzzifier d) : runtime_engine(try_make(std::move(spec), d).value()) {}

    const engine& spec() const { return spec_; }
    std::size_t input_count() const { return spec_.inputs.size(); }
    std::size_t output_count() const { return spec_.outputs.size(); }

    /// The defuzzifier (kind and resolution) of output `output` (a broken precondition when out of range: fail()).
    defuzzifier defuzzification(std::size_t output) const {
        check_output(output);
        return spec_.outputs[output].settings.defuzzification;
    }
    /// Sets the defuzzifier and resolution of output `output` (Sect. 8.5: centroid, bisector,
    /// smallest / largest / mean of maximum) and resamples its terms. A resolution below 1 is
    /// returned as the error (it may come from a configuration file) and leaves the engine as it
    /// was; an output index out of range is a broken precondition: fail().
    result<void> try_set_defuzzifier(std::size_t output, defuzzifier d) {
        check_output(output);
        if (auto checked = check_resolution(d); !checked) return checked;
        spec_.outputs[output].settings.defuzzification = d;
        sample_output(output);
        return {};
    }
    /// try_set_defuzzifier(output, d).value().
    void set_defuzzifier(std::size_t output, defuzzifier d) { try_set_defuzzifier(output, d).value(); }
    /// The same defuzzifier for every output.
    result<void> try_set_defuzzifier(defuzzifier d) {
        if (auto checked = check_resolution(d); !checked) return checked;
        for (std::size_t o = 0; o < output_count(); ++o) (void)try_set_defuzzifier(o, d);
        return {};
    }
    /// try_set_defuzzifier(d).value().
    void set_defuzzifier(defuzzifier d) { try_set_defuzzifier(d).value(); }

    /// A workspace already sized for this engine: evaluations with it allocate nothing.
    workspace make_workspace() const {
        workspace ws;
        size(ws);
        ws.values.assign(output_count(), detail::nan);
        return ws;
    }

    /// The outputs for `crisp` (one value per output), or the error of a rejected input (NaN, or
    /// outside the range under out_of_range::error: bad data). A wrong input count is a broken
    /// precondition (the caller sizes `crisp` by input_count()) and fails. Allocates its workspace
    /// and result: for one-off use; in a loop, evaluate(crisp, ws).
    result<std::vector<double>> try_evaluate(std::span<const double> crisp) const {
        workspace ws;
        std::vector<double> values(spec_.outputs.size(), detail::nan);
        if (auto done = try_evaluate(crisp, values, ws); !done) return done.error();
        return values;
    }
    /// try_evaluate(crisp).value().
    std::vector<double> evaluate(std::span<const double> crisp) const { return try_evaluate(crisp).value(); }

    /// The same values as evaluate(crisp), written into the workspace and returned as a view of it
    /// (valid until ws is used again): after the first call with `ws` (or none, with a workspace
    /// from make_workspace()), an evaluation allocates nothing. No previous values: outputs with
    /// lock_previous report their default when no rule fires (the three-argument form passes them).
    result<std::span<const double>> try_evaluate(std::span<const double> crisp, workspace& ws) const {
        ws.values.assign(output_count(), detail::nan);
        if (auto done = try_evaluate(crisp, ws.values, ws); !done) return done.error();
        return std::span<const double>(ws.values);
    }
    /// try_evaluate(crisp, ws).value().
    std::span<const double> evaluate(std::span<const double> crisp, workspace& ws) const {
        return try_evaluate(crisp, ws).value();
    }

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
        size(ws);
        // Fuzzification; mu[T + t] = 1 - mu[t] for the negated propositions (fuzzylite's `not`).
        const std::size_t terms = input_functions_.size();
        double* mu = ws.mu.data();
        for (std::size_t i = 0; i < in.size(); ++i) {
            const auto& v = in[i];
            const double x = detail::fuzzified_at(crisp[i], v.minimum, v.maximum, v.range_policy);
            const std::size_t first = input_offsets_[i], last = first + v.terms.size();
            for (std::size_t t = first; t < last; ++t) mu[t] = input_functions_[t](x);
        }
        if (negations_)
            for (std::size_t t = 0; t < terms; ++t) mu[terms + t] = 1.0 - mu[t];
        // Without NaN degrees (the usual case: NaN inputs are rejected), fuzzylite's NaN-aware
        // min / max are the plain ones, single instructions.
        bool any_nan = false;
        for (std::size_t t = 0; t < terms; ++t) any_nan |= detail::is_nan(mu[t]);
        // Firing (Eq. 8.17) in rule order, as fuzzylite's General activation: per output term the
        // largest degree where the output aggregates by maximum (collapsible), else the list.
        for (auto& d : ws.degrees) d = 0.0;
        for (auto& a : ws.acts) a.clear();
        const std::size_t* chain = chain_.data();
        for (const auto& r : rules_) {
            double antecedent;
            if (r.shape == form::minimum_of && r.book && !any_nan) {  // the common rule, inline: a min per `and`
                const std::size_t* k = chain + r.chain_begin;
                const std::size_t* last = chain + r.chain_end;
                antecedent = mu[*k];
                while (++k != last) antecedent = mu[*k] < antecedent ? mu[*k] : antecedent;
            } else if (r.shape == form::maximum_of && r.book && !any_nan) {
                const std::size_t* k = chain + r.chain_begin;
                const std::size_t* last = chain + r.chain_end;
                antecedent = mu[*k];
                while (++k != last) antecedent = mu[*k] > antecedent ? mu[*k] : antecedent;
            } else {
                antecedent = strength(r, mu, ws.stack.data(), any_nan);
            }
            const double degree = r.weight * antecedent;
            if (!detail::fires(degree)) continue;
            for (std::size_t c = r.consequents_begin; c < r.consequents_end; ++c) {
                const auto& k = consequents_[c];
                if (k.collapsible) {
                    double& kept = ws.degrees[k.slot];
                    kept = degree > kept ? degree : kept;
                } else {
                    ws.acts[k.output].push_back({k.term, degree});
                }
            }
        }
        for (std::size_t o = 0; o < out.size(); ++o) {
            const auto inferred = infer(o, ws, values[o]);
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
            output_term_offsets_.push_back(output_functions_.size());
            for (const auto& t : v.terms) output_functions_.push_back(t.function);
        }
        implication_.assign(spec_.outputs.size(), t_norm::minimum);
        for (const auto& b : spec_.rule_blocks) {
            for (const auto& r : b.rules) {
                flat_rule fr;
                fr.conjunction = b.operators.conjunction;
                fr.disjunction = b.operators.disjunction;
                fr.book = fr.conjunction == t_norm::minimum && fr.disjunction == s_norm::maximum;
                flatten(r, fr);
                fr.consequents_begin = consequents_.size();
                for (const auto& c : r.consequents) {
                    consequents_.push_back({c.output, c.term, output_term_offsets_[c.output] + c.term, false});
                    implication_[c.output] = b.operators.implication;
                }
                fr.consequents_end = consequents_.size();
                fr.weight = r.weight;
                depth_ = depth_ > r.antecedent.size() ? depth_ : r.antecedent.size();
                rules_.push_back(fr);
            }
        }
        for (std::size_t o = 0; o < spec_.outputs.size(); ++o)
            collapsible_.push_back(detail::collapsible(spec_.outputs[o].settings.aggregation, implication_[o]));
        for (auto& c : consequents_) c.collapsible = collapsible_[c.output];
        samples_.resize(spec_.outputs.size());
        for (std::size_t o = 0; o < spec_.outputs.size(); ++o) sample_output(o);
    }

    static result<void> check_resolution(defuzzifier d) {
        if (d.resolution < 1)
            return error("fuzzy engine: a defuzzifier's resolution must be at least 1, got " + std::to_string(d.resolution));
        return {};
    }
    void check_output(std::size_t output) const {
        if (output >= output_count())
            fail("fuzzy engine '" + spec_.name + "': no output " + std::to_string(output) + ", it has " +
                 std::to_string(output_count()));
    }

    /// A rule's antecedent: its postfix program and, when it is the minimum (maximum) of its
    /// propositions under the book's operators (flatten), their indices into the workspace's mu
    /// (which holds 1 - mu after the plain degrees, for negated ones).
    enum class form : unsigned char { program, minimum_of, maximum_of };
    struct flat_node {
        rule_spec::op kind;
        std::size_t index;
    };
    struct flat_rule {
        std::size_t begin = 0, end = 0, chain_begin = 0, chain_end = 0, consequents_begin = 0, consequents_end = 0;
        double weight = 1;
        t_norm conjunction = t_norm::minimum;
        s_norm disjunction = s_norm::maximum;
        form shape = form::program;
        bool book = true;  // conjunction minimum, disjunction maximum (Sect. 8.4)
    };

    void flatten(const rule_spec& r, flat_rule& fr) {
        const std::size_t terms = input_functions_.size();
        fr.begin = program_.size();
        for (const auto& node : r.antecedent)
            program_.push_back({node.kind, node.kind == rule_spec::op::proposition ? input_offsets_[node.variable] + node.term : 0});
        fr.end = program_.size();
        // An antecedent whose operators are all `and` (or all `or`) over propositions, each
        // possibly negated, in any grouping: with min (max) and no NaN operand its degree is the
        // minimum (maximum) of the propositions' degrees, exactly, whatever the grouping.
        std::vector<std::size_t> chain;
        bool conjunctions = false, disjunctions = false, other = false;
        for (std::size_t k = 0; k < r.antecedent.size(); ++k) {
            const auto& node = r.antecedent[k];
            if (node.kind == rule_spec::op::proposition) {
                const bool negated = k + 1 < r.antecedent.size() && r.antecedent[k + 1].kind == rule_spec::op::negate;
                chain.push_back(input_offsets_[node.variable] + node.term + (negated ? terms : 0));
                if (negated) ++k;
            } else if (node.kind == rule_spec::op::conjunction) {
                conjunctions = true;
            } else if (node.kind == rule_spec::op::disjunction) {
                disjunctions = true;
            } else {
                other = true;  // a negated compound expression
            }
        }
        if (other || (conjunctions && disjunctions) || chain.empty()) return;
        fr.shape = disjunctions ? form::maximum_of : form::minimum_of;
        fr.chain_begin = chain_.size();
        chain_.insert(chain_.end(), chain.begin(), chain.end());
        fr.chain_end = chain_.size();
        for (std::size_t index : chain)
            if (index >= terms) negations_ = true;
    }

    /// The antecedent's degree of rule `r`; the operators are inlined for the book's min / max.
    double strength(const flat_rule& r, const double* mu, double* stack, bool any_nan) const {
        if (r.book && !any_nan) {  // no NaN operand anywhere: nan_min, nan_max are min, max
            return run(r, mu, stack, [](double a, double b) { return a < b ? a : b; },
                       [](double a, double b) { return a > b ? a : b; });
        }
        if (r.book) {
            return run(r, mu, stack, [](double a, double b) { return detail::nan_min(a, b); },
                       [](double a, double b) { return detail::nan_max(a, b); });
        }
        return run(r, mu, stack, [&r](double a, double b) { return apply(r.conjunction, a, b); },
                   [&r](double a, double b) { return apply(r.disjunction, a, b); });
    }
    template <class Conjunction, class Disjunction>
    double run(const flat_rule& r, const double* mu, double* stack, Conjunction conjunction,
               Disjunction disjunction) const {
        // The postfix program on a stack.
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

    /// Sizes ws for this engine (allocates only when it is smaller than needed).
    void size(workspace& ws) const {
        const std::size_t terms = input_functions_.size();
        if (ws.mu.size() < 2 * terms) ws.mu.resize(2 * terms);
        if (ws.stack.size() < depth_ + 1) ws.stack.resize(depth_ + 1);
        if (ws.degrees.size() != output_functions_.size()) ws.degrees.assign(output_functions_.size(), 0.0);
        if (ws.samples.size() < sample_room_) ws.samples.resize(sample_room_);
        if (ws.acts.size() != output_count()) {
            ws.acts.resize(output_count());
            for (auto& a : ws.acts) a.reserve(rules_.size() + output_functions_.size());  // activations of one output
        }
        if (ws.fired.size() != output_count()) ws.fired.assign(output_count(), false);  // each set per evaluation
    }

    /// The sampled terms of one output: table[t * n + i] = mu_t(minimum + (i + 0.5) dx) and, for
    /// the bisector, table[(count + t) * n + r] = mu_t(maximum - (r + 0.5) dx); [begin, end) of
    /// each row holds its non-zero samples (the rest are 0 and add nothing). Empty (n = 0) when the
    /// grid would be too large to keep (above max_samples): then the terms are evaluated per sample.
    struct sampled_output {
        int n = 0;
        std::vector<double> table;
        std::vector<int> begin, end;
    };
    static constexpr std::size_t max_samples = std::size_t{1} << 20;

    void sample_output(std::size_t o) {
        const auto& v = spec_.outputs[o];
        sampled_output& s = samples_[o];
        const defuzzifier d = v.settings.defuzzification;
        const std::size_t count = v.terms.size();
        const std::size_t rows = d.kind == defuzzifier_kind::bisector ? 2 * count : count;
        const std::size_t n = static_cast<std::size_t>(d.resolution);
        s = sampled_output{};
        if (n * rows > max_samples) return;  // evaluated per sample instead
        s.n = d.resolution;
        s.table.resize(rows * n);
        s.begin.resize(rows);
        s.end.resize(rows);
        const double dx = (v.maximum - v.minimum) / d.resolution;
        for (std::size_t row = 0; row < rows; ++row) {
            const membership_function& f = output_functions_[output_term_offsets_[o] + row % count];
            double* y = s.table.data() + row * n;
            int first = static_cast<int>(n), last = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const double x = row < count ? v.minimum + (static_cast<int>(i) + 0.5) * dx
                                             : v.maximum - (static_cast<int>(i) + 0.5) * dx;
                y[i] = f(x);
                if (y[i] != 0) {  // NaN too: kept, as the direct evaluation would see it
                    first = first < static_cast<int>(i) ? first : static_cast<int>(i);
                    last = static_cast<int>(i) + 1;
                }
            }
            s.begin[row] = first < last ? first : 0;
            s.end[row] = first < last ? last : 0;
        }
        sample_room_ = 0;  // the largest n (2n for a bisector) of the outputs
        for (std::size_t k = 0; k < samples_.size(); ++k) {
            const std::size_t room = samples_[k].table.size() / spec_.outputs[k].terms.size();
            sample_room_ = room > sample_room_ ? room : sample_room_;
        }
    }

    /// Output o's value from the fired rules in ws (ws.degrees or ws.acts).
    detail::output_value infer(std::size_t o, workspace& ws, double previous) const {
        const auto& v = spec_.outputs[o];
        const auto& settings = v.settings;
        const membership_function* functions = output_functions_.data() + output_term_offsets_[o];
        const std::size_t count = v.terms.size();
        const double* degrees = ws.degrees.data() + output_term_offsets_[o];
        bool fired = !ws.acts[o].empty();
        for (std::size_t t = 0; t < count && !fired; ++t) fired = degrees[t] > 0;
        if (!fired) return detail::finish_output(false, 0.0, settings, previous, v.minimum, v.maximum);
        const sampled_output& s = samples_[o];
        if (s.n == 0) {  // too large to sample in advance: the terms, evaluated per sample
            auto& acts = ws.acts[o];
            if (collapsible_[o])
                for (std::size_t t = 0; t < count; ++t)
                    if (degrees[t] > 0) acts.push_back({t, degrees[t]});
            return detail::infer_output(functions, acts.data(), acts.size(), v.minimum, v.maximum, settings,
                                        implication_[o], previous);
        }
        // The aggregated set at every sample: y_i = aggregation over the fired terms of
        // implication(mu_t(x_i), d_t) (Eq. 8.17, Sect. 8.4.2), from the table, each term over its support.
        const int n = s.n;
        const bool bisector = settings.defuzzification.kind == defuzzifier_kind::bisector;
        const std::size_t rows = bisector ? 2 : 1;
        double* y = ws.samples.data();
        const double dx = (v.maximum - v.minimum) / n;
        const bool centroid = settings.defuzzification.kind == defuzzifier_kind::centroid;
        const t_norm imp = implication_[o];
        const bool book = collapsible_[o] && imp == t_norm::minimum;
        // The samples any fired term touches: the centroid's sums need no others (they are 0).
        int touched_begin = 0, touched_end = n;
        if (centroid) {
            touched_begin = n;
            touched_end = 0;
            auto touch = [&](std::size_t t) {
                if (s.begin[t] >= s.end[t]) return;
                touched_begin = s.begin[t] < touched_begin ? s.begin[t] : touched_begin;
                touched_end = s.end[t] > touched_end ? s.end[t] : touched_end;
            };
            if (collapsible_[o]) {
                for (std::size_t t = 0; t < count; ++t)
                    if (degrees[t] > 0) touch(t);
            } else {
                for (const auto& a : ws.acts[o]) touch(a.term);
            }
        }
        for (std::size_t side = 0; side < rows; ++side) {
            double* ys = y + side * static_cast<std::size_t>(n);
            for (int i = touched_begin; i < touched_end; ++i) ys[i] = 0.0;
            auto add = [&](std::size_t t, double degree) {
                const std::size_t row = side * count + t;
                const int b = s.begin[row], e = s.end[row];
                const double* m = s.table.data() + row * static_cast<std::size_t>(n);
                if (book) {
                    for (int i = b; i < e; ++i) {
                        const double c = m[i] < degree ? m[i] : degree;  // nan_min(m, degree): degree is not NaN
                        ys[i] = c > ys[i] ? c : ys[i];
                    }
                } else {
                    for (int i = b; i < e; ++i) ys[i] = apply(settings.aggregation, ys[i], apply(imp, m[i], degree));
                }
            };
            if (collapsible_[o]) {
                for (std::size_t t = 0; t < count; ++t)
                    if (degrees[t] > 0) add(t, degrees[t]);
            } else {
                for (const auto& a : ws.acts[o]) add(a.term, a.degree);
            }
        }
        double value = 0;
        if (centroid) {
            double centroid_sum = 0, area = 0;
            detail::centroid_sums(y, 0, touched_begin, touched_end, v.minimum, dx, centroid_sum, area);
            value = area == 0 ? detail::nan : centroid_sum / area;
        } else {
            const double* yr = y + (bisector ? n : 0);
            value = defuzzify_samples([y](int i) { return y[i]; }, [yr](int r) { return yr[r]; }, v.minimum, v.maximum,
                                      settings.defuzzification);
        }
        return detail::finish_output(true, value, settings, previous, v.minimum, v.maximum);
    }

    engine spec_;
    std::vector<std::size_t> input_offsets_, output_term_offsets_;
    std::vector<membership_function> input_functions_, output_functions_;
    std::vector<flat_node> program_;
    std::vector<std::size_t> chain_;
    struct flat_conclusion {
        std::size_t output, term, slot;  // slot: output_term_offsets_[output] + term
        bool collapsible;                // collapsible_[output]
    };
    std::vector<flat_conclusion> consequents_;
    std::vector<flat_rule> rules_;
    std::vector<t_norm> implication_;
    std::vector<bool> collapsible_;
    std::vector<sampled_output> samples_;
    std::size_t depth_ = 0, sample_room_ = 0;
    bool negations_ = false;
};

inline result<std::vector<double>> engine::try_evaluate(std::span<const double> crisp) const {
    auto compiled = runtime_engine::try_make(*this);
    if (!compiled) return compiled.error();
    return compiled->try_evaluate(crisp);
}
inline std::vector<double> engine::evaluate(std::span<const double> crisp) const { return try_evaluate(crisp).value(); }

}  // namespace vigil::inline VIGIL_ABI::fuzzy
