// vigil/fusion/fuzzy/detail/math.hpp — constexpr exp, log and pow for the membership functions.
// At run time these call <cmath> (so values are bit-identical to fuzzylite's); inside a constant
// evaluation, where <cmath> is not constexpr in C++20, they use the series below (relative error
// below 1e-15 over the ranges membership functions use).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI::fuzzy::detail {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();

constexpr bool is_nan(double x) { return x != x; }
constexpr bool is_finite(double x) { return !(x != x || x == inf || x == -inf); }
constexpr double abs(double x) { return x < 0 ? -x : x; }

/// 2^k for an integer k in the range of normal doubles, built from the bit pattern.
constexpr double pow2(int k) {
    if (k < -1022) return 0.0;
    if (k > 1023) return inf;
    return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
}

constexpr double exp_series(double x) {
    if (is_nan(x)) return nan;
    if (x > 709.8) return inf;
    if (x < -745.0) return 0.0;
    // x = k ln2 + r, |r| <= ln2 / 2; exp(r) by Taylor series to 1e-17.
    constexpr double ln2 = 0.693147180559945309417232121458176568;
    const double kd = x / ln2;
    const int k = static_cast<int>(kd < 0 ? kd - 0.5 : kd + 0.5);
    const double r = x - k * ln2;
    double term = 1.0, sum = 1.0;
    for (int n = 1; n < 30; ++n) {
        term *= r / n;
        sum += term;
        if (abs(term) < 1e-18 * sum) break;
    }
    // Split the scale so that results near the subnormal range stay finite.
    const int half = k / 2;
    return sum * pow2(half) * pow2(k - half);
}

constexpr double log_series(double x) {
    if (is_nan(x) || x < 0) return nan;
    if (x == 0) return -inf;
    if (x == inf) return inf;
    // x = m 2^e with m in [1, 2), then ln x = e ln2 + 2 atanh((m - 1) / (m + 1)).
    const auto bits = std::bit_cast<std::uint64_t>(x);
    int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
    double m = std::bit_cast<double>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);
    if (e == -1023) return log_series(x * 4503599627370496.0) - 52 * 0.693147180559945309417232121458176568;  // subnormal
    if (m > 1.41421356237309504880) {
        m /= 2;
        ++e;
    }
    const double z = (m - 1) / (m + 1), z2 = z * z;
    double term = z, sum = 0;
    for (int n = 1; n < 200; n += 2) {
        sum += term / n;
        term *= z2;
        if (abs(term) < 1e-18) break;
    }
    return e * 0.693147180559945309417232121458176568 + 2 * sum;
}

constexpr double exp(double x) {
    if (std::is_constant_evaluated()) return exp_series(x);
    return std::exp(x);
}

/// pow(a, b) for the exponents membership functions use (a >= 0, b real).
constexpr double pow(double a, double b) {
    if (std::is_constant_evaluated()) {
        if (b == 2.0) return a * a;
        if (a == 0.0) return b > 0 ? 0.0 : (b == 0 ? 1.0 : inf);
        if (a < 0) return nan;
        return exp_series(b * log_series(a));
    }
    return std::pow(a, b);
}

// fuzzylite 6's comparisons (fl::Op::isEq & co.): two values closer than `tolerance` are equal.
constexpr bool near(double a, double b, double tolerance) {
    return a == b || abs(a - b) < tolerance || (a != a && b != b);
}
constexpr bool less(double a, double b, double tolerance) { return !near(a, b, tolerance) && a < b; }
constexpr bool less_equal(double a, double b, double tolerance) { return near(a, b, tolerance) || a < b; }
constexpr bool greater(double a, double b, double tolerance) { return !near(a, b, tolerance) && a > b; }
constexpr bool greater_equal(double a, double b, double tolerance) { return near(a, b, tolerance) || a > b; }

// fuzzylite's Op::min / Op::max: a NaN operand yields the other one. Written as one select
// around the plain comparison (a < b is false when a is NaN, giving b), which compilers emit
// without branches.
constexpr double nan_min(double a, double b) { return b != b ? a : (a < b ? a : b); }
constexpr double nan_max(double a, double b) { return b != b ? a : (a > b ? a : b); }

}  // namespace vigil::inline VIGIL_ABI::fuzzy::detail
