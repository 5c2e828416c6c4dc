// The linear Kalman filter of Sect. 4.4.4 (Eq. 4.81-4.98) with compile-time state, measurement and
// control sizes: a measurement of the wrong size does not compile. constexpr throughout (no Eigen:
// the sizes are small), with the Joseph-form covariance update so the covariance stays symmetric
// positive definite over millions of steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <cstddef>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/geometry/matrix.hpp"

// The products have compile-time trip counts of a few iterations, each with a zero test: the
// compilers do not unroll such loops by themselves; fully unrolled they cost half.
#if defined(__GNUC__) || defined(__clang__)
#define VIGIL_KALMAN_UNROLL _Pragma("GCC unroll 16")
#else
#define VIGIL_KALMAN_UNROLL
#endif

// VIGIL_KALMAN_VECTOR: 1 when the double-precision run-time path below is compiled in: GCC's
// vector extensions (g++, clang++) on a target whose doubles live in 2-wide vector registers that
// an empty asm can name (x86-64's SSE2, AArch64's NEON): no run-time dispatch, the baseline
// instruction set only. Elsewhere, and in constant evaluation, the scalar code does everything.
#if !defined(VIGIL_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2_MATH__) || defined(__aarch64__))
#define VIGIL_KALMAN_VECTOR 1
#else
#define VIGIL_KALMAN_VECTOR 0
#endif

namespace vigil::inline VIGIL_ABI {

namespace detail {

/// Why solve() could not solve: the messages of kalman_filter::update's failures.
enum class solve_failure { none, not_finite, singular };

/// Solves S X = B for X in place of B by Gaussian elimination with partial pivoting (S is the
/// M x M innovation covariance, B is M x C). Reports a zero, non-finite or singular S instead of
/// dividing by it (B is then unspecified).
template <class T, std::size_t M, std::size_t C>
constexpr solve_failure solve(fixed_matrix<T, M, M> s, fixed_matrix<T, M, C>& b) {
    T scale{};
    for (const T v : s.values) scale = std::max(scale, v < T{} ? -v : v);
    if (!(scale > T{} && scale < std::numeric_limits<T>::infinity())) return solve_failure::not_finite;
    for (std::size_t col = 0; col < M; ++col) {
        std::size_t pivot = col;
        for (std::size_t r = col + 1; r < M; ++r)
            if ((s(r, col) < T{} ? -s(r, col) : s(r, col)) > (s(pivot, col) < T{} ? -s(pivot, col) : s(pivot, col))) pivot = r;
        const T p = s(pivot, col);
        if ((p < T{} ? -p : p) <= scale * std::numeric_limits<T>::epsilon() * T(M)) return solve_failure::singular;
        if (pivot != col) {
            for (std::size_t c = 0; c < M; ++c) std::swap(s(col, c), s(pivot, c));
            for (std::size_t c = 0; c < C; ++c) std::swap(b(col, c), b(pivot, c));
        }
        for (std::size_t r = 0; r < M; ++r) {
            if (r == col) continue;
            const T f = s(r, col) / p;
            if (f == T{}) continue;
            for (std::size_t c = col; c < M; ++c) s(r, c) -= f * s(col, c);
            for (std::size_t c = 0; c < C; ++c) b(r, c) -= f * b(col, c);
        }
    }
    for (std::size_t r = 0; r < M; ++r)
        for (std::size_t c = 0; c < C; ++c) b(r, c) /= s(r, r);
    return solve_failure::none;
}

template <class T, std::size_t R, std::size_t C>
constexpr bool all_finite(const fixed_matrix<T, R, C>& m) {
    for (const T v : m.values)
        if (!(v == v) || v == std::numeric_limits<T>::infinity() || v == -std::numeric_limits<T>::infinity()) return false;
    return true;
}

// Kalman models are sparse (the face tracker's A has 13 non-zeros of 49, H 3 of 21), and A and H
// are public members of kalman_filter that a caller may change between steps. The products below
// have compile-time sizes (the compiler unrolls them) and test each entry of A or H for zero
// before using it: a model's pattern is the same every step, so the branch predictor learns it
// and a zero costs a compare, not a product. Each entry still sums its products in the order of
// the dense product, so skipping changes no value but the sign of an exact zero (P is finite:
// 0 * P is 0).

/// a * b, skipping a's zeros, row by row over b (contiguous: vectorised).
template <class T, std::size_t R, std::size_t K, std::size_t C>
constexpr fixed_matrix<T, R, C> sparse_product(const fixed_matrix<T, R, K>& a, const fixed_matrix<T, K, C>& b) {
    fixed_matrix<T, R, C> m{};
    VIGIL_KALMAN_UNROLL
    for (std::size_t r = 0; r < R; ++r)
        VIGIL_KALMAN_UNROLL
        for (std::size_t k = 0; k < K; ++k) {
            const T v = a(r, k);
            if (v == T{}) continue;
            VIGIL_KALMAN_UNROLL
            for (std::size_t c = 0; c < C; ++c) m(r, c) += v * b(k, c);
        }
    return m;
}
/// x * a^T, skipping a's zeros.
template <class T, std::size_t R, std::size_t K, std::size_t C>
constexpr fixed_matrix<T, R, C> transposed_sparse_product(const fixed_matrix<T, R, K>& x, const fixed_matrix<T, C, K>& a) {
    fixed_matrix<T, R, C> m{};
    VIGIL_KALMAN_UNROLL
    for (std::size_t c = 0; c < C; ++c)
        VIGIL_KALMAN_UNROLL
        for (std::size_t k = 0; k < K; ++k) {
            const T v = a(c, k);
            if (v == T{}) continue;
            VIGIL_KALMAN_UNROLL
            for (std::size_t r = 0; r < R; ++r) m(r, c) += x(r, k) * v;
        }
    return m;
}
/// x * a^T + q for a symmetric result: the upper triangle, mirrored.
template <class T, std::size_t N, std::size_t K>
constexpr fixed_matrix<T, N, N> symmetric_product(const fixed_matrix<T, N, K>& x, const fixed_matrix<T, N, K>& a,
                                                 const fixed_matrix<T, N, N>& q) {
    fixed_matrix<T, N, N> m{};  // the upper triangle accumulated, stored transposed (m(j, i), i <= j)
    VIGIL_KALMAN_UNROLL
    for (std::size_t j = 0; j < N; ++j)
        VIGIL_KALMAN_UNROLL
        for (std::size_t k = 0; k < K; ++k) {
            const T v = a(j, k);
            if (v == T{}) continue;
            VIGIL_KALMAN_UNROLL
            for (std::size_t i = 0; i <= j; ++i) m(j, i) += x(i, k) * v;
        }
    VIGIL_KALMAN_UNROLL
    for (std::size_t j = 0; j < N; ++j)
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i <= j; ++i) m(i, j) = m(j, i) = m(j, i) + q(i, j);
    return m;
}

#if VIGIL_KALMAN_VECTOR
namespace kalman_simd {

/// Two doubles in one SSE2 / NEON register.
typedef double v2 __attribute__((vector_size(16)));

/// `v` unchanged but opaque to the optimiser (core/detail/simd.hpp's `unfused` for a v2): a sum
/// consuming it is never contracted with its product into an FMA, whatever -ffp-contract and
/// -march say, so the values are those of the scalar code.
[[gnu::always_inline]] inline v2 unfused(v2 v) noexcept {
#if defined(__SSE2_MATH__)
    asm("" : "+x"(v));
#else
    asm("" : "+w"(v));
#endif
    return v;
}
[[gnu::always_inline]] inline double unfused(double v) noexcept {
#if defined(__SSE2_MATH__)
    asm("" : "+x"(v));
#else
    asm("" : "+w"(v));
#endif
    return v;
}
[[gnu::always_inline]] inline v2 splat(double v) noexcept { return v2{v, v}; }

/// A matrix of R rows of N doubles, each row padded with zeros to W = ceil(N / 2) vectors.
template <std::size_t R, std::size_t N>
struct rows {
    static constexpr std::size_t W = (N + 1) / 2;
    v2 v[R][W];
    [[gnu::always_inline]] double at(std::size_t r, std::size_t c) const noexcept { return v[r][c / 2][c % 2]; }
};

/// `m`'s rows, padded.
template <std::size_t R, std::size_t N>
[[gnu::always_inline]] inline void load(rows<R, N>& out, const fixed_matrix<double, R, N>& m) noexcept {
    VIGIL_KALMAN_UNROLL
    for (std::size_t r = 0; r < R; ++r) {
        VIGIL_KALMAN_UNROLL
        for (std::size_t w = 0; w < N / 2; ++w) out.v[r][w] = v2{m(r, 2 * w), m(r, 2 * w + 1)};
        if constexpr (N % 2) out.v[r][N / 2] = v2{m(r, N - 1), 0.0};
    }
}

}  // namespace kalman_simd
#endif

}  // namespace detail

/// x_k = A x_{k-1} + B u_{k-1} + w (Eq. 4.81), z_k = H x_k + v (Eq. 4.82), w ~ N(0, Q), v ~ N(0, R)
/// (Eq. 4.83). `State` = n, `Measurement` = m, `Control` = l (0: no control input, as for the face
/// tracker of Sect. 5.6, where "we do not have any control on the driver face movement").
template <std::size_t State, std::size_t Measurement, std::size_t Control = 0, class T = double>
class kalman_filter {
    static_assert(State >= 1 && Measurement >= 1, "a Kalman filter needs a state and a measurement");

public:
    using state_vector = fixed_vector<T, State>;
    using state_matrix = fixed_matrix<T, State, State>;
    using measurement_vector = fixed_vector<T, Measurement>;
    using measurement_matrix = fixed_matrix<T, Measurement, State>;
    using measurement_covariance = fixed_matrix<T, Measurement, Measurement>;
    using control_vector = fixed_vector<T, (Control > 0 ? Control : 1)>;
    using control_matrix = fixed_matrix<T, State, (Control > 0 ? Control : 1)>;
    using gain_matrix = fixed_matrix<T, State, Measurement>;

    state_matrix transition = state_matrix::identity();  ///< A
    control_matrix control{};                            ///< B (unused when Control = 0)
    measurement_matrix measurement{};                    ///< H
    state_matrix process_noise = state_matrix::identity();                    ///< Q
    measurement_covariance measurement_noise = measurement_covariance::identity();  ///< R
    state_vector state{};                                ///< x-hat (a priori after predict, a posteriori after update)
    state_matrix covariance = state_matrix::identity();  ///< P

    /// Time update without control, Eq. 4.94-4.95: x- = A x+, P- = A P+ A^T + Q.
    constexpr void predict() { propagate(); }
    /// Time update with control input u: x- = A x+ + B u.
    constexpr void predict(const control_vector& u)
        requires(Control > 0)
    {
        if (!detail::all_finite(u)) fail("kalman_filter::predict: control input is not finite");
        propagate();
        state = state + control * u;
    }

    /// Measurement update, Eq. 4.96-4.98: K = P- H^T (H P- H^T + R)^-1, x+ = x- + K (z - H x-),
    /// and the covariance in Joseph form P+ = (I - K H) P- (I - K H)^T + K R K^T, which equals
    /// Eq. 4.98's (I - K H) P- in exact arithmetic but stays symmetric positive definite in floating
    /// point. A non-finite measurement or a singular innovation covariance leaves the filter
    /// unchanged and fails (vigil::error); try_update returns the same error instead.
    constexpr void update(const measurement_vector& z) {
        if (const char* failure = update_or_failure(z)) fail(failure);
    }
    /// update() that returns its failure (a sensor's NaN, a singular S) as a result. Not constexpr
    /// (vigil::error is not a literal type); update() is.
    result<void> try_update(const measurement_vector& z) {
        if (const char* failure = update_or_failure(z)) return error(failure);
        return {};
    }

    /// The residual z - H x- of the last update (the "measurement innovation").
    [[nodiscard]] constexpr const measurement_vector& innovation() const noexcept { return innovation_; }
    /// The Kalman gain of the last update.
    [[nodiscard]] constexpr const gain_matrix& gain() const noexcept { return gain_; }
    /// The predicted measurement H x.
    [[nodiscard]] constexpr measurement_vector predicted_measurement() const { return measurement * state; }

private:
    /// The update; nullptr, or the message of the failure (the filter then unchanged).
    constexpr const char* update_or_failure(const measurement_vector& z) {
        if (!detail::all_finite(z)) return "kalman_filter::update: measurement is not finite";
#if VIGIL_KALMAN_VECTOR
        if constexpr (std::is_same_v<T, double>) {
            if (!std::is_constant_evaluated())
                if (update_selection(z)) return nullptr;
        }
#endif
        const measurement_matrix& h = measurement;
        const fixed_matrix<T, Measurement, State> hp = detail::sparse_product(h, covariance);  // H P
        const measurement_covariance s = detail::symmetric_product(hp, h, measurement_noise);  // H P H^T + R
        // K^T = S^-1 H P (S and P symmetric).
        fixed_matrix<T, Measurement, State> kt = hp;
        switch (detail::solve(s, kt)) {
            case detail::solve_failure::not_finite: return "kalman_filter::update: innovation covariance is zero or not finite";
            case detail::solve_failure::singular: return "kalman_filter::update: innovation covariance H P H^T + R is singular";
            case detail::solve_failure::none: break;
        }
        innovation_ = z - detail::sparse_product(h, state);
        // Joseph form, P+ = L P L^T + K R K^T with L = I - K H, associated so that it costs no more
        // than Eq. 4.98: L P = P - K (H P); L P L^T = L P - (L P H^T) K^T; so
        // P+ = L P + (K R - L P H^T) K^T, the upper triangle computed and mirrored (exactly
        // symmetric). The bracket is the gain equation's residual K S - P H^T: its first-order
        // terms in a rounding error of K cancel, as in the Joseph form written out. Everything is
        // written with K^T (rows contiguous), K itself only stored for gain().
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            T dx{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) dx += kt(m, i) * innovation_[m];
            state[i] += dx;
        }
        state_matrix lp;  // L P = P - K (H P)
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            T row[State]{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) {
                const T kim = kt(m, i);
                VIGIL_KALMAN_UNROLL
                for (std::size_t j = 0; j < State; ++j) row[j] += kim * hp(m, j);
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t j = 0; j < State; ++j) lp(i, j) = covariance(i, j) - row[j];
        }
        // (K R - L P H^T)^T, rows contiguous; R and H with their zeros skipped
        fixed_matrix<T, Measurement, State> kr{}, lph{};
        VIGIL_KALMAN_UNROLL
        for (std::size_t m = 0; m < Measurement; ++m) {
            VIGIL_KALMAN_UNROLL
            for (std::size_t c = 0; c < Measurement; ++c) {
                const T v = measurement_noise(c, m);
                if (v == T{}) continue;
                VIGIL_KALMAN_UNROLL
                for (std::size_t i = 0; i < State; ++i) kr(m, i) += kt(c, i) * v;
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < State; ++k) {
                const T v = h(m, k);
                if (v == T{}) continue;
                VIGIL_KALMAN_UNROLL
                for (std::size_t i = 0; i < State; ++i) lph(m, i) += lp(i, k) * v;
            }
        }
        const fixed_matrix<T, Measurement, State> correction = kr - lph;
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            T c[State]{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) {
                const T cim = correction(m, i);
                VIGIL_KALMAN_UNROLL
                for (std::size_t j = i; j < State; ++j) c[j] += cim * kt(m, j);
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t j = i; j < State; ++j) covariance(i, j) = covariance(j, i) = lp(i, j) + c[j];
        }
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i)
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) gain_(i, m) = kt(m, i);
        return nullptr;
    }
    constexpr void propagate() {  // x = A x, P = A P A^T + Q
#if VIGIL_KALMAN_VECTOR
        if constexpr (std::is_same_v<T, double>) {
            if (!std::is_constant_evaluated()) {
                propagate_vector();
                return;
            }
        }
#endif
        // B = A P and A x in one pass over A's non-zeros, then P = B A^T + Q (upper triangle)
        const state_matrix& a = transition;
        state_matrix b{};
        state_vector x{};
        VIGIL_KALMAN_UNROLL
        for (std::size_t r = 0; r < State; ++r)
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < State; ++k) {
                const T v = a(r, k);
                if (v == T{}) continue;
                x[r] += v * state[k];
                VIGIL_KALMAN_UNROLL
                for (std::size_t c = 0; c < State; ++c) b(r, c) += v * covariance(k, c);
            }
        state = x;
        covariance = detail::symmetric_product(b, a, process_noise);
    }

#if VIGIL_KALMAN_VECTOR
    // The run-time double path: the same products as the scalar code, on rows of 2-wide vectors
    // (P's rows padded to an even length), every product kept unfused.

    /// propagate() on vectors: B = A P row by row over A's non-zeros, then M = A B^T (also row by
    /// row, over B^T's rows), whose lower triangle M(j, i) = sum_k A(j, k) B(i, k), i <= j, is the
    /// scalar code's upper triangle of B A^T, summed in the same order: the same values.
    void propagate_vector() noexcept {
        using namespace detail::kalman_simd;
        constexpr std::size_t W = rows<State, State>::W;
        const state_matrix& a = transition;
        rows<State, State> p, b{}, bt, m{};
        load(p, covariance);
        state_vector x{};
        VIGIL_KALMAN_UNROLL
        for (std::size_t r = 0; r < State; ++r)
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < State; ++k) {
                const T v = a(r, k);
                if (v == T{}) continue;
                x[r] += unfused(v * state[k]);
                const v2 vv = splat(v);
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) b.v[r][w] += unfused(vv * p.v[k][w]);
            }
        state = x;
        VIGIL_KALMAN_UNROLL
        for (std::size_t c = 0; c < State; ++c)
            VIGIL_KALMAN_UNROLL
            for (std::size_t w = 0; w < W; ++w) bt.v[c][w] = v2{b.v[2 * w][c / 2][c % 2], 2 * w + 1 < State ? b.v[2 * w + 1][c / 2][c % 2] : 0.0};
        VIGIL_KALMAN_UNROLL
        for (std::size_t r = 0; r < State; ++r)
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < State; ++k) {
                const T v = a(r, k);
                if (v == T{}) continue;
                const v2 vv = splat(v);
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) m.v[r][w] += unfused(vv * bt.v[k][w]);
            }
        VIGIL_KALMAN_UNROLL
        for (std::size_t j = 0; j < State; ++j)
            VIGIL_KALMAN_UNROLL
            for (std::size_t i = 0; i <= j; ++i) covariance(i, j) = covariance(j, i) = m.at(j, i) + process_noise(i, j);
    }

    /// The measurement update when H is a selection (each row one 1, the rest 0: the face
    /// tracker's, constant_velocity_tracker's): H P is rows of P, H P H^T entries of P, L P H^T
    /// columns of L P, all copied, not multiplied (the scalar code's products with 1 and 0 give the
    /// same values). S = H P H^T + R is factored as L D L^T (S is symmetric; positive definite for
    /// a positive definite R) and K^T = S^-1 H P solved by substitution, with three divisions. False,
    /// with the filter untouched, when H is not a selection or a pivot of D is not clearly positive:
    /// the scalar code then runs (and reports a singular S).
    bool update_selection(const measurement_vector& z) noexcept {
        using namespace detail::kalman_simd;
        constexpr std::size_t W = rows<State, State>::W;
        const measurement_matrix& h = measurement;
        std::size_t sel[Measurement];
        VIGIL_KALMAN_UNROLL
        for (std::size_t m = 0; m < Measurement; ++m) {
            std::size_t ones = 0, at = 0;
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < State; ++k) {
                const T v = h(m, k);
                if (v == T{1}) {
                    ++ones;
                    at = k;
                } else if (v != T{}) {
                    return false;
                }
            }
            if (ones != 1) return false;
            sel[m] = at;
        }
        // S, upper triangle mirrored as the scalar code's
        T s[Measurement][Measurement];
        T scale{};
        VIGIL_KALMAN_UNROLL
        for (std::size_t j = 0; j < Measurement; ++j)
            VIGIL_KALMAN_UNROLL
            for (std::size_t i = 0; i <= j; ++i) {
                s[i][j] = s[j][i] = covariance(sel[i], sel[j]) + measurement_noise(i, j);
                scale = std::max(scale, std::abs(s[i][j]));
            }
        if (!(scale > T{} && scale < std::numeric_limits<T>::infinity())) return false;
        // S = L D L^T; `inverse` holds 1 / D
        T l[Measurement][Measurement]{}, d[Measurement], inverse[Measurement];
        VIGIL_KALMAN_UNROLL
        for (std::size_t j = 0; j < Measurement; ++j) {
            d[j] = s[j][j];
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < j; ++k) d[j] -= unfused(l[j][k] * l[j][k] * d[k]);
            if (!(d[j] > scale * std::numeric_limits<T>::epsilon() * T(16 * Measurement))) return false;
            inverse[j] = T{1} / d[j];
            VIGIL_KALMAN_UNROLL
            for (std::size_t i = j + 1; i < Measurement; ++i) {
                T e = s[i][j];
                VIGIL_KALMAN_UNROLL
                for (std::size_t k = 0; k < j; ++k) e -= unfused(l[i][k] * l[j][k] * d[k]);
                l[i][j] = e * inverse[j];
            }
        }
        rows<State, State> p;
        load(p, covariance);
        // K^T = L^-T D^-1 L^-1 (H P)
        rows<Measurement, State> kt;
        VIGIL_KALMAN_UNROLL
        for (std::size_t m = 0; m < Measurement; ++m) {
            VIGIL_KALMAN_UNROLL
            for (std::size_t w = 0; w < W; ++w) kt.v[m][w] = p.v[sel[m]][w];
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = 0; k < m; ++k) {
                const v2 f = splat(l[m][k]);
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) kt.v[m][w] -= unfused(f * kt.v[k][w]);
            }
        }
        VIGIL_KALMAN_UNROLL
        for (std::size_t n = 0; n < Measurement; ++n) {
            const std::size_t m = Measurement - 1 - n;
            const v2 f = splat(inverse[m]);
            VIGIL_KALMAN_UNROLL
            for (std::size_t w = 0; w < W; ++w) kt.v[m][w] *= f;
            VIGIL_KALMAN_UNROLL
            for (std::size_t k = m + 1; k < Measurement; ++k) {
                const v2 g = splat(l[k][m]);
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) kt.v[m][w] -= unfused(g * kt.v[k][w]);
            }
        }
        // x+ = x- + K (z - H x-)
        VIGIL_KALMAN_UNROLL
        for (std::size_t m = 0; m < Measurement; ++m) innovation_[m] = z[m] - state[sel[m]];
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            T dx{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) dx += unfused(kt.at(m, i) * innovation_[m]);
            state[i] += dx;
        }
        // the Joseph form as the scalar code associates it: L P = P - K (H P), then
        // P+ = L P + (K R - L P H^T) K^T, upper triangle mirrored
        rows<State, State> lp;
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            v2 row[W]{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) {
                const v2 f = splat(kt.at(m, i));
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) row[w] += unfused(f * p.v[sel[m]][w]);
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t w = 0; w < W; ++w) lp.v[i][w] = p.v[i][w] - row[w];
        }
        rows<Measurement, State> correction{};
        VIGIL_KALMAN_UNROLL
        for (std::size_t m = 0; m < Measurement; ++m) {
            VIGIL_KALMAN_UNROLL
            for (std::size_t c = 0; c < Measurement; ++c) {
                const T v = measurement_noise(c, m);
                if (v == T{}) continue;
                const v2 f = splat(v);
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = 0; w < W; ++w) correction.v[m][w] += unfused(kt.v[c][w] * f);
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t i = 0; i < State; ++i) correction.v[m][i / 2][i % 2] -= lp.at(i, sel[m]);
        }
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i) {
            v2 c[W]{};
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) {
                const v2 f = splat(correction.at(m, i));
                VIGIL_KALMAN_UNROLL
                for (std::size_t w = i / 2; w < W; ++w) c[w] += unfused(f * kt.v[m][w]);
            }
            VIGIL_KALMAN_UNROLL
            for (std::size_t w = i / 2; w < W; ++w) c[w] += lp.v[i][w];
            VIGIL_KALMAN_UNROLL
            for (std::size_t j = i; j < State; ++j) covariance(i, j) = covariance(j, i) = c[j / 2][j % 2];
        }
        VIGIL_KALMAN_UNROLL
        for (std::size_t i = 0; i < State; ++i)
            VIGIL_KALMAN_UNROLL
            for (std::size_t m = 0; m < Measurement; ++m) gain_(i, m) = kt.at(m, i);
        return true;
    }
#endif

    measurement_vector innovation_{};
    gain_matrix gain_{};
};

/// A constant-velocity tracker of `Dims` measured quantities (e.g. face x, y and width: Dims = 3):
/// state (p_1..p_D, v_1..v_D), p' = p + dt v, measuring the positions. The process noise is the
/// discrete white-noise acceleration model with spectral density `acceleration_variance`
/// (Q = q [dt^4/4, dt^3/2; dt^3/2, dt^2] per quantity), the measurement noise
/// `measurement_variance` I.
template <std::size_t Dims, class T = double>
[[nodiscard]] constexpr kalman_filter<2 * Dims, Dims, 0, T> constant_velocity_tracker(T dt, T acceleration_variance,
                                                                                     T measurement_variance) {
    if (!(dt > T{}) || !(acceleration_variance >= T{}) || !(measurement_variance > T{}))
        fail("constant_velocity_tracker: expected dt > 0, acceleration variance >= 0, measurement variance > 0");
    kalman_filter<2 * Dims, Dims, 0, T> f;
    f.process_noise = {};
    f.measurement_noise = {};
    for (std::size_t i = 0; i < Dims; ++i) {
        f.transition(i, Dims + i) = dt;
        f.measurement(i, i) = T{1};
        f.measurement_noise(i, i) = measurement_variance;
        const T q = acceleration_variance;
        f.process_noise(i, i) = q * dt * dt * dt * dt / T{4};
        f.process_noise(i, Dims + i) = f.process_noise(Dims + i, i) = q * dt * dt * dt / T{2};
        f.process_noise(Dims + i, Dims + i) = q * dt * dt;
    }
    return f;
}

}  // namespace vigil::inline VIGIL_ABI
