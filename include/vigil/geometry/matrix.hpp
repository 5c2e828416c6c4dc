// Small fixed-size vectors and matrices for the camera model (Sect. 3.5): constexpr, row-major,
// no allocation, no Eigen. Meant for 2..4 dimensional geometry, not for linear algebra at large
// (the Eigen-based headers do that).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <iosfwd>  // operator<< below are templates: whoever has a stream has <ostream>

#include "vigil/core/config.hpp"

namespace vigil::inline VIGIL_ABI {

/// An R x C matrix of T in row-major order; `m(r, c)` is row r, column c.
template <class T, std::size_t R, std::size_t C>
struct fixed_matrix {
    std::array<T, R * C> values{};

    static constexpr std::size_t rows = R;
    static constexpr std::size_t cols = C;

    [[nodiscard]] constexpr T& operator()(std::size_t r, std::size_t c) noexcept { return values[r * C + c]; }
    [[nodiscard]] constexpr const T& operator()(std::size_t r, std::size_t c) const noexcept {
        return values[r * C + c];
    }
    /// Element i of a vector (a matrix with one column).
    [[nodiscard]] constexpr T& operator[](std::size_t i) noexcept
        requires(C == 1)
    {
        return values[i];
    }
    [[nodiscard]] constexpr const T& operator[](std::size_t i) const noexcept
        requires(C == 1)
    {
        return values[i];
    }

    [[nodiscard]] static constexpr fixed_matrix zero() noexcept { return {}; }
    [[nodiscard]] static constexpr fixed_matrix identity() noexcept
        requires(R == C)
    {
        fixed_matrix m{};
        for (std::size_t i = 0; i < R; ++i) m(i, i) = T{1};
        return m;
    }

    friend constexpr bool operator==(const fixed_matrix&, const fixed_matrix&) = default;
};

/// A column vector of N elements.
template <class T, std::size_t N>
using fixed_vector = fixed_matrix<T, N, 1>;

using vec2 = fixed_vector<double, 2>;
using vec3 = fixed_vector<double, 3>;
using vec4 = fixed_vector<double, 4>;
using mat3 = fixed_matrix<double, 3, 3>;
using mat3x4 = fixed_matrix<double, 3, 4>;
using mat4 = fixed_matrix<double, 4, 4>;

template <class T, std::size_t R, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, R, C> operator+(const fixed_matrix<T, R, C>& a,
                                                        const fixed_matrix<T, R, C>& b) noexcept {
    fixed_matrix<T, R, C> m{};
    for (std::size_t i = 0; i < R * C; ++i) m.values[i] = a.values[i] + b.values[i];
    return m;
}
template <class T, std::size_t R, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, R, C> operator-(const fixed_matrix<T, R, C>& a,
                                                        const fixed_matrix<T, R, C>& b) noexcept {
    fixed_matrix<T, R, C> m{};
    for (std::size_t i = 0; i < R * C; ++i) m.values[i] = a.values[i] - b.values[i];
    return m;
}
template <class T, std::size_t R, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, R, C> operator-(const fixed_matrix<T, R, C>& a) noexcept {
    fixed_matrix<T, R, C> m{};
    for (std::size_t i = 0; i < R * C; ++i) m.values[i] = -a.values[i];
    return m;
}
template <class T, std::size_t R, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, R, C> operator*(T s, const fixed_matrix<T, R, C>& a) noexcept {
    fixed_matrix<T, R, C> m{};
    for (std::size_t i = 0; i < R * C; ++i) m.values[i] = s * a.values[i];
    return m;
}
template <class T, std::size_t R, std::size_t K, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, R, C> operator*(const fixed_matrix<T, R, K>& a,
                                                        const fixed_matrix<T, K, C>& b) noexcept {
    // Row by row, adding a(r, k) times row k of b: each entry sums its products in k order, as
    // the inner-product loop would (the same roundings), while the innermost loop runs along
    // contiguous rows of b and m, which the compiler vectorises.
    fixed_matrix<T, R, C> m{};
    for (std::size_t r = 0; r < R; ++r)
        for (std::size_t k = 0; k < K; ++k) {
            const T ark = a(r, k);
            for (std::size_t c = 0; c < C; ++c) m(r, c) += ark * b(k, c);
        }
    return m;
}

template <class T, std::size_t R, std::size_t C>
[[nodiscard]] constexpr fixed_matrix<T, C, R> transpose(const fixed_matrix<T, R, C>& a) noexcept {
    fixed_matrix<T, C, R> m{};
    for (std::size_t r = 0; r < R; ++r)
        for (std::size_t c = 0; c < C; ++c) m(c, r) = a(r, c);
    return m;
}

template <class T, std::size_t N>
[[nodiscard]] constexpr T dot(const fixed_vector<T, N>& a, const fixed_vector<T, N>& b) noexcept {
    T s{};
    for (std::size_t i = 0; i < N; ++i) s += a[i] * b[i];
    return s;
}
template <class T>
[[nodiscard]] constexpr fixed_vector<T, 3> cross(const fixed_vector<T, 3>& a, const fixed_vector<T, 3>& b) noexcept {
    return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
template <class T, std::size_t N>
[[nodiscard]] T norm(const fixed_vector<T, N>& a) noexcept {
    return std::sqrt(dot(a, a));
}
template <class T>
[[nodiscard]] constexpr T determinant(const fixed_matrix<T, 3, 3>& m) noexcept {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

/// (x, y, 1) -> the homogeneous 3-vector; (X, Y, Z) -> (X, Y, Z, 1).
template <class T, std::size_t N>
[[nodiscard]] constexpr fixed_vector<T, N + 1> homogeneous(const fixed_vector<T, N>& a) noexcept {
    fixed_vector<T, N + 1> h{};
    for (std::size_t i = 0; i < N; ++i) h[i] = a[i];
    h[N] = T{1};
    return h;
}
/// Divides by the last element: (k x, k y, k) -> (x, y). The last element must not be zero.
template <class T, std::size_t N>
[[nodiscard]] constexpr fixed_vector<T, N - 1> dehomogenise(const fixed_vector<T, N>& h) noexcept {
    fixed_vector<T, N - 1> a{};
    for (std::size_t i = 0; i + 1 < N; ++i) a[i] = h[i] / h[N - 1];
    return a;
}

/// Rotation by `angle` radians about the X, Y or Z axis (right-handed, counter-clockwise when
/// looking from the positive axis towards the origin).
[[nodiscard]] inline mat3 rotation_x(double angle) noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {{1, 0, 0, 0, c, -s, 0, s, c}};
}
[[nodiscard]] inline mat3 rotation_y(double angle) noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {{c, 0, s, 0, 1, 0, -s, 0, c}};
}
[[nodiscard]] inline mat3 rotation_z(double angle) noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {{c, -s, 0, s, c, 0, 0, 0, 1}};
}
/// Rodrigues' formula: the rotation by |r| radians about the axis r / |r| (cv::Rodrigues).
[[nodiscard]] inline mat3 rotation_from_vector(const vec3& r) noexcept {
    const double theta = norm(r);
    if (theta < 1e-300) return mat3::identity();
    const vec3 k = (1.0 / theta) * r;
    const mat3 kx{{0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0}};
    return mat3::identity() + std::sin(theta) * kx + (1.0 - std::cos(theta)) * (kx * kx);
}

template <class Char, class Traits, class T, std::size_t R, std::size_t C>
std::basic_ostream<Char, Traits>& operator<<(std::basic_ostream<Char, Traits>& os, const fixed_matrix<T, R, C>& m) {
    os << '[';
    for (std::size_t r = 0; r < R; ++r) {
        if (r) os << "; ";
        for (std::size_t c = 0; c < C; ++c) os << (c ? ", " : "") << m(r, c);
    }
    return os << ']';
}

}  // namespace vigil::inline VIGIL_ABI
