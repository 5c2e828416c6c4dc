// vigil/fusion/fuzzy/static_engine.hpp — a Mamdani engine whose variables and rule base are
// known at compile time (book Sect. 8.4): the compiler checks every rule against the engine's
// variables, and the whole evaluation is usable in constant expressions.
//
//   constexpr auto engine = fuzzy::mamdani(fuzzy::inputs(yaw, distance), fuzzy::outputs(risk),
//       fuzzy::rules(if_(yaw.is(left) && distance.is(close)).then(risk.is(high)), ...));
//   constexpr double r = engine.evaluate({-30.0, 12.0})[0];
//
// rules(...) takes single rules and std::arrays of rules of one type (a generated table, such as
// the 45 rules of Sect. 8.6). A rule over a variable the engine does not have does not compile.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/detail/inference.hpp"
#include "vigil/fusion/fuzzy/detail/messages.hpp"
#include "vigil/fusion/fuzzy/mamdani_operators.hpp"
#include "vigil/fusion/fuzzy/rule.hpp"
#include "vigil/fusion/fuzzy/variable.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

template <class... V>
struct inputs_t {
    std::tuple<V...> variables;
};
template <class... V>
struct outputs_t {
    std::tuple<V...> variables;
};
template <class... R>
struct rules_t {
    std::tuple<R...> groups;
};

template <class... V>
constexpr inputs_t<V...> inputs(V... v) { return {{v...}}; }
template <class... V>
constexpr outputs_t<V...> outputs(V... v) { return {{v...}}; }
template <class... R>
constexpr rules_t<R...> rules(R... r) { return {{r...}}; }

/// The crisp outputs of one evaluation, in the order of outputs(...); fired[i] tells whether any
/// rule fired for output i (if not, values[i] is its default or previous value).
template <std::size_t N>
struct evaluation {
    std::array<double, N> values{};
    std::array<bool, N> fired{};
    constexpr double operator[](std::size_t i) const { return values[i]; }
};

namespace detail {
template <class T>
struct rule_group_traits {  // a single rule
    static constexpr std::size_t size = 1;
    static constexpr const T* begin(const T& r) { return &r; }
    using rule_type = T;
};
template <class T, std::size_t K>
struct rule_group_traits<std::array<T, K>> {
    static constexpr std::size_t size = K;
    static constexpr const T* begin(const std::array<T, K>& r) { return r.data(); }
    using rule_type = T;
};
template <class Tag, class... Tags>
constexpr std::size_t index_of() {
    constexpr bool found[] = {std::is_same_v<Tag, Tags>...};
    for (std::size_t i = 0; i < sizeof...(Tags); ++i)
        if (found[i]) return i;
    return sizeof...(Tags);
}
template <class... Tags>
constexpr bool distinct() {
    constexpr std::size_t first[] = {index_of<Tags, Tags...>()...};
    for (std::size_t i = 0; i < sizeof...(Tags); ++i)
        if (first[i] != i) return false;
    return true;
}
}  // namespace detail

template <class Inputs, class Outputs, class Rules>
class static_engine;

template <class... In, class... Out, class... R>
class static_engine<inputs_t<In...>, outputs_t<Out...>, rules_t<R...>> {
public:
    static constexpr std::size_t input_count = sizeof...(In);
    static constexpr std::size_t output_count = sizeof...(Out);
    static constexpr std::size_t rule_count = (std::size_t{0} + ... + detail::rule_group_traits<R>::size);
    static constexpr std::size_t input_term_count = (std::size_t{0} + ... + In::term_count);

    static_assert(sizeof...(In) > 0 && sizeof...(Out) > 0, "a fuzzy engine needs inputs and outputs");
    // The rule base's size is part of the type: an empty one is a compile error, not a run-time one.
    static_assert(rule_count > 0, "fuzzy engine: the rule base is empty, expected at least one rule");
    static_assert(detail::distinct<typename In::tag...>(), "two input variables of the engine have the same tag");
    static_assert(detail::distinct<typename Out::tag...>(), "two output variables of the engine have the same tag");
    static_assert((detail::rule_group_traits<R>::rule_type::antecedent_type::template uses_only<typename In::tag...> &&
                   ...),
                  "a rule names an input variable that is not among the engine's inputs");
    static_assert(((detail::index_of<typename detail::rule_group_traits<R>::rule_type::output_tag,
                                     typename Out::tag...>() < sizeof...(Out)) &&
                   ...),
                  "a rule concludes on an output variable that is not among the engine's outputs");

    std::tuple<In...> input_variables;
    std::tuple<Out...> output_variables;
    std::tuple<R...> rule_groups;
    mamdani_operators operators;

    /// Checks what the types cannot: term indices of rules (a term_ref built from a number) within
    /// their variables, rule weights in [0, 1], output resolutions >= 1. All are written in code, so
    /// a violation is a broken precondition: fail() (a compile error in a constant expression).
    constexpr static_engine(inputs_t<In...> in, outputs_t<Out...> out, rules_t<R...> r, mamdani_operators ops)
        : input_variables(in.variables), output_variables(out.variables), rule_groups(r.groups), operators(ops) {
        std::apply([](const auto&... v) { (check_resolution(v), ...); }, output_variables);
        check_rules(std::index_sequence_for<R...>{});
    }

    // Inputs evaluate() rejects are bad data: NaN, or outside the range under out_of_range::error.
    // try_evaluate returns their error ("fuzzy engine: input 'x' is NaN, expected a number", "...
    // input 'x' = 10.5 is outside its range [0, 10]"); evaluate fails with the same one (throws; a
    // compile error in a constant expression). evaluate is not try_evaluate(...).value() because
    // it is constexpr and vigil::result is not a literal type: both check by rejected_input() and
    // word the error by input_error(), so they cannot differ.

    /// Evaluates the engine for crisp inputs in the order of inputs(...).
    constexpr evaluation<output_count> evaluate(const std::array<double, input_count>& crisp) const {
        return evaluate(crisp, no_previous());
    }
    /// As evaluate(crisp), with the previous result for outputs that lock their previous value.
    constexpr evaluation<output_count> evaluate(const std::array<double, input_count>& crisp,
                                                const evaluation<output_count>& previous) const {
        if (const std::size_t i = rejected_input(crisp); i < input_count) fail(input_error(i, crisp[i]));
        return evaluate_accepted(crisp, previous);
    }
    /// evaluate(crisp), or the error of the first rejected input.
    result<evaluation<output_count>> try_evaluate(const std::array<double, input_count>& crisp) const {
        return try_evaluate(crisp, no_previous());
    }
    /// evaluate(crisp, previous), or the error of the first rejected input.
    result<evaluation<output_count>> try_evaluate(const std::array<double, input_count>& crisp,
                                                  const evaluation<output_count>& previous) const {
        if (const std::size_t i = rejected_input(crisp); i < input_count) return input_error(i, crisp[i]);
        return evaluate_accepted(crisp, previous);
    }

    /// The degree of every rule (weight x antecedent), in rule order, for crisp inputs; rejects the
    /// inputs evaluate() rejects, in the same way.
    constexpr std::array<double, rule_count> rule_degrees(const std::array<double, input_count>& crisp) const {
        if (const std::size_t i = rejected_input(crisp); i < input_count) fail(input_error(i, crisp[i]));
        return degrees_for(fuzzified(crisp));
    }
    /// rule_degrees(crisp), or the error of the first rejected input.
    result<std::array<double, rule_count>> try_rule_degrees(const std::array<double, input_count>& crisp) const {
        if (const std::size_t i = rejected_input(crisp); i < input_count) return input_error(i, crisp[i]);
        return degrees_for(fuzzified(crisp));
    }

    /// Counts the combinations of input terms (one term per input: prod N_k of them, 3,240 for
    /// Table 8.1) under which at least one rule holds when each chosen term has degree 1 and every
    /// other term degree 0. Equal to the product when the rule base is complete.
    constexpr std::size_t covered_combinations() const {
        std::array<std::size_t, input_count> choice{};
        constexpr std::array<std::size_t, input_count> sizes{In::term_count...};
        std::size_t covered = 0;
        for (;;) {
            context ctx{};
            ctx.conjunction = t_norm::minimum;
            ctx.disjunction = s_norm::maximum;
            std::size_t offset = 0;
            for (std::size_t k = 0; k < input_count; ++k) {
                ctx.mu[offset + choice[k]] = 1.0;
                offset += sizes[k];
            }
            const auto d = degrees_for(ctx, true);
            for (double v : d)
                if (v > 0.5) {
                    ++covered;
                    break;
                }
            std::size_t k = 0;
            while (k < input_count && ++choice[k] == sizes[k]) choice[k++] = 0;
            if (k == input_count) break;
        }
        return covered;
    }

    template <class Tag>
    static constexpr std::size_t input_index = detail::index_of<Tag, typename In::tag...>();
    template <class Tag>
    static constexpr std::size_t output_index = detail::index_of<Tag, typename Out::tag...>();

private:
    static constexpr std::array<std::size_t, input_count + 1> offsets = [] {
        std::array<std::size_t, input_count + 1> o{};
        constexpr std::array<std::size_t, input_count> sizes{In::term_count...};
        for (std::size_t k = 0; k < input_count; ++k) o[k + 1] = o[k] + sizes[k];
        return o;
    }();

    struct context {
        std::array<double, input_term_count> mu{};
        t_norm conjunction = t_norm::minimum;
        s_norm disjunction = s_norm::maximum;
        template <class Tag>
        constexpr double membership(std::size_t term) const {
            return mu[offsets[input_index<Tag>] + term];
        }
        constexpr double conjoin(double a, double b) const { return apply(conjunction, a, b); }
        constexpr double disjoin(double a, double b) const { return apply(disjunction, a, b); }
    };
    /// The same degrees with the book's operators (Sect. 8.4: AND = minimum, OR = maximum) fixed
    /// at compile time, so that a rule's antecedent compiles to a few min / max instructions
    /// instead of an operator switch per node.
    struct book_context {
        const context& c;
        template <class Tag>
        constexpr double membership(std::size_t term) const {
            return c.mu[offsets[input_index<Tag>] + term];
        }
        static constexpr double conjoin(double a, double b) { return detail::nan_min(a, b); }
        static constexpr double disjoin(double a, double b) { return detail::nan_max(a, b); }
    };
    /// book_context when no degree is NaN (the usual case: NaN inputs are rejected): fuzzylite's
    /// NaN-aware min / max are then the plain ones, one instruction each.
    struct book_context_no_nan {
        const context& c;
        template <class Tag>
        constexpr double membership(std::size_t term) const {
            return c.mu[offsets[input_index<Tag>] + term];
        }
        static constexpr double conjoin(double a, double b) { return a < b ? a : b; }
        static constexpr double disjoin(double a, double b) { return a > b ? a : b; }
    };
    static constexpr std::size_t output_term_count = (std::size_t{0} + ... + Out::term_count);
    static constexpr std::array<std::size_t, output_count + 1> output_offsets = [] {
        std::array<std::size_t, output_count + 1> o{};
        constexpr std::array<std::size_t, output_count> sizes{Out::term_count...};
        for (std::size_t k = 0; k < output_count; ++k) o[k + 1] = o[k] + sizes[k];
        return o;
    }();

    static constexpr evaluation<output_count> no_previous() {
        evaluation<output_count> none{};
        for (auto& v : none.values) v = detail::nan;
        return none;
    }

    /// The index of the first input evaluate() rejects (detail::rejected), or input_count.
    constexpr std::size_t rejected_input(const std::array<double, input_count>& crisp) const {
        const auto rejects = std::apply(
            [&](const auto&... v) {
                std::size_t k = 0;  // a braced list is evaluated left to right: v is input k
                return std::array<bool, input_count>{detail::rejected(crisp[k++], v.minimum, v.maximum, v.range_policy)...};
            },
            input_variables);
        for (std::size_t i = 0; i < input_count; ++i)
            if (rejects[i]) return i;
        return input_count;
    }
    /// The error of input i rejected at x (not constexpr: reaching it in a constant expression is
    /// the compile error).
    vigil::error input_error(std::size_t i, double x) const {
        return std::apply(
            [&](const auto&... v) {
                const std::array<std::string_view, input_count> names{v.name...};
                const std::array<double, input_count> lo{v.minimum...}, hi{v.maximum...};
                return detail::input_error(names[i], x, lo[i], hi[i]);
            },
            input_variables);
    }

    /// Evaluates inputs that rejected_input() accepted.
    constexpr evaluation<output_count> evaluate_accepted(const std::array<double, input_count>& crisp,
                                                         const evaluation<output_count>& previous) const {
        const context ctx = fuzzified(crisp);
        const bool book = ctx.conjunction == t_norm::minimum && ctx.disjunction == s_norm::maximum;
        bool any_nan = false;
        for (double m : ctx.mu) any_nan |= detail::is_nan(m);
        evaluation<output_count> out{};
        if (all_collapsible()) {
            // Maximum aggregation: only each output term's largest degree matters (collapsible).
            std::array<double, output_term_count> degrees{};
            if (book && !any_nan) fire_degrees(book_context_no_nan{ctx}, degrees, std::index_sequence_for<R...>{});
            else if (book) fire_degrees(book_context{ctx}, degrees, std::index_sequence_for<R...>{});
            else fire_degrees(ctx, degrees, std::index_sequence_for<R...>{});
            defuzzify_degrees(degrees, previous, out, std::index_sequence_for<Out...>{});
            return out;
        }
        std::array<std::array<detail::activation, rule_count>, output_count> acts{};
        std::array<std::size_t, output_count> counts{};
        if (book) fire(book_context{ctx}, acts, counts, std::index_sequence_for<R...>{});
        else fire(ctx, acts, counts, std::index_sequence_for<R...>{});
        defuzzify_all(acts, counts, previous, out, std::index_sequence_for<Out...>{});
        return out;
    }

    /// Whether every output aggregates by maximum, so that fired rules merge per term (detail::collapsible).
    constexpr bool all_collapsible() const {
        return std::apply(
            [&](const auto&... v) { return (detail::collapsible(v.settings.aggregation, operators.implication) && ...); },
            output_variables);
    }

    /// The membership degrees of accepted inputs, with the engine's operators.
    constexpr context fuzzified(const std::array<double, input_count>& crisp) const {
        context ctx{};
        ctx.conjunction = operators.conjunction;
        ctx.disjunction = operators.disjunction;
        fuzzify(crisp, ctx, std::index_sequence_for<In...>{});
        return ctx;
    }

    /// A context that evaluates a rule's antecedent only to see its propositions: each records
    /// whether its term index is within its variable's terms.
    struct term_check {
        bool* ok;
        static constexpr double conjoin(double, double) { return 0.0; }
        static constexpr double disjoin(double, double) { return 0.0; }
        template <class Tag>
        constexpr double membership(std::size_t term) const {
            constexpr std::array<std::size_t, input_count> sizes{In::term_count...};
            if (term >= sizes[input_index<Tag>]) *ok = false;
            return 0.0;
        }
    };

    template <class Variable>
    static constexpr void check_resolution(const Variable& v) {
        if (v.settings.defuzzification.resolution < 1)
            fail("fuzzy engine: output '" + std::string(v.name) + "' has a resolution below 1");
    }
    template <std::size_t... G>
    constexpr void check_rules(std::index_sequence<G...>) const {
        (check_group<G>(), ...);
    }
    template <std::size_t G>
    constexpr void check_group() const {
        using traits = detail::rule_group_traits<std::tuple_element_t<G, std::tuple<R...>>>;
        using rule_type = typename traits::rule_type;
        constexpr std::size_t o = output_index<typename rule_type::output_tag>;
        const auto* first = traits::begin(std::get<G>(rule_groups));
        for (std::size_t i = 0; i < traits::size; ++i) {
            bool terms_exist = true;
            (void)first[i].condition(term_check{&terms_exist});
            if (!terms_exist) fail("fuzzy engine: a rule's antecedent names a term the input variable does not have");
            if (first[i].term >= std::tuple_element_t<o, std::tuple<Out...>>::term_count)
                fail("fuzzy engine: a rule's consequent names a term the output variable does not have");
            if (!(first[i].weight >= 0.0 && first[i].weight <= 1.0)) fail("fuzzy engine: a rule weight is not in [0, 1]");
        }
    }

    template <std::size_t... I>
    constexpr void fuzzify(const std::array<double, input_count>& crisp, context& ctx, std::index_sequence<I...>) const {
        (fuzzify_one<I>(crisp[I], ctx), ...);
    }
    template <std::size_t I>
    constexpr void fuzzify_one(double x, context& ctx) const {
        using variable_type = std::tuple_element_t<I, std::tuple<In...>>;
        const auto& v = std::get<I>(input_variables);
        x = detail::fuzzified_at(x, v.minimum, v.maximum, v.range_policy);
        for (std::size_t t = 0; t < variable_type::term_count; ++t) ctx.mu[offsets[I] + t] = v.terms[t].function(x);
    }

    constexpr std::array<double, rule_count> degrees_for(const context& ctx, bool crisp = false) const {
        std::array<double, rule_count> d{};
        std::size_t k = 0;
        std::apply(
            [&](const auto&... group) {
                auto one = [&](const auto& g) {
                    using traits = detail::rule_group_traits<std::remove_cvref_t<decltype(g)>>;
                    const auto* first = traits::begin(g);
                    for (std::size_t i = 0; i < traits::size; ++i)
                        d[k++] = crisp ? first[i].condition(ctx) : first[i].weight * first[i].condition(ctx);
                };
                (one(group), ...);
            },
            rule_groups);
        return d;
    }

    /// Fires every rule (Eq. 8.17) and keeps, per output term, the largest degree of a rule that
    /// fired (0: none).
    template <class Context, std::size_t... G>
    constexpr void fire_degrees(const Context& ctx, std::array<double, output_term_count>& degrees,
                                std::index_sequence<G...>) const {
        (fire_degrees_group<G>(ctx, degrees), ...);
    }
    template <std::size_t G, class Context>
    constexpr void fire_degrees_group(const Context& ctx, std::array<double, output_term_count>& degrees) const {
        using traits = detail::rule_group_traits<std::tuple_element_t<G, std::tuple<R...>>>;
        constexpr std::size_t o = output_index<typename traits::rule_type::output_tag>;
        const auto* first = traits::begin(std::get<G>(rule_groups));
        for (std::size_t i = 0; i < traits::size; ++i) {
            const double degree = first[i].weight * first[i].condition(ctx);
            double& kept = degrees[output_offsets[o] + first[i].term];
            if (detail::fires(degree) && degree > kept) kept = degree;
        }
    }
    template <std::size_t... O>
    constexpr void defuzzify_degrees(const std::array<double, output_term_count>& degrees,
                                     const evaluation<output_count>& previous, evaluation<output_count>& result,
                                     std::index_sequence<O...>) const {
        (defuzzify_degrees_one<O>(degrees, previous.values[O], result), ...);
    }
    template <std::size_t O>
    constexpr void defuzzify_degrees_one(const std::array<double, output_term_count>& degrees, double previous,
                                         evaluation<output_count>& result) const {
        using variable_type = std::tuple_element_t<O, std::tuple<Out...>>;
        const auto& v = std::get<O>(output_variables);
        std::array<detail::activation, variable_type::term_count> acts{};
        std::array<membership_function, variable_type::term_count> functions{};
        std::size_t count = 0;
        for (std::size_t t = 0; t < variable_type::term_count; ++t) {
            functions[t] = v.terms[t].function;
            if (const double d = degrees[output_offsets[O] + t]; d > 0) acts[count++] = {t, d};
        }
        const auto out = detail::infer_output(functions.data(), acts.data(), count, v.minimum, v.maximum, v.settings,
                                              operators.implication, previous);
        result.values[O] = out.value;
        result.fired[O] = out.fired;
    }

    template <class Context, std::size_t... G>
    constexpr void fire(const Context& ctx, std::array<std::array<detail::activation, rule_count>, output_count>& acts,
                        std::array<std::size_t, output_count>& counts, std::index_sequence<G...>) const {
        (fire_group<G>(ctx, acts, counts), ...);
    }
    template <std::size_t G, class Context>
    constexpr void fire_group(const Context& ctx,
                              std::array<std::array<detail::activation, rule_count>, output_count>& acts,
                              std::array<std::size_t, output_count>& counts) const {
        using traits = detail::rule_group_traits<std::tuple_element_t<G, std::tuple<R...>>>;
        constexpr std::size_t o = output_index<typename traits::rule_type::output_tag>;
        const auto* first = traits::begin(std::get<G>(rule_groups));
        for (std::size_t i = 0; i < traits::size; ++i) {
            const double degree = first[i].weight * first[i].condition(ctx);
            if (detail::fires(degree)) acts[o][counts[o]++] = {first[i].term, degree};
        }
    }

    template <std::size_t... O>
    constexpr void defuzzify_all(std::array<std::array<detail::activation, rule_count>, output_count>& acts,
                                 const std::array<std::size_t, output_count>& counts,
                                 const evaluation<output_count>& previous, evaluation<output_count>& result,
                                 std::index_sequence<O...>) const {
        (defuzzify_one<O>(acts[O], counts[O], previous.values[O], result), ...);
    }
    template <std::size_t O>
    constexpr void defuzzify_one(std::array<detail::activation, rule_count>& acts, std::size_t count, double previous,
                                 evaluation<output_count>& result) const {
        using variable_type = std::tuple_element_t<O, std::tuple<Out...>>;
        const auto& v = std::get<O>(output_variables);
        std::array<membership_function, variable_type::term_count> functions{};
        for (std::size_t t = 0; t < variable_type::term_count; ++t) functions[t] = v.terms[t].function;
        const auto out = detail::infer_output(functions.data(), acts.data(), count, v.minimum, v.maximum, v.settings,
                                              operators.implication, previous);
        result.values[O] = out.value;
        result.fired[O] = out.fired;
    }
};

/// Builds a compile-time Mamdani engine. An empty rule base does not compile; a term index out of
/// range, a weight outside [0, 1] or a resolution below 1 fail (throw vigil::error; a compile
/// error in constexpr): they are written in code, broken preconditions.
template <class... In, class... Out, class... R>
constexpr auto mamdani(inputs_t<In...> in, outputs_t<Out...> out, rules_t<R...> r, mamdani_operators ops = {}) {
    return static_engine<inputs_t<In...>, outputs_t<Out...>, rules_t<R...>>(in, out, r, ops);
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
