// vigil/fusion/fuzzy/variable.hpp — compile-time linguistic variables (book Table 8.1): a name,
// a crisp range and named terms. The Tag type makes each variable a distinct type, so that a term
// of one variable cannot be used with another (that does not compile).
//
//   struct yaw_tag;
//   constexpr auto yaw = fuzzy::input<yaw_tag>("yaw", -65, 65,
//       fuzzy::term{"left", fuzzy::z_sigmoid(-15, 0.3)}, fuzzy::term{"centre", fuzzy::gaussian(0, 15)});
//   constexpr auto left = yaw["left"];   // a misspelt name is a compile error in constexpr
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/detail/math.hpp"
#include "vigil/fusion/fuzzy/detail/messages.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"
#include "vigil/fusion/fuzzy/output_settings.hpp"
#include "vigil/fusion/fuzzy/rule.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

/// A handle to term `index` of the variable tagged Tag.
template <class Tag>
struct term_ref {
    std::size_t index;
};

namespace detail {
/// A compile-time variable is written in code: a name, range or term list it cannot have is a
/// broken precondition and fails (a compile error in constexpr).
template <std::size_t N>
constexpr void check_variable(std::string_view name, double minimum, double maximum, const std::array<term, N>& terms) {
    if (name.empty()) fail("fuzzy variable: expected a non-empty name");
    if (!is_finite(minimum) || !is_finite(maximum) || !(minimum < maximum))
        fail("fuzzy variable: expected a finite range with minimum < maximum");
    for (std::size_t i = 0; i < N; ++i) {
        if (terms[i].name.empty()) fail("fuzzy variable: expected non-empty term names");
        for (std::size_t j = 0; j < i; ++j)
            if (terms[i].name == terms[j].name) fail("fuzzy variable: two terms have the same name");
    }
}
/// Fails for a term name the variable lacks, naming the variable, the name and the valid ones.
/// Not constexpr: reaching it in a constant expression is the compile error, and the compiler's
/// message names this function.
template <std::size_t N>
[[noreturn]] void unknown_term(std::string_view variable, std::string_view name, const std::array<term, N>& terms) {
    fail("fuzzy variable " + in_quotes(variable) + ": unknown term " + in_quotes(name) +
         " (expected one of: " + name_list(terms) + ")");
}
template <std::size_t N>
constexpr std::size_t find_term(std::string_view variable, const std::array<term, N>& terms, std::string_view name) {
    for (std::size_t i = 0; i < N; ++i)
        if (terms[i].name == name) return i;
    unknown_term(variable, name, terms);
}

/// What input and output variables share: a name, the crisp range [minimum, maximum] and N terms
/// looked up by name.
template <class Tag, std::size_t N>
struct variable_base {
    using tag = Tag;
    static constexpr std::size_t term_count = N;
    std::string_view name;
    double minimum;
    double maximum;
    std::array<term, N> terms;

    /// The term called `term_name`. Term names are written in code (rules are), so a name the
    /// variable lacks is a broken precondition: it fails with "fuzzy variable 'yaw': unknown term
    /// 'lft' (expected one of: left, centre, right)" (throws; a compile error in constexpr).
    constexpr term_ref<Tag> operator[](std::string_view term_name) const { return {find_term(name, terms, term_name)}; }
};
}  // namespace detail

/// An input variable: crisp range [minimum, maximum], N terms, what to do outside the range.
template <class Tag, std::size_t N>
struct input_variable : detail::variable_base<Tag, N> {
    out_of_range range_policy = out_of_range::clamp;

    /// The proposition "this variable is t" of a rule's antecedent.
    constexpr is_expr<Tag> is(term_ref<Tag> t) const { return {t.index}; }
    /// "this variable is not t": 1 - mu_t(x), fuzzylite's `not` hedge.
    constexpr not_expr<is_expr<Tag>> is_not(term_ref<Tag> t) const { return {{t.index}}; }
    constexpr input_variable with(out_of_range policy) const {
        input_variable v = *this;
        v.range_policy = policy;
        return v;
    }
};

/// An output variable: range, N terms and its aggregation / defuzzifier / no-rule-fired result.
template <class Tag, std::size_t N>
struct output_variable : detail::variable_base<Tag, N> {
    output_settings settings{};

    /// The consequent "this variable is t" of a rule.
    constexpr consequent<Tag> is(term_ref<Tag> t) const { return {t.index}; }
    constexpr output_variable with(defuzzifier d) const {
        output_variable v = *this;
        v.settings.defuzzification = d;
        return v;
    }
    constexpr output_variable with(s_norm aggregation) const {
        output_variable v = *this;
        v.settings.aggregation = aggregation;
        return v;
    }
    constexpr output_variable with(const output_settings& s) const {
        output_variable v = *this;
        v.settings = s;
        return v;
    }
    constexpr output_variable with_default(double value) const {
        output_variable v = *this;
        v.settings.default_value = value;
        return v;
    }
};

namespace detail {
/// input() and output(): the variable with its terms, checked (a compile error in constexpr).
template <class Variable, class... Terms>
constexpr Variable make_variable(std::string_view name, double minimum, double maximum, Terms... terms) {
    Variable v{{name, minimum, maximum, {term(terms)...}}};
    check_variable(name, minimum, maximum, v.terms);
    return v;
}
}  // namespace detail

template <class Tag, class... Terms>
constexpr input_variable<Tag, sizeof...(Terms)> input(std::string_view name, double minimum, double maximum,
                                                      Terms... terms) {
    static_assert(sizeof...(Terms) > 0, "a fuzzy input variable needs at least one term");
    return detail::make_variable<input_variable<Tag, sizeof...(Terms)>>(name, minimum, maximum, terms...);
}

template <class Tag, class... Terms>
constexpr output_variable<Tag, sizeof...(Terms)> output(std::string_view name, double minimum, double maximum,
                                                        Terms... terms) {
    static_assert(sizeof...(Terms) > 0, "a fuzzy output variable needs at least one term");
    return detail::make_variable<output_variable<Tag, sizeof...(Terms)>>(name, minimum, maximum, terms...);
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
