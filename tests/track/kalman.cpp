// Tests of vigil/track/kalman.hpp: a step by hand, the analytic steady state (Riccati equation),
// cv::KalmanFilter on the same sequence, 10^6 steps of numerical robustness, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <random>
#include <vigil/track/kalman.hpp>

#if VIGIL_HAVE_OPENCV
#include <opencv2/video/tracking.hpp>
#endif
#include "test_data.hpp"

using namespace vigil;

namespace {
// Cholesky succeeds exactly when a symmetric matrix is positive definite.
template <std::size_t N>
bool positive_definite(const fixed_matrix<double, N, N>& p) {
    fixed_matrix<double, N, N> l{};
    for (std::size_t j = 0; j < N; ++j) {
        double d = p(j, j);
        for (std::size_t k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
        if (!(d > 0)) return false;
        l(j, j) = std::sqrt(d);
        for (std::size_t i = j + 1; i < N; ++i) {
            double s = p(i, j);
            for (std::size_t k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
            l(i, j) = s / l(j, j);
        }
    }
    return true;
}
}  // namespace

TEST_CASE("kalman_filter: one scalar step by hand") {
    // A = H = Q = R = P0 = 1, x0 = 0, z = 2: P- = 2, K = 2/3, x+ = 4/3, P+ = (1/3)^2 2 + (2/3)^2 = 2/3.
    kalman_filter<1, 1> f;
    f.measurement = {{1.0}};
    f.predict();
    CHECK(f.covariance(0, 0) == 2.0);
    f.update({{2.0}});
    CHECK(f.gain()(0, 0) == Approx(2.0 / 3.0));
    CHECK(f.state[0] == Approx(4.0 / 3.0));
    CHECK(f.covariance(0, 0) == Approx(2.0 / 3.0));
    CHECK(f.innovation()[0] == 2.0);
}

TEST_CASE("kalman_filter: the random walk converges to the Riccati steady state") {
    // A = H = 1: the prior variance solves P = P - P^2 / (P + r) + q, i.e. P^2 - q P - q r = 0.
    const double q = 0.5, r = 4.0;
    kalman_filter<1, 1> f;
    f.measurement = {{1.0}};
    f.process_noise = {{q}};
    f.measurement_noise = {{r}};
    for (int k = 0; k < 200; ++k) {
        f.predict();
        f.update({{0.0}});
    }
    const double prior = (q + std::sqrt(q * q + 4 * q * r)) / 2;
    CHECK(f.covariance(0, 0) == Approx(prior * r / (prior + r)).epsilon(1e-12));
    CHECK(f.gain()(0, 0) == Approx(prior / (prior + r)).epsilon(1e-12));
}

TEST_CASE("constant_velocity_tracker: model matrices by hand") {
    const auto f = constant_velocity_tracker<2>(0.5, 2.0, 9.0);
    CHECK(f.transition(0, 2) == 0.5);
    CHECK(f.transition(1, 3) == 0.5);
    CHECK(f.transition(0, 1) == 0.0);
    CHECK(f.process_noise(0, 0) == Approx(2.0 * 0.0625 / 4));
    CHECK(f.process_noise(0, 2) == Approx(2.0 * 0.125 / 2));
    CHECK(f.process_noise(2, 2) == Approx(2.0 * 0.25));
    CHECK(f.measurement_noise(1, 1) == 9.0);
    CHECK_THROWS_AS(constant_velocity_tracker<2>(0.0, 1.0, 1.0), vigil::error);
}

#if VIGIL_HAVE_OPENCV
TEST_CASE("kalman_filter: the same estimates as cv::KalmanFilter") {
    auto f = constant_velocity_tracker<2>(1.0, 0.1, 4.0);
    f.state = {{10, 20, 0, 0}};
    f.covariance = 100.0 * decltype(f)::state_matrix::identity();
    cv::KalmanFilter cv_filter(4, 2, 0, CV_64F);
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            cv_filter.transitionMatrix.at<double>(r, c) = f.transition(std::size_t(r), std::size_t(c));
            cv_filter.processNoiseCov.at<double>(r, c) = f.process_noise(std::size_t(r), std::size_t(c));
            cv_filter.errorCovPost.at<double>(r, c) = f.covariance(std::size_t(r), std::size_t(c));
        }
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 4; ++c) cv_filter.measurementMatrix.at<double>(r, c) = f.measurement(std::size_t(r), std::size_t(c));
    cv::setIdentity(cv_filter.measurementNoiseCov, cv::Scalar(4.0));
    for (int i = 0; i < 4; ++i) cv_filter.statePost.at<double>(i) = f.state[std::size_t(i)];
    std::mt19937 rng(42);
    std::normal_distribution<double> noise(0.0, 2.0);
    double worst = 0;
    for (int k = 0; k < 300; ++k) {
        const double z0 = 10 + 1.5 * k + noise(rng), z1 = 20 - 0.7 * k + noise(rng);
        f.predict();
        f.update({{z0, z1}});
        cv_filter.predict();
        const cv::Mat post = cv_filter.correct((cv::Mat_<double>(2, 1) << z0, z1));
        for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(post.at<double>(i) - f.state[std::size_t(i)]));
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                worst = std::max(worst, std::abs(cv_filter.errorCovPost.at<double>(r, c) -
                                                 f.covariance(std::size_t(r), std::size_t(c))));
    }
    // OpenCV updates P with Eq. 4.98's (I - K H) P-, we with the Joseph form: equal up to rounding.
    CHECK(worst < 1e-9);
}
#else
TEST_CASE("kalman_filter: the same estimates as cv::KalmanFilter") { vigil_test::skipped("OpenCV not installed"); }
#endif

TEST_CASE("kalman_filter: 10^6 steps keep the covariance symmetric positive definite") {
    auto f = constant_velocity_tracker<2>(1.0 / 30, 50.0, 1e-4);  // stiff: tiny measurement noise
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    bool healthy = true;
    for (int k = 1; k <= 1'000'000; ++k) {
        f.predict();
        f.update({{std::sin(k * 1e-3) * 100 + noise(rng), std::cos(k * 1e-3) * 100 + noise(rng)}});
        if (k % 1000 == 0) {
            for (std::size_t r = 0; r < 4; ++r)
                for (std::size_t c = 0; c < 4; ++c) healthy = healthy && f.covariance(r, c) == f.covariance(c, r);
            healthy = healthy && positive_definite(f.covariance);
        }
    }
    CHECK(healthy);
    // The estimate still follows the target: |x - 100 sin(k 1e-3)| well below 1.
    CHECK(std::abs(f.state[0] - std::sin(1'000'000 * 1e-3) * 100) < 0.1);
}

TEST_CASE("kalman_filter: bad input leaves the state unchanged") {
    kalman_filter<2, 1> f;
    f.measurement = {{1.0, 0.0}};
    f.state = {{3, 4}};
    CHECK_THROWS_WITH(f.update({{std::nan("")}}), Catch::Contains("measurement is not finite"));
    CHECK(f.state[0] == 3.0);
    f.covariance = {};
    f.measurement_noise = {};
    CHECK_THROWS_WITH(f.update({{1.0}}), Catch::Contains("innovation covariance"));
    CHECK(f.state[0] == 3.0);
}

TEST_CASE("kalman_filter: try_update returns update's failures as results, state unchanged") {
    kalman_filter<2, 1> f;
    f.measurement = {{1.0, 0.0}};
    f.state = {{3, 4}};
    const auto nan = f.try_update({{std::nan("")}});
    REQUIRE_FALSE(nan);
    CHECK(std::string(nan.message()) == "kalman_filter::update: measurement is not finite");
    CHECK_THROWS_WITH(f.update({{std::nan("")}}), nan.message());  // the same message thrown
    CHECK(f.state[0] == 3.0);
    f.covariance = {};
    f.measurement_noise = {};
    const auto zero = f.try_update({{1.0}});
    REQUIRE_FALSE(zero);
    CHECK(std::string(zero.message()) == "kalman_filter::update: innovation covariance is zero or not finite");
    CHECK(f.state[0] == 3.0);
    {  // two measured values, S = H P H^T + R = [1 1; 1 1]: singular with a non-zero scale
        kalman_filter<2, 2> g;
        g.measurement = decltype(g.measurement)::identity();
        g.covariance = {{1, 1, 1, 1}};
        g.measurement_noise = {};
        g.state = {{3, 4}};
        const auto singular = g.try_update({{1.0, 2.0}});
        CHECK(std::string(singular.message()) == "kalman_filter::update: innovation covariance H P H^T + R is singular");
        CHECK(g.state[0] == 3.0);
    }
    // A valid measurement: the same state as update() (P = I, R = 1: K = (1/2, 0), x = 3 + (5 - 3) / 2).
    f.covariance = decltype(f.covariance)::identity();
    f.measurement_noise = {{1.0}};
    REQUIRE(f.try_update({{5.0}}));
    CHECK(f.state[0] == 4.0);
    CHECK(f.state[1] == 4.0);
}
