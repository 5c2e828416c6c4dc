// Dempster-Shafer evidence combination (Sect. 7.6, Eq. 7.21-7.25): basic belief assignments over
// a compile-time frame of discernment, Dempster's rule with its conflict, belief, plausibility and
// the temporal mass averaging of Eq. 7.24. Everything is constexpr.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <utility>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"

namespace vigil::inline VIGIL_ABI {

/// A subset of a frame of discernment with up to 16 hypotheses, as a bit mask: bit i set when
/// hypothesis i belongs to the set. 0 is the empty set; all bits set is the whole frame
/// ("unknown", U in Table 7.1).
using focal_set = std::uint32_t;

/// Mass of every subset of a frame of `Hypotheses` hypotheses (Eq. 7.21): a basic belief
/// assignment with m(empty) = 0 (7.22) and masses summing to 1 (7.23) once `validate`d.
template <std::size_t Hypotheses>
class mass_function {
    static_assert(Hypotheses >= 1 && Hypotheses <= 16, "frames of 1 to 16 hypotheses (2^16 subsets)");

public:
    static constexpr std::size_t hypotheses = Hypotheses;
    static constexpr std::size_t subsets = std::size_t{1} << Hypotheses;
    static constexpr focal_set frame = static_cast<focal_set>(subsets - 1);

    constexpr mass_function() = default;
    /// Masses for the listed sets; unlisted sets get 0. Throws vigil::error unless the result is a
    /// valid assignment (see validate).
    constexpr mass_function(std::initializer_list<std::pair<focal_set, double>> masses) {
        for (const auto& [set, value] : masses) {
            if (set > frame) fail("mass_function: set " + std::to_string(set) + " is outside the frame");
            mass_[set] += value;
        }
        validate();
    }

    /// Mass of `set`; throws vigil::error for a set outside the frame.
    [[nodiscard]] constexpr double operator[](focal_set set) const { return mass_[checked(set)]; }
    [[nodiscard]] constexpr double& operator[](focal_set set) { return mass_[checked(set)]; }

    /// Throws vigil::error unless every mass is finite and in [0, 1], m(empty) = 0 and the masses
    /// sum to 1 within `tolerance`.
    constexpr void validate(double tolerance = 1e-9) const {
        double total = 0;
        for (std::size_t s = 0; s < subsets; ++s) {
            const double v = mass_[s];
            if (!(v >= 0.0 && v <= 1.0))  // also rejects NaN
                fail("mass_function: mass of set " + std::to_string(s) + " is " + std::to_string(v) +
                     ", expected a value in [0, 1]");
            total += v;
        }
        if (mass_[0] != 0.0) fail("mass_function: the empty set has mass " + std::to_string(mass_[0]) + ", expected 0 (Eq. 7.22)");
        if (!(total >= 1.0 - tolerance && total <= 1.0 + tolerance))
            fail("mass_function: masses sum to " + std::to_string(total) + ", expected 1 (Eq. 7.23)");
    }

    /// Belief of A: the total mass of the non-empty subsets of A.
    [[nodiscard]] constexpr double belief(focal_set a) const {
        double b = 0;
        for (focal_set s = 1; s < subsets; ++s)
            if ((s & ~a) == 0) b += mass_[s];
        return b;
    }
    /// Plausibility of A: the total mass of the sets that intersect A.
    [[nodiscard]] constexpr double plausibility(focal_set a) const {
        double p = 0;
        for (focal_set s = 1; s < subsets; ++s)
            if ((s & a) != 0) p += mass_[s];
        return p;
    }
    /// Smets' pignistic probability of hypothesis h: each set's mass shared equally by its members.
    [[nodiscard]] constexpr double pignistic(std::size_t h) const {
        double p = 0;
        for (focal_set s = 1; s < subsets; ++s)
            if (s >> h & 1u) p += mass_[s] / std::popcount(s);
        return p;
    }

    friend constexpr bool operator==(const mass_function&, const mass_function&) = default;

private:
    static constexpr std::size_t checked(focal_set set) {
        if (set > frame) fail("mass_function: set " + std::to_string(set) + " is outside the frame of " +
                              std::to_string(Hypotheses) + " hypotheses");
        return set;
    }
    std::array<double, subsets> mass_{};
};

/// The outcome of Dempster's rule: the normalised combination and the conflict K, the mass the
/// sources put on disjoint sets (the denominator of Eq. 7.25 is 1 - K). When the sources contradict
/// each other completely (K = 1) there is nothing to normalise: `total_conflict` is true and
/// `combined` holds all its mass on the whole frame (no opinion), never a division by zero.
template <std::size_t Hypotheses>
struct combination {
    mass_function<Hypotheses> combined;
    double conflict = 0;
    bool total_conflict = false;
};

/// Dempster's rule of combination of two sources (the orthogonal sum of Eq. 7.25).
template <std::size_t Hypotheses>
[[nodiscard]] constexpr combination<Hypotheses> dempster_combine(const mass_function<Hypotheses>& a,
                                                                 const mass_function<Hypotheses>& b) {
    using mass = mass_function<Hypotheses>;
    a.validate();
    b.validate();
    std::array<double, mass::subsets> joint{};
    double conflict = 0;
    for (focal_set x = 1; x < mass::subsets; ++x) {
        if (a[x] == 0.0) continue;
        for (focal_set y = 1; y < mass::subsets; ++y) {
            const double product = a[x] * b[y];
            if ((x & y) == 0) conflict += product;
            else joint[x & y] += product;
        }
    }
    combination<Hypotheses> out;
    out.conflict = conflict;
    double agreement = 0;
    for (focal_set s = 1; s < mass::subsets; ++s) agreement += joint[s];
    if (agreement <= 0.0) {
        out.total_conflict = true;
        out.combined[mass::frame] = 1.0;
        return out;
    }
    // Normalise by the agreeing mass (= 1 - K up to rounding), so the result sums to 1 exactly as
    // far as floating point allows.
    for (focal_set s = 1; s < mass::subsets; ++s) out.combined[s] = joint[s] / agreement;
    return out;
}

/// Dempster's rule over several sources, m1 ⊕ m2 ⊕ ... (the rule is associative and commutative).
/// `conflict` is the total conflict of the joint combination, 1 - prod(1 - K_i), which equals
/// the mass Eq. 7.25's denominator removes when all sources are combined at once.
template <std::size_t Hypotheses>
[[nodiscard]] constexpr combination<Hypotheses> dempster_combine(std::span<const mass_function<Hypotheses>> sources) {
    if (sources.empty()) fail("dempster_combine: no sources");
    combination<Hypotheses> out;
    out.combined = sources[0];
    out.combined.validate();
    double agreement = 1.0;
    for (std::size_t i = 1; i < sources.size(); ++i) {
        const auto step = dempster_combine(out.combined, sources[i]);
        if (step.total_conflict) return step;
        agreement *= 1.0 - step.conflict;
        out.combined = step.combined;
    }
    out.conflict = 1.0 - agreement;
    return out;
}

/// Eq. 7.24: the weighted average of the masses of the last n frames, m = sum(d_i m_i) / sum(d_i),
/// which keeps a source's masses from jumping on one noisy frame. Weights must be finite and
/// non-negative with a positive sum.
template <std::size_t Hypotheses>
[[nodiscard]] constexpr mass_function<Hypotheses> temporal_average(std::span<const mass_function<Hypotheses>> history,
                                                                   std::span<const double> weights) {
    if (history.empty() || history.size() != weights.size())
        fail("temporal_average: expected one weight per frame and at least one frame, got " +
             std::to_string(history.size()) + " frames and " + std::to_string(weights.size()) + " weights");
    mass_function<Hypotheses> out;
    double total = 0;
    for (std::size_t i = 0; i < history.size(); ++i) {
        if (!(weights[i] >= 0.0 && weights[i] < std::numeric_limits<double>::infinity())) fail("temporal_average: weight " + std::to_string(i) + " is not finite and non-negative");
        history[i].validate();
        total += weights[i];
        for (focal_set s = 1; s < mass_function<Hypotheses>::subsets; ++s) out[s] += weights[i] * history[i][s];
    }
    if (!(total > 0.0)) fail("temporal_average: the weights sum to 0");
    for (focal_set s = 1; s < mass_function<Hypotheses>::subsets; ++s) out[s] /= total;
    return out;
}

/// The frame of the book's vehicle decision (Sect. 7.6): W = {T, NT}.
namespace vehicle_evidence {
inline constexpr focal_set target = 0b01;      // T: a vehicle
inline constexpr focal_set non_target = 0b10;  // NT: no vehicle
inline constexpr focal_set unknown = 0b11;     // U = {T, NT}
using mass = mass_function<2>;
/// Table 7.1, the default masses of the three sources (overridable: pass your own).
inline constexpr std::pair<focal_set, double> aghaar_symmetry[] = {{target, 0.75}, {non_target, 0.15}, {unknown, 0.10}};
inline constexpr std::pair<focal_set, double> corner_features[] = {{target, 0.55}, {non_target, 0.25}, {unknown, 0.20}};
inline constexpr std::pair<focal_set, double> horizontal_lines[] = {{target, 0.65}, {non_target, 0.20}, {unknown, 0.15}};
template <std::size_t N>
[[nodiscard]] constexpr mass from_table(const std::pair<focal_set, double> (&row)[N]) {
    mass m;
    for (const auto& [set, value] : row) m[set] = value;
    m.validate();
    return m;
}
}  // namespace vehicle_evidence

template <std::size_t Hypotheses>
std::ostream& operator<<(std::ostream& os, const mass_function<Hypotheses>& m) {
    os << '{';
    bool first = true;
    for (focal_set s = 1; s < mass_function<Hypotheses>::subsets; ++s) {
        if (m[s] == 0.0) continue;
        os << (first ? "" : ", ") << "m(" << s << ")=" << m[s];
        first = false;
    }
    return os << '}';
}

}  // namespace vigil::inline VIGIL_ABI
