// vigil/fusion/fuzzy/defuzzifier.hpp — from an aggregated output fuzzy set to one crisp number
// (book Sect. 8.5): centroid (Eq. 8.18), bisector (Eq. 8.20), smallest / largest / mean of
// maximum (Eq. 8.19).
//
// All five sample the output range [min, max] at `resolution` midpoints
//   dx = (max - min) / resolution,  x_i = min + (i + 0.5) dx,  i = 0 .. resolution - 1,
// exactly as fuzzylite 6 does, so results agree with fuzzylite's to rounding:
//   centroid  sum(x_i mu_i) / sum(mu_i)        (the integrals of Eq. 8.18 as midpoint sums);
//             NaN when every mu_i is 0.
//   bisector  walks in from both ends, adding one sample to whichever side has the smaller
//             area (ties, within 1e-6, go left), then returns (A_left x_right + A_right x_left)
//             / (A_left + A_right) where x_left, x_right are the last samples taken: the point
//             that splits the area in two halves (Eq. 8.20); NaN when all mu_i are 0.
//   smallest_of_maximum  the first sample whose mu is the maximum (a later one must exceed it by
//             more than 1e-6 to replace it);
//   largest_of_maximum   the last sample whose mu is within 1e-6 of, or above, the maximum so far;
//   mean_of_maximum      the middle of the first plateau of maximal samples: (M_l + M_r) / 2 in
//             Eq. 8.19's notation. With all mu = 0 these return the first / last / middle sample.
// Whether any rule fired is decided before defuzzification (see output_variable::default_value).
#pragma once

#include <string_view>

#include "vigil/core/error.hpp"
#include "vigil/fusion/fuzzy/detail/math.hpp"
#include "vigil/fusion/fuzzy/membership.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy {

enum class defuzzifier_kind : unsigned char {
    centroid,             // Eq. 8.18, the book's choice
    bisector,             // Eq. 8.20
    smallest_of_maximum,  // SOM, M_l of Eq. 8.19
    largest_of_maximum,   // LOM, M_r of Eq. 8.19
    mean_of_maximum,      // MOM, Eq. 8.19
};

/// fuzzylite's default resolution of its integral defuzzifiers.
inline constexpr int default_resolution = 100;

struct defuzzifier {
    defuzzifier_kind kind = defuzzifier_kind::centroid;
    int resolution = default_resolution;  // number of samples of the output range, >= 1
    friend constexpr bool operator==(const defuzzifier&, const defuzzifier&) = default;
};

constexpr defuzzifier centroid(int resolution = default_resolution) { return {defuzzifier_kind::centroid, resolution}; }
constexpr defuzzifier bisector(int resolution = default_resolution) { return {defuzzifier_kind::bisector, resolution}; }
constexpr defuzzifier smallest_of_maximum(int resolution = default_resolution) {
    return {defuzzifier_kind::smallest_of_maximum, resolution};
}
constexpr defuzzifier largest_of_maximum(int resolution = default_resolution) {
    return {defuzzifier_kind::largest_of_maximum, resolution};
}
constexpr defuzzifier mean_of_maximum(int resolution = default_resolution) {
    return {defuzzifier_kind::mean_of_maximum, resolution};
}

constexpr std::string_view fll_name(defuzzifier_kind k) {
    switch (k) {
        case defuzzifier_kind::centroid: return "Centroid";
        case defuzzifier_kind::bisector: return "Bisector";
        case defuzzifier_kind::smallest_of_maximum: return "SmallestOfMaximum";
        case defuzzifier_kind::largest_of_maximum: return "LargestOfMaximum";
        case defuzzifier_kind::mean_of_maximum: return "MeanOfMaximum";
    }
    return "?";
}

/// Defuzzifies a fuzzy set given by its samples: `left(i)` is its membership at
/// x_i = minimum + (i + 0.5) dx and `right(r)` at maximum - (r + 0.5) dx (only the bisector walks
/// in from the right; the two points are computed differently and may differ by rounding, so a
/// set sampled in advance keeps both). fuzzylite's loops, in its order, with its expressions.
/// Preconditions (defuzzify checks them): n >= 1, a finite range with minimum < maximum.
template <class Left, class Right>
constexpr double defuzzify_samples(const Left& left, const Right& right, double minimum, double maximum, defuzzifier d) {
    using namespace detail;
    constexpr double tol = comparison_tolerance;
    const int n = d.resolution;
    const double dx = (maximum - minimum) / n;
    switch (d.kind) {
        case defuzzifier_kind::centroid: {
            double area = 0, centroid_sum = 0;
            for (int i = 0; i < n; ++i) {
                const double x = minimum + (i + 0.5) * dx;
                const double y = left(i);
                centroid_sum += y * x;
                area += y;
            }
            if (area == 0) return nan;  // no evidence anywhere (0/0 in fuzzylite)
            return centroid_sum / area;
        }
        case defuzzifier_kind::bisector: {
            int counter = n, l = 0, r = 0;
            double left_area = 0, right_area = 0, x_left = minimum, x_right = maximum;
            while (counter-- > 0) {
                if (less_equal(left_area, right_area, tol)) {
                    x_left = minimum + (l + 0.5) * dx;
                    left_area += left(l);
                    ++l;
                } else {
                    x_right = maximum - (r + 0.5) * dx;
                    right_area += right(r);
                    ++r;
                }
            }
            if (left_area + right_area == 0) return nan;
            return (left_area * x_right + right_area * x_left) / (left_area + right_area);
        }
        case defuzzifier_kind::smallest_of_maximum: {
            double ymax = -1.0, x_smallest = minimum;
            for (int i = 0; i < n; ++i) {
                const double x = minimum + (i + 0.5) * dx;
                const double y = left(i);
                if (greater(y, ymax, tol)) {
                    x_smallest = x;
                    ymax = y;
                }
            }
            return x_smallest;
        }
        case defuzzifier_kind::largest_of_maximum: {
            double ymax = -1.0, x_largest = maximum;
            for (int i = 0; i < n; ++i) {
                const double x = minimum + (i + 0.5) * dx;
                const double y = left(i);
                if (greater_equal(y, ymax, tol)) {
                    ymax = y;
                    x_largest = x;
                }
            }
            return x_largest;
        }
        case defuzzifier_kind::mean_of_maximum: {
            double ymax = -1.0, x_smallest = minimum, x_largest = maximum;
            bool same_plateau = false;
            for (int i = 0; i < n; ++i) {
                const double x = minimum + (i + 0.5) * dx;
                const double y = left(i);
                if (greater(y, ymax, tol)) {
                    ymax = y;
                    x_smallest = x;
                    x_largest = x;
                    same_plateau = true;
                } else if (same_plateau && near(y, ymax, tol)) {
                    x_largest = x;
                } else if (less(y, ymax, tol)) {
                    same_plateau = false;
                }
            }
            return 0.5 * (x_largest + x_smallest);
        }
    }
    return nan;
}

/// Defuzzifies the fuzzy set `mu` (any callable double -> double) over [minimum, maximum].
/// Throws vigil::error for a resolution below 1 or a range that is not finite and increasing.
template <class Membership>
constexpr double defuzzify(const Membership& mu, double minimum, double maximum, defuzzifier d) {
    using namespace detail;
    if (d.resolution < 1) fail("fuzzy defuzzify: resolution must be at least 1");
    if (!is_finite(minimum + maximum) || !(minimum < maximum))
        fail("fuzzy defuzzify: expected a finite output range with minimum < maximum");
    const double dx = (maximum - minimum) / d.resolution;
    return defuzzify_samples([&](int i) { return mu(minimum + (i + 0.5) * dx); },
                             [&](int r) { return mu(maximum - (r + 0.5) * dx); }, minimum, maximum, d);
}

}  // namespace vigil::inline VIGIL_ABI::fuzzy
