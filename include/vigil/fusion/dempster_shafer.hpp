// vigil/fusion/dempster_shafer.hpp — Dempster-Shafer evidence combination (Sect. 7.6,
// Eq. 7.21-7.25): Dempster's rule over sparse mass functions of a compile-time frame, its
// conflict K, the temporal mass averaging of Eq. 7.24, and the book's vehicle frame with the
// masses of Table 7.1. Everything but the try_ forms is constexpr; nothing allocates.
//
// Errors: total conflict (K = 1) and a combination with more focal sets than the mass function's
// capacity are data errors: try_dempster_combine returns them as a vigil::result, and
// dempster_combine fails with the same vigil::error (it is try_dempster_combine(...).value(), but
// constexpr). Invalid masses, no sources and bad weights are broken preconditions: fail().
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/fusion/detail/focal_list.hpp"
#include "vigil/fusion/frame_of_discernment.hpp"
#include "vigil/fusion/mass_function.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail {
template <class T>
inline constexpr bool is_mass_function = false;
template <frame_of_discernment Frame, std::size_t Capacity>
inline constexpr bool is_mass_function<mass_function<Frame, Capacity>> = true;
/// The element type of the span that `Sources` converts to, e.g. M for std::array<M, 3>.
template <class Sources>
using span_element = std::remove_cv_t<typename decltype(std::span(std::declval<const Sources&>()))::element_type>;
}  // namespace detail

/// A mass_function<Frame, Capacity> of any frame and capacity.
template <class Mass>
concept basic_belief_assignment = detail::is_mass_function<Mass>;

/// A contiguous sequence of mass functions of one type: std::array, std::vector, std::span, a C array.
template <class Sources>
concept mass_function_range = requires(const Sources& sources) { std::span(sources); } &&
                              basic_belief_assignment<detail::span_element<Sources>>;

/// The outcome of Dempster's rule: the normalised combination and the conflict K, the mass the
/// sources put on disjoint sets (Eq. 7.25's denominator is 1 - K).
template <basic_belief_assignment Mass>
struct combination {
    Mass combined;
    double conflict = 0;
};

namespace detail {

template <class Mass>
using focal_list_of = focal_list<typename Mass::frame_type, Mass::capacity>;

/// Calls visit(A ∩ B, m1(A) m2(B)) for every pair of focal sets: the products Eq. 7.25 sums.
template <class Mass, class Visit>
constexpr void for_each_product(const Mass& a, const Mass& b, Visit visit) {
    for (const auto& x : a)
        for (const auto& y : b) visit(x.set & y.set, x.mass * y.mass);
}

/// The mass function `sums` / `total` (every sum is at most the total, so every mass is in [0, 1]).
template <class Mass>
constexpr Mass normalised(const focal_list_of<Mass>& sums, double total) {
    Mass out;
    for (const auto& [set, mass] : sums.elements()) out.add(set, mass / total);
    return out;
}

enum class combination_failure { none, total_conflict, capacity };

template <class Mass>
struct combination_outcome {
    combination<Mass> value;
    combination_failure failure = combination_failure::none;
    std::size_t source = 1;        // the source whose addition failed
    std::size_t source_count = 2;  // of how many
};

/// a ⊕ b (Eq. 7.25 for two sources): the |F1| |F2| products of the focal sets pairwise, those
/// with equal intersections merged (a scan of at most Capacity sets each), the disjoint ones
/// summed into K, the rest normalised.
template <class Mass>
constexpr combination_failure combine_two(const Mass& a, const Mass& b, combination<Mass>& out) {
    a.validate();
    b.validate();
    focal_list_of<Mass> joint;
    double conflict = 0;
    bool fits = true;
    for_each_product(a, b, [&](auto set, double product) {
        if (set.is_empty()) conflict += product;
        else fits = joint.accumulate(set, product) && fits;
    });
    if (!fits) return combination_failure::capacity;
    // Normalise by the agreeing mass (= 1 - K up to rounding), so the result sums to 1 as exactly
    // as floating point allows. Nothing agrees: K = 1, and there is nothing to normalise.
    double agreement = 0;
    for (const auto& element : joint.elements()) agreement += element.mass;
    if (!(agreement > 0.0)) return combination_failure::total_conflict;
    out.combined = normalised<Mass>(joint, agreement);
    out.conflict = conflict;
    return combination_failure::none;
}

/// sources[0] ⊕ sources[1] ⊕ ...; the rule is associative and commutative, so pairwise steps give
/// Eq. 7.25's joint combination, and its conflict is 1 - prod(1 - K_i): the mass Eq. 7.25's
/// denominator removes when all sources are combined at once.
template <class Mass>
constexpr combination_outcome<Mass> combine_all(std::span<const Mass> sources) {
    if (sources.empty()) fail("dempster_combine: no sources, expected at least one mass function");
    combination_outcome<Mass> out;
    out.source_count = sources.size();
    sources[0].validate();
    out.value.combined = sources[0];
    double agreement = 1.0;
    for (std::size_t i = 1; i < sources.size(); ++i) {
        combination<Mass> step;
        out.failure = combine_two(out.value.combined, sources[i], step);
        if (out.failure != combination_failure::none) {
            out.source = i;
            return out;
        }
        agreement *= 1.0 - step.conflict;
        out.value.combined = step.combined;
    }
    out.value.conflict = 1.0 - agreement;
    return out;
}

template <class Mass>
constexpr combination_outcome<Mass> combine_pair(const Mass& a, const Mass& b) {
    combination_outcome<Mass> out;
    out.failure = combine_two(a, b, out.value);
    return out;
}

template <class Mass>
std::string failure_message(const combination_outcome<Mass>& outcome) {
    const std::string sources = outcome.source_count == 2 ? std::string("the two sources")
                                : outcome.source == 1     ? std::string("sources 0 and 1")
                                                          : "source " + std::to_string(outcome.source) +
                                                            " and the combination of sources 0 to " +
                                                            std::to_string(outcome.source - 1);
    if (outcome.failure == combination_failure::total_conflict)
        return "dempster_combine: " + sources +
               " are in total conflict (K = 1): every pair of their focal sets is disjoint, so Eq. 7.25 has "
               "nothing to normalise";
    return "dempster_combine: combining " + sources + " gives more than " + std::to_string(Mass::capacity) +
           " focal sets, the capacity of the mass function; use mass_function<Frame, N> with a larger N";
}

template <class Mass>
constexpr combination<Mass> value_or_fail(const combination_outcome<Mass>& outcome) {
    if (outcome.failure != combination_failure::none) fail(failure_message(outcome));
    return outcome.value;
}

template <class Mass>
result<combination<Mass>> to_result(const combination_outcome<Mass>& outcome) {
    if (outcome.failure != combination_failure::none) return vigil::error(failure_message(outcome));
    return outcome.value;
}

}  // namespace detail

/// Dempster's rule for two sources (the orthogonal sum of Eq. 7.25), or the error: total conflict
/// (K = 1), or more focal sets than Mass::capacity. Invalid masses fail (a precondition).
template <basic_belief_assignment Mass>
[[nodiscard]] result<combination<Mass>> try_dempster_combine(const Mass& a, const Mass& b) {
    return detail::to_result(detail::combine_pair(a, b));
}

/// try_dempster_combine(a, b).value(), usable in constant expressions: fails with the same error.
template <basic_belief_assignment Mass>
[[nodiscard]] constexpr combination<Mass> dempster_combine(const Mass& a, const Mass& b) {
    return detail::value_or_fail(detail::combine_pair(a, b));
}

/// Dempster's rule over several sources, m1 ⊕ m2 ⊕ ... (Eq. 7.25), in one array, vector or span.
/// `conflict` is the joint conflict 1 - prod(1 - K_i). No sources is a precondition failure.
template <mass_function_range Sources>
[[nodiscard]] result<combination<detail::span_element<Sources>>> try_dempster_combine(const Sources& sources) {
    return detail::to_result(detail::combine_all(std::span<const detail::span_element<Sources>>(sources)));
}

/// try_dempster_combine(sources).value(), usable in constant expressions.
template <mass_function_range Sources>
[[nodiscard]] constexpr combination<detail::span_element<Sources>> dempster_combine(const Sources& sources) {
    return detail::value_or_fail(detail::combine_all(std::span<const detail::span_element<Sources>>(sources)));
}

/// The conflict K of two sources alone, the mass of their disjoint pairs of focal sets: 1 means
/// dempster_combine(a, b) would fail. Never fails on valid masses.
template <basic_belief_assignment Mass>
[[nodiscard]] constexpr double dempster_conflict(const Mass& a, const Mass& b) {
    a.validate();
    b.validate();
    double conflict = 0;
    detail::for_each_product(a, b, [&](auto set, double product) {
        if (set.is_empty()) conflict += product;
    });
    return conflict;
}

/// Eq. 7.24: the weighted average of a source's masses over the last n frames,
/// m = sum(d_i m_i) / sum(d_i), which keeps its masses from jumping on one noisy frame. One
/// weight per frame, each finite and non-negative, with a positive sum; the union of the frames'
/// focal sets must fit the capacity. Breaking any of these fails.
template <mass_function_range History>
[[nodiscard]] constexpr detail::span_element<History> temporal_average(const History& history,
                                                                       std::span<const double> weights) {
    using mass = detail::span_element<History>;
    const std::span<const mass> frames(history);
    if (frames.empty() || frames.size() != weights.size())
        fail("temporal_average: expected one weight per frame and at least one frame, got " +
             std::to_string(frames.size()) + " frames and " + std::to_string(weights.size()) + " weights");
    detail::focal_list_of<mass> sums;
    double total = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (!(weights[i] >= 0.0 && weights[i] <= std::numeric_limits<double>::max()))
            fail("temporal_average: weight " + std::to_string(i) + " is " + std::to_string(weights[i]) +
                 ", expected a finite non-negative number");
        frames[i].validate();
        total += weights[i];
        for (const auto& [set, value] : frames[i])
            if (!sums.accumulate(set, weights[i] * value))
                fail("temporal_average: the frames have more than " + std::to_string(mass::capacity) +
                     " focal sets together, the capacity of the mass function; use mass_function<Frame, N> "
                     "with a larger N");
    }
    if (!(total > 0.0)) fail("temporal_average: the weights sum to 0, expected a positive sum");
    return detail::normalised<mass>(sums, total);
}

/// The book's vehicle decision (Sect. 7.6): the frame W = {T, NT}, its sets, and the default masses
/// of its three sources (Table 7.1), to override with your own where they do not fit.
namespace vehicle_evidence {

/// The status of a vehicle candidate, Table 7.1's rows: T, a target (a vehicle), or NT, none.
enum class status { target, non_target };
struct frame {
    using hypothesis = status;
    static constexpr std::array<std::string_view, 2> names{"T", "NT"};
};
using set = subset<frame>;
using mass = mass_function<frame>;  // capacity 3: every non-empty subset, it never overflows

inline constexpr set target = status::target;          // {T}
inline constexpr set non_target = status::non_target;  // {NT}
inline constexpr set unknown = set::whole_frame();     // U = {T, NT}: no opinion

/// Table 7.1, source 1: AGHaar combined with virtual symmetry (m1).
inline constexpr mass aghaar_symmetry{{target, 0.75}, {non_target, 0.15}, {unknown, 0.10}};
/// Table 7.1, source 2: corner features (m2). T is the maximum, when the corner count matches its
/// threshold; fewer corners move mass from T to NT, m2(U) stays (Sect. 7.6).
inline constexpr mass corner_features{{target, 0.55}, {non_target, 0.25}, {unknown, 0.20}};
/// Table 7.1, source 3: horizontal lines (m3); T is the maximum, as for m2.
inline constexpr mass horizontal_lines{{target, 0.65}, {non_target, 0.20}, {unknown, 0.15}};

}  // namespace vehicle_evidence
}  // namespace vigil::inline VIGIL_ABI
