// Tests of vigil/learn/gmm.hpp: densities and responsibilities by hand (Eq. 4.32, 4.40), the closed
// form for K = 1, recovery of a known 3-component mixture within sampling error, EM's monotone
// log-likelihood, singular covariances and bad input.
#include <catch2/catch.hpp>

#include "error_forms.hpp"
#include "test_data.hpp"

#if VIGIL_HAVE_EIGEN
#include <Eigen/Cholesky>  // llt() for drawing the samples (gmm.hpp needs only Eigen/Core)

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "vigil/learn/gmm.hpp"

namespace {

// Deterministic normal variates (LCG + Box-Muller), the same on every machine.
struct normal_source {
    std::uint64_t state;
    double uniform() {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
    }
    double normal() { return std::sqrt(-2 * std::log(uniform())) * std::cos(2 * std::numbers::pi * uniform()); }
};

vigil::gaussian_component component(double w, Eigen::Vector2d mean, Eigen::Matrix2d cov) {
    return {w, mean, cov};
}

}  // namespace

TEST_CASE("GMM: 1D density and responsibilities by hand (Eq. 4.32, 4.39, 4.40)", "[learn][gmm]") {
    Eigen::VectorXd m0(1), m1(1);
    m0 << 0.0;
    m1 << 2.0;
    const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
    const vigil::gaussian_mixture g({{0.5, m0, one}, {0.5, m1, one}});
    Eigen::VectorXd x(1);
    x << 1.0;
    // Equidistant from both means: equal responsibilities.
    CHECK(g.responsibilities(x)[0] == Approx(0.5));
    // Eq. 4.32 at x = 1: N(1 | 0, 1) = exp(-1/2) / sqrt(2 pi) = 0.24197; p(1) = 0.5 * 2 * 0.24197.
    CHECK(std::exp(g.log_gaussian(0, x)) == Approx(0.2419707245));
    CHECK(std::exp(g.log_density(x)) == Approx(0.2419707245));
    // x = 0: gamma_0 = N(0|0,1) / (N(0|0,1) + N(0|2,1)) = 1 / (1 + e^-2) = 0.880797.
    x << 0.0;
    CHECK(g.responsibilities(x)[0] == Approx(0.8807970780));
    CHECK(g.responsibilities(x)[1] == Approx(0.1192029220));
    // Far out, no underflow to 0/0 thanks to log-sum-exp: x = 60 belongs to the mean at 2.
    x << 60.0;
    CHECK(g.responsibilities(x)[1] == Approx(1.0));
    CHECK(std::isfinite(g.log_density(x)));
}

TEST_CASE("GMM: K = 1 gives the sample mean and the maximum-likelihood covariance", "[learn][gmm]") {
    normal_source r{99};
    Eigen::MatrixXd X(200, 3);
    for (int n = 0; n < 200; ++n) X.row(n) << r.normal() * 2 + 1, r.normal() - 3 + 0.5 * X(n, 0), r.normal() * 0.3;
    vigil::gmm_options o;
    o.regularisation = 0;
    const auto g = vigil::fit_gmm(X, 1, o);
    // Truth by plain loops: mean = (1/N) sum x_n, Sigma = (1/N) sum (x_n - mean)(x_n - mean)^T (Eq. 4.45).
    double mean[3] = {0, 0, 0};
    for (int n = 0; n < 200; ++n)
        for (int j = 0; j < 3; ++j) mean[j] += X(n, j) / 200;
    for (int j = 0; j < 3; ++j) CHECK(g.components()[0].mean[j] == Approx(mean[j]).margin(1e-12));
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int n = 0; n < 200; ++n) s += (X(n, i) - mean[i]) * (X(n, j) - mean[j]);
            CHECK(g.components()[0].covariance(i, j) == Approx(s / 200).margin(1e-12));
        }
    CHECK(g.components()[0].weight == 1.0);
    CHECK(g.converged);
}

TEST_CASE("GMM: EM recovers a known 3-component mixture from 6000 samples", "[learn][gmm]") {
    const double weights[3] = {0.5, 0.3, 0.2};
    const Eigen::Vector2d means[3] = {{0, 0}, {5, 1}, {1, 6}};
    Eigen::Matrix2d covs[3];
    covs[0] << 1.0, 0.3, 0.3, 0.5;
    covs[1] << 0.6, -0.2, -0.2, 0.8;
    covs[2] << 0.4, 0.0, 0.0, 1.5;
    const int N = 6000;
    normal_source r{2024};
    Eigen::MatrixXd X(N, 2);
    for (int n = 0; n < N; ++n) {
        const double u = r.uniform();
        const int k = u < 0.5 ? 0 : u < 0.8 ? 1 : 2;
        const Eigen::Matrix2d L = covs[k].llt().matrixL();
        X.row(n) = (means[k] + L * Eigen::Vector2d(r.normal(), r.normal())).transpose();
    }
    vigil::gmm_options o;
    o.regularisation = 0;
    const auto g = vigil::fit_gmm(X, 3, o);
    REQUIRE(g.converged);
    REQUIRE(g.size() == 3);
    // EM never decreases the log-likelihood (Dempster et al.; exact EM since regularisation = 0).
    for (std::size_t i = 1; i < g.log_likelihoods.size(); ++i)
        CHECK(g.log_likelihoods[i] >= g.log_likelihoods[i - 1] - 1e-9 * std::abs(g.log_likelihoods[i - 1]));
    // Match found components to true ones by the nearest mean, then compare within 4 standard
    // errors of the estimates from n_k = N pi_k samples:
    //   weight: sqrt(pi (1 - pi) / N); mean_j: sqrt(Sigma_jj / n_k);
    //   Sigma_ij: sqrt((Sigma_ii Sigma_jj + Sigma_ij^2) / n_k) (the variance of a sample covariance).
    for (int t = 0; t < 3; ++t) {
        std::size_t best = 0;
        for (std::size_t k = 1; k < 3; ++k)
            if ((g.components()[k].mean - means[t]).norm() < (g.components()[best].mean - means[t]).norm()) best = k;
        const auto& c = g.components()[best];
        const double nk = N * weights[t];
        INFO("component " << t << ": weight " << c.weight << ", mean " << c.mean.transpose() << ", covariance "
                          << c.covariance);
        CHECK(std::abs(c.weight - weights[t]) <= 4 * std::sqrt(weights[t] * (1 - weights[t]) / N));
        for (int j = 0; j < 2; ++j) CHECK(std::abs(c.mean[j] - means[t][j]) <= 4 * std::sqrt(covs[t](j, j) / nk));
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
                const double se = std::sqrt((covs[t](i, i) * covs[t](j, j) + covs[t](i, j) * covs[t](i, j)) / nk);
                CHECK(std::abs(c.covariance(i, j) - covs[t](i, j)) <= 4 * se);
            }
    }
    // Same seed, same fit.
    const auto again = vigil::fit_gmm(X, 3, o);
    CHECK(again.log_likelihoods == g.log_likelihoods);
    // The fitted mixture explains the data at least as well as the true one (it maximises Eq. 4.41).
    const vigil::gaussian_mixture truth({component(weights[0], means[0], covs[0]), component(weights[1], means[1], covs[1]),
                                         component(weights[2], means[2], covs[2])});
    CHECK(g.log_likelihood(X) >= truth.log_likelihood(X));
    CHECK(g.log_likelihood(X) == Approx(g.log_likelihoods.back()));
}

TEST_CASE("GMM: singular covariances are regularised, or reported", "[learn][gmm]") {
    // All samples on the line y = 2x: the covariance of Eq. 4.51 is singular.
    Eigen::MatrixXd X(50, 2);
    for (int n = 0; n < 50; ++n) X.row(n) << n * 0.1, n * 0.2;
    vigil::gmm_options o;
    o.regularisation = 0;
    CHECK_THROWS_WITH(vigil::fit_gmm(X, 1, o), Catch::Contains("singular") && Catch::Contains("regularisation"));
    // With the default regularisation r = 1e-6: Sigma = S + r I, exactly (documented result).
    const auto g = vigil::fit_gmm(X, 1);
    // S by hand: x = 0.1 n, n = 0..49: var(x) = 0.01 * (50^2 - 1) / 12 = 2.0825; y = 2x.
    CHECK(g.components()[0].covariance(0, 0) == Approx(2.0825 + 1e-6).epsilon(1e-12));
    CHECK(g.components()[0].covariance(1, 1) == Approx(4 * 2.0825 + 1e-6).epsilon(1e-12));
    CHECK(g.components()[0].covariance(0, 1) == Approx(2 * 2.0825).epsilon(1e-12));
    CHECK(std::isfinite(g.log_likelihoods.back()));
    // Repeated points: K = 2 on data with a duplicated item still fits.
    Eigen::MatrixXd Y(6, 1);
    Y << 0, 0, 0, 5, 5.5, 6;
    const auto h = vigil::fit_gmm(Y, 2);
    CHECK(std::isfinite(h.log_likelihoods.back()));
}

TEST_CASE("GMM: bad input gets a clear vigil::error", "[learn][gmm]") {
    Eigen::MatrixXd X(4, 2);
    X << 0, 0, 1, 0, 0, 1, 1, 1;
    CHECK_THROWS_WITH(vigil::fit_gmm(Eigen::MatrixXd(0, 2), 1), Catch::Contains("no samples"));
    CHECK_THROWS_WITH(vigil::fit_gmm(X, 5), Catch::Contains("K = 5") && Catch::Contains("4 samples"));
    CHECK_THROWS_WITH(vigil::fit_gmm(X, 0), Catch::Contains("K = 0"));
    Eigen::MatrixXd bad = X;
    bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(vigil::fit_gmm(bad, 1), Catch::Contains("sample 2") && Catch::Contains("not finite"));
    const Eigen::VectorXd m = Eigen::VectorXd::Zero(2);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
    CHECK_THROWS_WITH(vigil::gaussian_mixture({{0.7, m, I}, {0.7, m, I}}), Catch::Contains("not 1"));
    Eigen::MatrixXd neg = -I;
    CHECK_THROWS_WITH(vigil::gaussian_mixture({{1.0, m, neg}}), Catch::Contains("not positive definite"));
    CHECK_THROWS_AS(vigil::gaussian_mixture(std::vector<vigil::gaussian_component>{}), vigil::error);
    const vigil::gaussian_mixture g({{1.0, m, I}});
    CHECK_THROWS_WITH(g.log_density(Eigen::VectorXd::Zero(3)), Catch::Contains("3 values"));
    CHECK_THROWS_WITH(vigil::fit_gmm(Eigen::MatrixXd::Zero(4, 3), g), Catch::Contains("3 columns"));
}

TEST_CASE("GMM: the try_ forms return the errors the plain forms throw, and the same fit", "[learn][gmm]") {
    Eigen::MatrixXd line(50, 2);  // all samples on y = 2x: a singular covariance without regularisation
    for (int n = 0; n < 50; ++n) line.row(n) << n * 0.1, n * 0.2;
    vigil::gmm_options o;
    o.regularisation = 0;
    vigil_test::same_failure(vigil::try_fit_gmm(line, 1, o), [&] { return vigil::fit_gmm(line, 1, o); },
                             "covariance is singular or not positive definite");
    Eigen::MatrixXd bad = line;
    bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
    vigil_test::same_failure(vigil::try_fit_gmm(bad, 1), [&] { return vigil::fit_gmm(bad, 1); },
                             "fit_gmm: value 1 of sample 2 is not finite");
    const Eigen::VectorXd m = Eigen::VectorXd::Zero(2);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
    const std::vector<vigil::gaussian_component> heavy{{0.7, m, I}, {0.7, m, I}};
    vigil_test::same_failure(vigil::gaussian_mixture::try_make(heavy), [&] { return vigil::gaussian_mixture(heavy); },
                             "weights sum to 1.400000, not 1");
    const auto tried = vigil::try_fit_gmm(line, 1);
    REQUIRE(tried);
    const auto plain = vigil::fit_gmm(line, 1);
    CHECK(tried->components()[0].covariance == plain.components()[0].covariance);
    CHECK(tried->log_likelihoods == plain.log_likelihoods);
}

#else
TEST_CASE("GMM: needs Eigen", "[learn][gmm]") { vigil_test::skipped("Eigen not found, gmm.hpp not built"); }
#endif
