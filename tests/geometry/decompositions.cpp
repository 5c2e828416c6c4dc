// Tests of vigil/geometry/detail/decompositions.hpp, the small decompositions behind EPnP: each
// against what defines it (A v = lambda v with orthonormal v, a x = b, u s v^T = m) on matrices
// with a known answer, and against Eigen 3.4, whose algorithms they port, on random matrices.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vigil/geometry/detail/decompositions.hpp>
#include <vigil/geometry/matrix.hpp>

#include "test_data.hpp"
#if VIGIL_HAVE_EIGEN
// Dynamic-size Eigen types: one instantiation of each decomposition for all sizes (each fixed
// size would cost seconds of compile time, the reason the port exists).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#endif

using namespace vigil;
namespace dec = vigil::detail::decompositions;

namespace {

template <std::size_t R, std::size_t C>
fixed_matrix<double, R, C> random_matrix(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    fixed_matrix<double, R, C> m;
    for (double& v : m.values) v = u(rng);
    return m;
}
/// A random orthogonal matrix: the product of N reflections I - 2 w w^T / |w|^2.
template <std::size_t N>
fixed_matrix<double, N, N> random_orthogonal(std::mt19937_64& rng) {
    auto q = fixed_matrix<double, N, N>::identity();
    for (std::size_t k = 0; k < N; ++k) {
        const auto w = random_matrix<N, 1>(rng);
        const double w2 = dot(w, w);
        auto h = fixed_matrix<double, N, N>::identity();
        for (std::size_t i = 0; i < N; ++i)
            for (std::size_t j = 0; j < N; ++j) h(i, j) -= 2 * w[i] * w[j] / w2;
        q = q * h;
    }
    return q;
}
template <std::size_t R, std::size_t C>
double max_abs(const fixed_matrix<double, R, C>& m) {
    double a = 0;
    for (const double v : m.values) a = std::max(a, std::abs(v));
    return a;
}

/// Checks that `e` is an eigen-decomposition of `a`: ascending values, orthonormal vectors and
/// a v = lambda v, to `tolerance` relative to the largest |element| of a.
template <std::size_t N>
void check_eigen(const fixed_matrix<double, N, N>& a, const dec::symmetric_eigen_result<N>& e, double tolerance) {
    REQUIRE(e.ok);
    const double scale = max_abs(a);
    for (std::size_t i = 0; i + 1 < N; ++i) CHECK(e.values[i] <= e.values[i + 1]);
    CHECK(max_abs(transpose(e.vectors) * e.vectors - fixed_matrix<double, N, N>::identity()) < tolerance);
    for (std::size_t c = 0; c < N; ++c)
        for (std::size_t r = 0; r < N; ++r) {
            double av = 0;
            for (std::size_t k = 0; k < N; ++k) av += a(r, k) * e.vectors(k, c);
            CHECK(std::abs(av - e.values[c] * e.vectors(r, c)) < tolerance * scale);
        }
}

template <std::size_t N>
void known_spectrum(std::mt19937_64& rng) {
    // A = Q diag(lambda) Q^T with chosen lambda: 1..N (distinct), and a double zero (a null space)
    fixed_vector<double, N> lambda;
    for (std::size_t i = 0; i < N; ++i) lambda[i] = static_cast<double>(N - i) * (i % 2 ? -1.0 : 1.0);
    for (int zeros = 0; zeros < 2; ++zeros) {
        if (zeros) lambda[0] = lambda[1] = 0;
        const auto q = random_orthogonal<N>(rng);
        fixed_matrix<double, N, N> d{};
        for (std::size_t i = 0; i < N; ++i) d(i, i) = lambda[i];
        auto a = q * d * transpose(q);
        for (std::size_t i = 0; i < N; ++i)  // exactly symmetric, as M^T M is
            for (std::size_t j = 0; j < i; ++j) a(j, i) = a(i, j);
        const auto e = dec::symmetric_eigen(a);
        check_eigen(a, e, 1e-13);
        auto sorted = lambda.values;
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 0; i < N; ++i) CHECK(e.values[i] == Approx(sorted[i]).margin(1e-13));
    }
}

}  // namespace

TEST_CASE("decompositions: symmetric eigen-decomposition of matrices with a known spectrum") {
    std::mt19937_64 rng(1);
    known_spectrum<3>(rng);  // the closed-form 3 x 3 tridiagonalisation
    known_spectrum<9>(rng);  // planar EPnP
    known_spectrum<12>(rng); // EPnP
    // already diagonal (every reflector and rotation is the identity) and all zero
    const fixed_matrix<double, 4, 4> diagonal{{3, 0, 0, 0, 0, -1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0}};
    const auto e = dec::symmetric_eigen(diagonal);
    check_eigen(diagonal, e, 1e-15);
    CHECK(e.values == fixed_vector<double, 4>{{-1, 0, 2, 3}});
    const auto z = dec::symmetric_eigen(fixed_matrix<double, 5, 5>{});
    CHECK(z.ok);
    CHECK(z.values == fixed_vector<double, 5>{});
    CHECK(z.vectors == (fixed_matrix<double, 5, 5>::identity()));
}

TEST_CASE("decompositions: least squares by column-pivoting QR") {
    std::mt19937_64 rng(2);
    for (int trial = 0; trial < 20; ++trial) {
        // consistent systems give the solution back
        const auto a = random_matrix<6, 4>(rng);
        const auto x = random_matrix<4, 1>(rng);
        CHECK(max_abs(dec::least_squares(a, a * x) - x) < 1e-12);
        const auto s = random_matrix<3, 3>(rng);
        const auto y = random_matrix<3, 1>(rng);
        CHECK(max_abs(dec::least_squares(s, s * y) - y) < 1e-10);  // square, cond. up to ~1e3
        // inconsistent ones: the residual is orthogonal to the columns (the normal equations)
        const auto b = random_matrix<6, 1>(rng);
        const auto z = dec::least_squares(a, b);
        CHECK(max_abs(transpose(a) * (a * z - b)) < 1e-13);
    }
    // rank 2 (column 2 = column 0 + column 1): the basic solution, 0 for the unknown of the
    // column found dependent (the last pivot), and an exact fit of consistent data
    auto a = random_matrix<6, 3>(rng);
    for (std::size_t r = 0; r < 6; ++r) a(r, 2) = a(r, 0) + a(r, 1);
    const vec3 x{{0.5, -2, 1}};
    const vec3 got = dec::least_squares(a, a * x);
    CHECK(max_abs(a * got - a * x) < 1e-13);
    CHECK(std::count(got.values.begin(), got.values.end(), 0.0) == 1);
    // a zero column: ranked last, its unknown 0, the others the least-squares fit of the rest
    auto with_zero = random_matrix<6, 3>(rng);
    for (std::size_t r = 0; r < 6; ++r) with_zero(r, 1) = 0;
    const auto rhs = random_matrix<6, 1>(rng);
    const vec3 fit = dec::least_squares(with_zero, rhs);
    CHECK(fit[1] == 0);
    CHECK(max_abs(transpose(with_zero) * (with_zero * fit - rhs)) < 1e-13);
}

TEST_CASE("decompositions: Cholesky solve") {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 20; ++trial) {
        const auto b = random_matrix<4, 4>(rng);
        auto a = transpose(b) * b;  // positive definite
        for (std::size_t i = 0; i < 4; ++i) a(i, i) += 0.1;
        const auto rhs = random_matrix<4, 1>(rng);
        fixed_vector<double, 4> x;
        REQUIRE(dec::cholesky_solve(a, rhs, x));
        CHECK(max_abs(a * x - rhs) < 1e-12);
    }
    // not positive definite: refused, x untouched
    const fixed_matrix<double, 3, 3> indefinite{{1, 2, 0, 2, 1, 0, 0, 0, 1}};
    vec3 x{{7, 7, 7}};
    CHECK_FALSE(dec::cholesky_solve(indefinite, vec3{{1, 1, 1}}, x));
    CHECK(x == vec3{{7, 7, 7}});
}

TEST_CASE("decompositions: 3 x 3 SVD") {
    std::mt19937_64 rng(4);
    const auto check = [](const mat3& m) {
        const auto d = dec::svd3(m);
        REQUIRE(d.ok);
        mat3 s{};
        for (std::size_t i = 0; i < 3; ++i) s(i, i) = d.singular[i];
        CHECK(max_abs(d.u * s * transpose(d.v) - m) < 1e-14 * std::max(1.0, max_abs(m)) * 10);
        CHECK(max_abs(transpose(d.u) * d.u - mat3::identity()) < 1e-14);
        CHECK(max_abs(transpose(d.v) * d.v - mat3::identity()) < 1e-14);
        CHECK(d.singular[0] >= d.singular[1]);
        CHECK(d.singular[1] >= d.singular[2]);
        CHECK(d.singular[2] >= 0);
    };
    for (int trial = 0; trial < 20; ++trial) check(random_matrix<3, 3>(rng));
    // rank 1 (an outer product, as the planar cross-covariance can nearly be) and a rotation
    const auto p = random_matrix<3, 1>(rng), q = random_matrix<3, 1>(rng);
    check(p * transpose(q));
    const mat3 r = rotation_from_vector(vec3{{0.3, -1.2, 2}});
    check(r);
    const auto d = dec::svd3(r);  // a rotation's singular values are all 1
    CHECK(max_abs(d.singular - vec3{{1, 1, 1}}) < 1e-15);
    // NaN: refused, not looped on
    mat3 bad = r;
    bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(dec::svd3(bad).ok);
}

#if VIGIL_HAVE_EIGEN
namespace {
template <std::size_t R, std::size_t C>
Eigen::MatrixXd to_eigen(const fixed_matrix<double, R, C>& m) {
    Eigen::MatrixXd e(R, C);
    for (std::size_t r = 0; r < R; ++r)
        for (std::size_t c = 0; c < C; ++c) e(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = m(r, c);
    return e;
}
template <std::size_t N>
void same_as_eigen_solver(std::mt19937_64& rng) {
    auto a = random_matrix<N, N>(rng);
    a = a + transpose(a);
    const auto ours = dec::symmetric_eigen(a);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> theirs(to_eigen(a));
    for (std::size_t i = 0; i < N; ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        CHECK(ours.values[i] == Approx(theirs.eigenvalues()[c]).margin(1e-14 * N));
        // the same vector and the same sign: both take the sign from the same reflectors and rotations
        for (std::size_t r = 0; r < N; ++r)
            CHECK(ours.vectors(r, i) == Approx(theirs.eigenvectors()(static_cast<Eigen::Index>(r), c)).margin(1e-12));
    }
}
template <std::size_t R, std::size_t C>
void same_as_eigen_qr(std::mt19937_64& rng) {
    const auto a = random_matrix<R, C>(rng);
    const auto b = random_matrix<R, 1>(rng);
    const Eigen::VectorXd theirs = to_eigen(a).colPivHouseholderQr().solve(to_eigen(b));
    const auto ours = dec::least_squares(a, b);
    for (std::size_t i = 0; i < C; ++i) CHECK(ours[i] == Approx(theirs[static_cast<Eigen::Index>(i)]).margin(1e-12));
}
}  // namespace

TEST_CASE("decompositions: the same results as Eigen 3.4 (the algorithms ported)") {
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 10; ++trial) {
        same_as_eigen_solver<3>(rng);
        same_as_eigen_solver<9>(rng);
        same_as_eigen_solver<12>(rng);
        same_as_eigen_qr<6, 3>(rng);  // the shapes EPnP solves
        same_as_eigen_qr<6, 4>(rng);
        same_as_eigen_qr<6, 5>(rng);
        same_as_eigen_qr<6, 6>(rng);
        same_as_eigen_qr<3, 3>(rng);
        const auto m = random_matrix<3, 3>(rng);
        const auto ours = dec::svd3(m);
        const Eigen::JacobiSVD<Eigen::MatrixXd> theirs(to_eigen(m), Eigen::ComputeFullU | Eigen::ComputeFullV);
        for (Eigen::Index i = 0; i < 3; ++i) {
            const auto k = static_cast<std::size_t>(i);
            CHECK(ours.singular[k] == Approx(theirs.singularValues()[i]).margin(1e-14));
            for (Eigen::Index r = 0; r < 3; ++r) {
                CHECK(ours.u(static_cast<std::size_t>(r), k) == Approx(theirs.matrixU()(r, i)).margin(1e-13));
                CHECK(ours.v(static_cast<std::size_t>(r), k) == Approx(theirs.matrixV()(r, i)).margin(1e-13));
            }
        }
    }
}
#else
TEST_CASE("decompositions: the same results as Eigen 3.4 (the algorithms ported)") {
    vigil_test::skipped("Eigen not found: no comparison with the library the algorithms come from");
}
#endif
