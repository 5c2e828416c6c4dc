// vigil/fusion/fuzzy/rule.hpp — IF-THEN rules in C++ notation (book Eq. 8.10, Sect. 8.4):
//
//   if_(yaw.is(left) && angle.is(right_lane)).then(risk.is(very_high))
//   if_(eye.is(closed) || nodding.is(nodding_now)).then(risk.is(high)).with(0.8)
//   if_(!yaw.is(centre)).then(risk.is(medium))      // same as yaw.is_not(centre)
//
// `&&` is the conjunction t-norm, `||` the disjunction s-norm, `!` is 1 - x, `.with(w)` a rule
// weight in [0, 1] multiplying the antecedent's degree. Every proposition's type carries its
// variable's tag, so the engine checks at compile time that each rule names only its variables.
#pragma once

#include <cstddef>
#include <type_traits>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/norms.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

// An evaluation context (the engine's) offers membership<Tag>(term), the degree of a term of the
// variable tagged Tag, and conjoin(a, b) / disjoin(a, b), its t-norm and s-norm.

/// "variable Tag is term": reads the term's membership degree from the evaluation context.
template <class Tag>
struct is_expr {
    std::size_t term;
    template <class Context>
    constexpr double operator()(const Context& c) const { return c.template membership<Tag>(term); }
    template <class... Tags>
    static constexpr bool uses_only = (std::is_same_v<Tag, Tags> || ...);
};

template <class E>
struct not_expr {
    E operand;
    template <class Context>
    constexpr double operator()(const Context& c) const { return 1.0 - operand(c); }
    template <class... Tags>
    static constexpr bool uses_only = E::template uses_only<Tags...>;
};

template <class L, class R>
struct and_expr {
    L left;
    R right;
    template <class Context>
    constexpr double operator()(const Context& c) const { return c.conjoin(left(c), right(c)); }
    template <class... Tags>
    static constexpr bool uses_only = L::template uses_only<Tags...> && R::template uses_only<Tags...>;
};

template <class L, class R>
struct or_expr {
    L left;
    R right;
    template <class Context>
    constexpr double operator()(const Context& c) const { return c.disjoin(left(c), right(c)); }
    template <class... Tags>
    static constexpr bool uses_only = L::template uses_only<Tags...> && R::template uses_only<Tags...>;
};

template <class T>
struct is_antecedent_t : std::false_type {};
template <class Tag>
struct is_antecedent_t<is_expr<Tag>> : std::true_type {};
template <class E>
struct is_antecedent_t<not_expr<E>> : std::true_type {};
template <class L, class R>
struct is_antecedent_t<and_expr<L, R>> : std::true_type {};
template <class L, class R>
struct is_antecedent_t<or_expr<L, R>> : std::true_type {};

/// An expression over input propositions (the IF part of a rule).
template <class T>
concept antecedent = is_antecedent_t<T>::value;

template <antecedent L, antecedent R>
constexpr and_expr<L, R> operator&&(L l, R r) { return {l, r}; }
template <antecedent L, antecedent R>
constexpr or_expr<L, R> operator||(L l, R r) { return {l, r}; }
template <antecedent E>
constexpr not_expr<E> operator!(E e) { return {e}; }

/// "output variable Tag is term" (the THEN part).
template <class Tag>
struct consequent {
    std::size_t term;
};

template <antecedent A, class OutputTag>
struct rule {
    using antecedent_type = A;
    using output_tag = OutputTag;
    A condition;
    std::size_t term;
    double weight = 1.0;
    /// The same rule with weight w (0 <= w <= 1; fuzzylite's "with w").
    constexpr rule with(double w) const {
        if (!(w >= 0.0 && w <= 1.0)) fail("fuzzy rule: expected a weight in [0, 1]");
        rule r = *this;
        r.weight = w;
        return r;
    }
};

template <antecedent A>
struct rule_builder {
    A condition;
    template <class OutputTag>
    constexpr rule<A, OutputTag> then(consequent<OutputTag> c) const { return {condition, c.term, 1.0}; }
};

/// Starts a rule: if_(antecedent).then(consequent).
template <antecedent A>
constexpr rule_builder<A> if_(A a) { return {a}; }

}  // namespace vigil::inline VIGIL_ABI::fuzzy
