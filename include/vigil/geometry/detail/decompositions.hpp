// Small dense decompositions for EPnP (geometry/epnp.hpp), on vigil's fixed_matrix: the symmetric
// eigen-decomposition, least squares by column-pivoting Householder QR, Cholesky, and the 3 x 3 SVD.
//
// Why not Eigen: each fixed-size Eigen decomposition costs seconds of compile time in every
// translation unit that includes it (ColPivHouseholderQR ~6 s per shape with g++ 12, the
// SelfAdjointEigenSolver ~4 s per size: the blocked Householder code and the GEMM kernels it
// instantiates, unused at these sizes), so epnp.hpp took 60+ s and 1.9 GB. These loops compile in
// milliseconds. They follow Eigen 3.4's algorithms step by step (the same scaling, Householder
// conventions, Wilkinson shifts, deflation and pivoting thresholds, sort orders), so the results
// equal Eigen's up to the order of rounding in sums: the same pivots, ranks and eigenvector signs.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "vigil/core/config.hpp"
#include "vigil/geometry/matrix.hpp"

namespace vigil::inline VIGIL_ABI::detail::decompositions {

inline constexpr double epsilon = std::numeric_limits<double>::epsilon();
inline constexpr double tiny = std::numeric_limits<double>::min();  // below: treated as zero

/// sqrt(x^2 + y^2) as Eigen computes it (not std::hypot, which rounds differently).
[[nodiscard]] inline double hypot(double x, double y) noexcept {
    x = std::abs(x);
    y = std::abs(y);
    if (std::isinf(x) || std::isinf(y)) return std::numeric_limits<double>::infinity();
    if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<double>::quiet_NaN();
    const double p = std::max(x, y);
    if (p == 0) return 0;
    const double q = std::min(y, x) / p;
    return p * std::sqrt(1 + q * q);
}

/// A plane rotation (c, s), applied to a pair of values as Eigen's JacobiRotation:
/// (x, y) -> (c x + s y, -s x + c y).
struct rotation {
    double c = 1, s = 0;

    /// The Givens rotation that zeroes q in (p, q) (Eigen's makeGivens for reals).
    [[nodiscard]] static rotation givens(double p, double q) noexcept {
        if (q == 0) return {p < 0 ? -1.0 : 1.0, 0.0};
        if (p == 0) return {0.0, q < 0 ? 1.0 : -1.0};
        if (std::abs(p) > std::abs(q)) {
            const double t = q / p;
            double u = std::sqrt(1 + t * t);
            if (p < 0) u = -u;
            const double c = 1 / u;
            return {c, -t * c};
        }
        const double t = p / q;
        double u = std::sqrt(1 + t * t);
        if (q < 0) u = -u;
        const double s = -1 / u;
        return {-t * s, s};
    }
    /// The rotation that diagonalises the symmetric 2 x 2 matrix [x y; y z] (Eigen's makeJacobi).
    [[nodiscard]] static rotation jacobi(double x, double y, double z) noexcept {
        const double deno = 2 * std::abs(y);
        if (deno < tiny) return {1.0, 0.0};
        const double tau = (x - z) / deno;
        const double w = std::sqrt(tau * tau + 1);
        const double t = tau > 0 ? 1 / (tau + w) : 1 / (tau - w);
        const double sign_t = t > 0 ? 1.0 : -1.0;
        const double n = 1 / std::sqrt(t * t + 1);
        return {n, -sign_t * (y / std::abs(y)) * std::abs(t) * n};
    }
    [[nodiscard]] rotation transpose() const noexcept { return {c, -s}; }
    [[nodiscard]] rotation operator*(const rotation& o) const noexcept {
        return {c * o.c - s * o.s, c * o.s + s * o.c};
    }
};

/// Rows p and q of m <- the rotation applied from the left (Eigen's applyOnTheLeft(p, q, r)).
template <std::size_t R, std::size_t C>
void rotate_rows(fixed_matrix<double, R, C>& m, std::size_t p, std::size_t q, const rotation& r) noexcept {
    if (r.c == 1 && r.s == 0) return;
    for (std::size_t j = 0; j < C; ++j) {
        const double x = m(p, j), y = m(q, j);
        m(p, j) = r.c * x + r.s * y;
        m(q, j) = -r.s * x + r.c * y;
    }
}
/// Columns p and q of m <- m times the rotation (Eigen's applyOnTheRight(p, q, r)).
template <std::size_t R, std::size_t C>
void rotate_columns(fixed_matrix<double, R, C>& m, std::size_t p, std::size_t q, const rotation& r) noexcept {
    const rotation t = r.transpose();
    if (t.c == 1 && t.s == 0) return;
    for (std::size_t i = 0; i < R; ++i) {
        const double x = m(i, p), y = m(i, q);
        m(i, p) = t.c * x + t.s * y;
        m(i, q) = -t.s * x + t.c * y;
    }
}

/// Turns column `col`, rows first..R-1 of m into a Householder reflector H = I - tau v v^T with
/// v = (1, m(first + 1.., col)) and H x = (beta, 0, ..): m(first, col) is left for the caller,
/// the essential part is stored below it (Eigen's makeHouseholderInPlace). Returns tau; beta out.
template <std::size_t R, std::size_t C>
double make_householder(fixed_matrix<double, R, C>& m, std::size_t first, std::size_t col, double& beta) noexcept {
    double tail = 0;
    for (std::size_t r = first + 1; r < R; ++r) tail += m(r, col) * m(r, col);
    const double c0 = m(first, col);
    if (tail <= tiny) {
        beta = c0;
        for (std::size_t r = first + 1; r < R; ++r) m(r, col) = 0;
        return 0;
    }
    beta = std::sqrt(c0 * c0 + tail);
    if (c0 >= 0) beta = -beta;
    for (std::size_t r = first + 1; r < R; ++r) m(r, col) /= c0 - beta;
    return (beta - c0) / beta;
}

/// Applies H = I - tau v v^T, v = (1, essential), to rows top.. of columns [left, right) of m
/// (Eigen's applyHouseholderOnTheLeft). `essential(r)` gives v's element r + 1.
template <std::size_t R, std::size_t C, class Essential>
void apply_householder(fixed_matrix<double, R, C>& m, std::size_t top, std::size_t left, std::size_t right,
                       double tau, Essential&& essential) noexcept {
    if (top + 1 == R) {
        for (std::size_t j = left; j < right; ++j) m(top, j) *= 1 - tau;
        return;
    }
    if (tau == 0) return;
    for (std::size_t j = left; j < right; ++j) {
        double t = 0;
        for (std::size_t r = top + 1; r < R; ++r) t += essential(r - top - 1) * m(r, j);
        t += m(top, j);
        m(top, j) -= tau * t;
        for (std::size_t r = top + 1; r < R; ++r) m(r, j) -= tau * essential(r - top - 1) * t;
    }
}

/// The eigenvalues of a symmetric matrix in ascending order and its eigenvectors (columns, unit
/// length); `ok` is false when the QR iteration does not converge.
template <std::size_t N>
struct symmetric_eigen_result {
    fixed_vector<double, N> values{};
    fixed_matrix<double, N, N> vectors{};
    bool ok = false;
};

/// Eigen's SelfAdjointEigenSolver (3.4): the lower triangle of `a` scaled to [-1, 1], Householder
/// tridiagonalisation (closed form for 3 x 3), implicit symmetric QR steps with Wilkinson shifts,
/// then a selection sort of the eigenvalues.
template <std::size_t N>
[[nodiscard]] symmetric_eigen_result<N> symmetric_eigen(const fixed_matrix<double, N, N>& a) noexcept {
    static_assert(N >= 2);
    symmetric_eigen_result<N> out;
    fixed_matrix<double, N, N>& m = out.vectors;  // the lower triangle, then Q, then the eigenvectors
    double scale = 0;
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = 0; j <= i; ++j) {
            m(i, j) = a(i, j);
            scale = std::max(scale, std::abs(a(i, j)));
        }
    if (scale == 0) scale = 1;
    for (std::size_t i = 0; i < N; ++i)
        for (std::size_t j = 0; j <= i; ++j) m(i, j) /= scale;

    std::array<double, N> diag{};
    std::array<double, N - 1> sub{};
    if constexpr (N == 3) {  // Eigen's closed form for 3 x 3 (one reflector)
        diag[0] = m(0, 0);
        const double v1 = m(2, 0) * m(2, 0);
        if (v1 <= tiny) {
            diag[1] = m(1, 1);
            diag[2] = m(2, 2);
            sub[0] = m(1, 0);
            sub[1] = m(2, 1);
            m = fixed_matrix<double, 3, 3>::identity();
        } else {
            const double beta = std::sqrt(m(1, 0) * m(1, 0) + v1);
            const double inverse = 1 / beta;
            const double m01 = m(1, 0) * inverse, m02 = m(2, 0) * inverse;
            const double q = 2 * m01 * m(2, 1) + m02 * (m(2, 2) - m(1, 1));
            diag[1] = m(1, 1) + m02 * q;
            diag[2] = m(2, 2) - m02 * q;
            sub[0] = beta;
            sub[1] = m(2, 1) - m01 * q;
            m = fixed_matrix<double, 3, 3>{{1, 0, 0, 0, m01, m02, 0, m02, -m01}};
        }
    } else {
        // A = Q T Q^T by N - 2 reflectors; reflector i is stored in column i below the subdiagonal.
        std::array<double, N - 1> tau{};
        for (std::size_t i = 0; i + 1 < N; ++i) {
            double beta = 0;
            const double h = make_householder(m, i + 1, i, beta);
            m(i + 1, i) = 1;  // v = m(i + 1.., i) for the update below
            // w = h A v - (h / 2) (w . v) v, then A <- A - v w^T - w v^T (lower triangle of the
            // trailing block only, as A is symmetric)
            std::array<double, N> w{};
            for (std::size_t r = i + 1; r < N; ++r) {
                double s = 0;
                for (std::size_t c = i + 1; c < N; ++c) s += (r >= c ? m(r, c) : m(c, r)) * (h * m(c, i));
                w[r] = s;
            }
            double wv = 0;
            for (std::size_t r = i + 1; r < N; ++r) wv += w[r] * m(r, i);
            const double alpha = h * -0.5 * wv;
            for (std::size_t r = i + 1; r < N; ++r) w[r] += alpha * m(r, i);
            for (std::size_t c = i + 1; c < N; ++c)
                for (std::size_t r = c; r < N; ++r) m(r, c) += -m(c, i) * w[r] + -w[c] * m(r, i);
            m(i + 1, i) = beta;
            tau[i] = h;
        }
        for (std::size_t i = 0; i < N; ++i) diag[i] = m(i, i);
        for (std::size_t i = 0; i + 1 < N; ++i) sub[i] = m(i + 1, i);
        // Q = H_0 H_1 .. H_{N-2}, formed in place from the last reflector to the first
        for (std::size_t i = 0; i < N; ++i) {
            m(i, i) = 1;
            for (std::size_t j = i + 1; j < N; ++j) m(i, j) = 0;
        }
        for (std::size_t k = N - 1; k-- > 0;) {
            apply_householder(m, k + 1, k + 1, N, tau[k], [&](std::size_t r) { return m(k + 2 + r, k); });
            for (std::size_t r = k + 1; r < N; ++r) m(r, k) = 0;
        }
    }

    // Implicit symmetric QR on the tridiagonal (diag, sub), rotations accumulated into the columns
    // of m; at most 30 N steps (Eigen's m_maxIterations).
    std::size_t end = N - 1, start = 0, iterations = 0;
    bool converged = true;
    while (end > 0) {
        for (std::size_t i = start; i < end; ++i) {
            if (std::abs(sub[i]) < tiny) {
                sub[i] = 0;
            } else {  // |sub| <= epsilon sqrt(|d_i| + |d_i+1|), scaled against underflow
                const double scaled = sub[i] / epsilon;
                if (scaled * scaled <= std::abs(diag[i]) + std::abs(diag[i + 1])) sub[i] = 0;
            }
        }
        while (end > 0 && sub[end - 1] == 0) --end;
        if (end == 0) break;
        if (++iterations > 30 * N) {
            converged = false;
            break;
        }
        start = end - 1;
        while (start > 0 && sub[start - 1] != 0) --start;

        // one step with the Wilkinson shift, written against underflow as Eigen does
        const double td = (diag[end - 1] - diag[end]) * 0.5, e = sub[end - 1];
        double mu = diag[end];
        if (td == 0) {
            mu -= std::abs(e);
        } else if (e != 0) {
            const double e2 = e * e, h = hypot(td, e);
            mu -= e2 == 0 ? e / ((td + (td > 0 ? h : -h)) / e) : e2 / (td + (td > 0 ? h : -h));
        }
        double x = diag[start] - mu, z = sub[start];
        for (std::size_t k = start; k < end && z != 0; ++k) {
            const rotation g = rotation::givens(x, z);
            const double sdk = g.s * diag[k] + g.c * sub[k];
            const double dkp1 = g.s * sub[k] + g.c * diag[k + 1];
            diag[k] = g.c * (g.c * diag[k] - g.s * sub[k]) - g.s * (g.c * sub[k] - g.s * diag[k + 1]);
            diag[k + 1] = g.s * sdk + g.c * dkp1;
            sub[k] = g.c * sdk - g.s * dkp1;
            if (k > start) sub[k - 1] = g.c * sub[k - 1] - g.s * z;
            x = sub[k];  // chase the bulge
            if (k < end - 1) {
                z = -g.s * sub[k + 1];
                sub[k + 1] = g.c * sub[k + 1];
            }
            rotate_columns(m, k, k + 1, g);
        }
    }
    out.ok = converged;
    if (converged) {  // ascending; the first smallest on ties
        for (std::size_t i = 0; i + 1 < N; ++i) {
            std::size_t k = i;
            for (std::size_t j = i + 1; j < N; ++j)
                if (diag[j] < diag[k]) k = j;
            if (k != i) {
                std::swap(diag[i], diag[k]);
                for (std::size_t r = 0; r < N; ++r) std::swap(m(r, i), m(r, k));
            }
        }
    }
    for (std::size_t i = 0; i < N; ++i) out.values[i] = diag[i] * scale;
    return out;
}

/// The least-squares solution of a x = b (R >= C) as Eigen's ColPivHouseholderQR::solve (3.4):
/// columns pivoted by their (down-dated) norms, a pivot counts as zero below
/// (max column norm * epsilon)^2 (R - k) / R, and the unknowns of zero pivots are set to 0.
template <std::size_t R, std::size_t C>
[[nodiscard]] fixed_vector<double, C> least_squares(fixed_matrix<double, R, C> a, const fixed_vector<double, R>& b) noexcept {
    static_assert(R >= C && C >= 1);
    std::array<double, C> direct{}, updated{}, tau{};
    std::array<std::size_t, C> swaps{};
    for (std::size_t j = 0; j < C; ++j) {
        double s = 0;
        for (std::size_t r = 0; r < R; ++r) s += a(r, j) * a(r, j);
        direct[j] = updated[j] = std::sqrt(s);
    }
    const double largest = *std::max_element(updated.begin(), updated.end()) * epsilon;
    const double threshold = largest * largest / static_cast<double>(R);
    const double downdate_threshold = std::sqrt(epsilon);
    std::size_t rank = C;
    for (std::size_t k = 0; k < C; ++k) {
        std::size_t pivot = k;  // the first largest remaining norm
        for (std::size_t j = k + 1; j < C; ++j)
            if (updated[j] > updated[pivot]) pivot = j;
        if (rank == C && updated[pivot] * updated[pivot] < threshold * static_cast<double>(R - k)) rank = k;
        swaps[k] = pivot;
        if (pivot != k) {
            for (std::size_t r = 0; r < R; ++r) std::swap(a(r, k), a(r, pivot));
            std::swap(updated[k], updated[pivot]);
            std::swap(direct[k], direct[pivot]);
        }
        double beta = 0;
        tau[k] = make_householder(a, k, k, beta);
        a(k, k) = beta;
        apply_householder(a, k, k + 1, C, tau[k], [&](std::size_t r) { return a(k + 1 + r, k); });
        for (std::size_t j = k + 1; j < C; ++j) {  // norm down-date (LAPACK xGEQPF, LAWN 176)
            if (updated[j] == 0) continue;
            double t = std::abs(a(k, j)) / updated[j];
            t = std::max((1 + t) * (1 - t), 0.0);
            const double ratio = updated[j] / direct[j];
            if (t * (ratio * ratio) <= downdate_threshold) {
                double s = 0;
                for (std::size_t r = k + 1; r < R; ++r) s += a(r, j) * a(r, j);
                direct[j] = updated[j] = std::sqrt(s);
            } else {
                updated[j] *= std::sqrt(t);
            }
        }
    }
    fixed_vector<double, C> x{};
    if (rank == 0) return x;
    fixed_matrix<double, R, 1> c = b;  // Q^T b by the first `rank` reflectors
    for (std::size_t k = 0; k < rank; ++k)
        apply_householder(c, k, 0, 1, tau[k], [&](std::size_t r) { return a(k + 1 + r, k); });
    for (std::size_t i = rank; i-- > 0;) {  // R x = Q^T b, column-oriented back substitution
        if (c[i] == 0) continue;
        c[i] /= a(i, i);
        for (std::size_t r = 0; r < i; ++r) c[r] -= c[i] * a(r, i);
    }
    std::array<std::size_t, C> column{};  // the permutation from the recorded swaps
    for (std::size_t j = 0; j < C; ++j) column[j] = j;
    for (std::size_t k = 0; k < C; ++k) std::swap(column[k], column[swaps[k]]);
    for (std::size_t i = 0; i < rank; ++i) x[column[i]] = c[i];
    return x;
}

/// Solves a x = b for a symmetric positive definite `a` by Cholesky (lower triangle of `a`);
/// false when a pivot is not positive (Eigen's LLT reports NumericalIssue), x unchanged then.
template <std::size_t N>
[[nodiscard]] bool cholesky_solve(const fixed_matrix<double, N, N>& a, const fixed_vector<double, N>& b,
                                  fixed_vector<double, N>& x) noexcept {
    // (each sum is formed before it is subtracted, as Eigen does)
    fixed_matrix<double, N, N> l{};
    for (std::size_t k = 0; k < N; ++k) {
        double s = 0;
        for (std::size_t j = 0; j < k; ++j) s += l(k, j) * l(k, j);
        double d = a(k, k) - s;
        if (d <= 0) return false;
        l(k, k) = d = std::sqrt(d);
        for (std::size_t r = k + 1; r < N; ++r) {
            double t = 0;
            for (std::size_t j = 0; j < k; ++j) t += l(r, j) * l(k, j);
            l(r, k) = (a(r, k) - t) / d;
        }
    }
    fixed_vector<double, N> y = b;
    for (std::size_t i = 0; i < N; ++i) {  // L y = b
        double s = 0;
        for (std::size_t j = 0; j < i; ++j) s += l(i, j) * y[j];
        y[i] = (y[i] - s) / l(i, i);
    }
    for (std::size_t i = N; i-- > 0;) {  // L^T x = y
        double s = 0;
        for (std::size_t j = i + 1; j < N; ++j) s += l(j, i) * y[j];
        y[i] = (y[i] - s) / l(i, i);
    }
    x = y;
    return true;
}

/// m = u diag(singular) v^T with singular values in descending order (non-negative), u and v
/// orthogonal; `ok` is false for a matrix with a NaN or infinite element.
struct svd3_result {
    mat3 u = mat3::identity(), v = mat3::identity();
    vec3 singular{};
    bool ok = false;
};

/// Eigen's JacobiSVD for a square 3 x 3 matrix (3.4): two-sided Jacobi sweeps on the scaled
/// matrix until every off-diagonal element is below 2 epsilon times the largest diagonal one.
[[nodiscard]] inline svd3_result svd3(const mat3& m) noexcept {
    svd3_result out;
    double scale = 0;
    for (const double e : m.values) {
        if (!std::isfinite(e)) return out;
        scale = std::max(scale, std::abs(e));
    }
    if (scale == 0) scale = 1;
    mat3 w;
    for (std::size_t i = 0; i < 9; ++i) w.values[i] = m.values[i] / scale;
    const double precision = 2 * epsilon;
    double max_diagonal = std::max({std::abs(w(0, 0)), std::abs(w(1, 1)), std::abs(w(2, 2))});
    for (bool finished = false; !finished;) {
        finished = true;
        for (std::size_t p = 1; p < 3; ++p)
            for (std::size_t q = 0; q < p; ++q) {
                const double threshold = std::max(tiny, precision * max_diagonal);
                if (!(std::abs(w(p, q)) > threshold || std::abs(w(q, p)) > threshold)) continue;
                finished = false;
                // the 2 x 2 SVD of rows/columns p, q: a rotation making it symmetric, then Jacobi
                rotation first;
                const double t = w(p, p) + w(q, q), d = w(q, p) - w(p, q);
                if (!(std::abs(d) < tiny)) {
                    const double u = t / d, root = std::sqrt(1 + u * u);
                    first = {u / root, 1 / root};
                }
                fixed_matrix<double, 2, 2> b{{w(p, p), w(p, q), w(q, p), w(q, q)}};
                rotate_rows(b, 0, 1, first);
                const rotation right = rotation::jacobi(b(0, 0), b(0, 1), b(1, 1));
                const rotation left = first * right.transpose();
                rotate_rows(w, p, q, left);
                rotate_columns(out.u, p, q, left.transpose());
                rotate_columns(w, p, q, right);
                rotate_columns(out.v, p, q, right);
                max_diagonal = std::max({max_diagonal, std::abs(w(p, p)), std::abs(w(q, q))});
            }
    }
    for (std::size_t i = 0; i < 3; ++i) {
        const double a = w(i, i);
        out.singular[i] = std::abs(a) * scale;
        if (a < 0)
            for (std::size_t r = 0; r < 3; ++r) out.u(r, i) = -out.u(r, i);
    }
    for (std::size_t i = 0; i < 3; ++i) {  // descending; stop at the first zero
        std::size_t k = i;
        for (std::size_t j = i + 1; j < 3; ++j)
            if (out.singular[j] > out.singular[k]) k = j;
        if (out.singular[k] == 0) break;
        if (k != i) {
            std::swap(out.singular[i], out.singular[k]);
            for (std::size_t r = 0; r < 3; ++r) {
                std::swap(out.u(r, i), out.u(r, k));
                std::swap(out.v(r, i), out.v(r, k));
            }
        }
    }
    out.ok = true;
    return out;
}

}  // namespace vigil::inline VIGIL_ABI::detail::decompositions
