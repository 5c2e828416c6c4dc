// vigil/fusion/mass_function.hpp — a basic belief assignment m: 2^W -> [0, 1] (Sect. 7.6,
// Eq. 7.21-7.23) over a compile-time frame, storing only its focal sets (the sets of non-zero
// mass) in a fixed capacity: a 16-hypothesis frame costs what its focal sets cost, not 2^16
// masses, and nothing is allocated, so it works in constexpr and on targets without a heap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <span>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/fusion/detail/focal_list.hpp"
#include "vigil/fusion/frame_of_discernment.hpp"

namespace vigil::inline VIGIL_ABI {

/// The number of non-empty subsets of Frame, 2^N - 1: the most focal sets a mass function can have.
template <frame_of_discernment Frame>
inline constexpr std::uint64_t non_empty_subsets =
    Frame::names.size() == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << Frame::names.size()) - 1;

/// The default capacity of a mass function: every non-empty subset for frames of up to 5
/// hypotheses (such a mass function never overflows), 32 focal sets for larger frames.
template <frame_of_discernment Frame>
inline constexpr std::size_t default_focal_capacity =
    non_empty_subsets<Frame> < 32 ? static_cast<std::size_t>(non_empty_subsets<Frame>) : 32;

/// A basic belief assignment over Frame with at most Capacity focal sets, each of positive mass.
/// m(empty) = 0 (Eq. 7.22) holds by construction; every mass is in [0, 1] and the masses sum to 1
/// (Eq. 7.23) once validate()d: the list constructor validates; add() lets a caller build a mass
/// function step by step and validate it at the end (Dempster's rule validates its sources).
///
/// Capacity: a mass function that would need more than Capacity focal sets is an error. add()
/// and the constructors fail with vigil::error (thrown, or the failure handler without
/// exceptions); Dempster's rule reports it as its try_ form's error (dempster_shafer.hpp).
template <frame_of_discernment Frame, std::size_t Capacity = default_focal_capacity<Frame>>
class mass_function {
    static_assert(Capacity >= 1 && Capacity <= non_empty_subsets<Frame>,
                  "a mass function holds 1 to 2^N - 1 focal sets (the non-empty subsets of its frame)");

public:
    using frame_type = Frame;
    using subset_type = subset<Frame>;
    using hypothesis = typename Frame::hypothesis;
    using element_type = focal_element<Frame>;
    static constexpr std::size_t capacity = Capacity;

    /// No focal sets yet (not a valid assignment until masses summing to 1 are added).
    constexpr mass_function() = default;
    /// The listed masses (masses of a set listed twice add up); fails unless the result is valid.
    constexpr mass_function(std::initializer_list<element_type> masses) {
        for (const auto& [set, mass] : masses) add(set, mass);
        validate();
    }
    /// Total ignorance, m(W) = 1: the neutral element of Dempster's rule.
    [[nodiscard]] static constexpr mass_function vacuous() { return {{subset_type::whole_frame(), 1.0}}; }

    /// Adds `mass` to m(set). Fails for the empty set (Eq. 7.22), for a mass outside [0, 1] or NaN,
    /// and when `set` would be focal set number Capacity + 1.
    constexpr void add(subset_type set, double mass) {
        if (set.is_empty()) fail("mass_function: mass " + std::to_string(mass) + " on the empty set, expected 0 (Eq. 7.22)");
        if (!(mass >= 0.0 && mass <= 1.0))  // also rejects NaN
            fail("mass_function: mass of set " + to_string(set) + " is " + std::to_string(mass) + ", expected a value in [0, 1]");
        if (!focal_.accumulate(set, mass))
            fail("mass_function: set " + to_string(set) + " would be focal set " + std::to_string(Capacity + 1) +
                 ", beyond the capacity of " + std::to_string(Capacity) + "; use mass_function<Frame, N> with a larger N");
    }

    /// Fails unless every mass is in [0, 1] and the masses sum to 1 within `tolerance` (Eq. 7.23).
    constexpr void validate(double tolerance = 1e-9) const {
        double total = 0;
        for (const auto& [set, mass] : elements()) {
            if (!(mass >= 0.0 && mass <= 1.0))
                fail("mass_function: mass of set " + to_string(set) + " is " + std::to_string(mass) + ", expected a value in [0, 1]");
            total += mass;
        }
        if (!(total >= 1.0 - tolerance && total <= 1.0 + tolerance))
            fail("mass_function: masses sum to " + std::to_string(total) + ", expected 1 (Eq. 7.23)");
    }

    /// m(A): its mass when A is focal, else 0.
    [[nodiscard]] constexpr double operator[](subset_type a) const { return focal_.mass_of(a); }
    /// The focal elements, sorted by their sets' bits.
    [[nodiscard]] constexpr std::span<const element_type> elements() const { return focal_.elements(); }
    [[nodiscard]] constexpr std::size_t size() const { return elements().size(); }
    [[nodiscard]] constexpr auto begin() const { return elements().begin(); }
    [[nodiscard]] constexpr auto end() const { return elements().end(); }

    /// Belief of A: the total mass of the focal sets inside A.
    [[nodiscard]] constexpr double belief(subset_type a) const {
        double b = 0;
        for (const auto& [set, mass] : elements())
            if (set.is_subset_of(a)) b += mass;
        return b;
    }
    /// Plausibility of A: the total mass of the focal sets that intersect A (1 - belief of not A).
    [[nodiscard]] constexpr double plausibility(subset_type a) const {
        double p = 0;
        for (const auto& [set, mass] : elements())
            if (set.intersects(a)) p += mass;
        return p;
    }
    /// Smets' pignistic probability of h: each focal set's mass shared equally by its members.
    [[nodiscard]] constexpr double pignistic(hypothesis h) const {
        double p = 0;
        for (const auto& [set, mass] : elements())
            if (set.contains(h)) p += mass / static_cast<double>(set.size());
        return p;
    }

    friend constexpr bool operator==(const mass_function&, const mass_function&) = default;

private:
    detail::focal_list<Frame, Capacity> focal_;
};

/// Prints the focal elements: "{m({T})=0.75, m({NT})=0.15, m({T, NT})=0.1}".
template <class Traits, frame_of_discernment Frame, std::size_t Capacity>
std::basic_ostream<char, Traits>& operator<<(std::basic_ostream<char, Traits>& os, const mass_function<Frame, Capacity>& m) {
    os << '{';
    for (std::size_t i = 0; i < m.size(); ++i) os << (i == 0 ? "" : ", ") << "m(" << m.elements()[i].set << ")=" << m.elements()[i].mass;
    return os << '}';
}

}  // namespace vigil::inline VIGIL_ABI
