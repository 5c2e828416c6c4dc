// vigil/fusion/fuzzy/norms.hpp — t-norms (AND, implication) and s-norms (OR, aggregation) of the
// Mamdani engine (book Sect. 8.4.1-8.4.2: minimum implication, maximum aggregation), with the
// alternatives fuzzylite 6 offers under the same names.
#pragma once

#include <string_view>

#include "vigil/core/config.hpp"
#include "vigil/fusion/fuzzy/detail/math.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

/// Conjunction / implication operators.
enum class t_norm : unsigned char {
    minimum,             // min(a, b)                       (Eq. 8.17, the book's choice)
    algebraic_product,   // a b                             (product implication, Larsen)
    bounded_difference,  // max(0, a + b - 1)               (Lukasiewicz)
};
/// Disjunction / aggregation operators.
enum class s_norm : unsigned char {
    maximum,        // max(a, b)                 (Sect. 8.4.2, the book's choice)
    algebraic_sum,  // a + b - a b               (probabilistic sum)
    bounded_sum,    // min(1, a + b)
};

constexpr double apply(t_norm n, double a, double b) {
    switch (n) {
        case t_norm::minimum: return detail::nan_min(a, b);
        case t_norm::algebraic_product: return a * b;
        case t_norm::bounded_difference: return detail::nan_max(0.0, a + b - 1.0);
    }
    return detail::nan;
}
constexpr double apply(s_norm n, double a, double b) {
    switch (n) {
        case s_norm::maximum: return detail::nan_max(a, b);
        case s_norm::algebraic_sum: return a + b - (a * b);
        case s_norm::bounded_sum: return detail::nan_min(1.0, a + b);
    }
    return detail::nan;
}

constexpr std::string_view fll_name(t_norm n) {
    switch (n) {
        case t_norm::minimum: return "Minimum";
        case t_norm::algebraic_product: return "AlgebraicProduct";
        case t_norm::bounded_difference: return "BoundedDifference";
    }
    return "?";
}
constexpr std::string_view fll_name(s_norm n) {
    switch (n) {
        case s_norm::maximum: return "Maximum";
        case s_norm::algebraic_sum: return "AlgebraicSum";
        case s_norm::bounded_sum: return "BoundedSum";
    }
    return "?";
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
