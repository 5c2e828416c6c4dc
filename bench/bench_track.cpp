// bench_track: vigil::kalman_filter against cv::KalmanFilter (OpenCV 4.6, CV_64F) on the book's
// face tracker model (Sect. 5.6, Eq. 5.2-5.5): 7 states (x, y, w, vx, vy, ax, ay), constant
// acceleration, 3 measurements (x, y, w), at 30 frames a second. A unit is 1000 predict + update
// steps along one noisy synthetic face trajectory; both filters see the same measurements and their
// states are compared after every step (max |difference|: OpenCV's covariance update is
// Eq. 4.98's (I - K H) P, vigil's the Joseph form, equal in exact arithmetic).
//
//   bench_track [harness options: --batches N --batch-seconds S --fresh]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>
#include <vigil/track/kalman.hpp>

#include "harness.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/video/tracking.hpp>
#endif

namespace {

constexpr std::size_t states = 7, measured = 3;
using filter = vigil::kalman_filter<states, measured>;

/// The face model of Sect. 5.6 at time step dt: x' = x + vx dt + ax dt^2 / 2, vx' = vx + ax dt
/// (the same for y), w constant; the measurement is (x, y, w).
filter face_model(double dt) {
    filter f;
    f.transition = filter::state_matrix::identity();
    for (std::size_t i : {0u, 1u}) {
        f.transition(i, 3 + i) = dt;
        f.transition(i, 5 + i) = 0.5 * dt * dt;
        f.transition(3 + i, 5 + i) = dt;
    }
    f.measurement = {};
    for (std::size_t i = 0; i < measured; ++i) f.measurement(i, i) = 1;
    f.process_noise = filter::state_matrix::identity();
    for (std::size_t i = 0; i < states; ++i) f.process_noise(i, i) = i < 3 ? 1e-2 : 1e-1;
    f.measurement_noise = filter::measurement_covariance::identity();
    for (std::size_t i = 0; i < measured; ++i) f.measurement_noise(i, i) = 4;  // 2-pixel detector noise
    f.covariance = filter::state_matrix::identity();
    for (std::size_t i = 0; i < states; ++i) f.covariance(i, i) = 100;
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    vigil_bench::harness h(argc, argv, "bench_track: vigil::kalman_filter vs cv::KalmanFilter, 7 states x 3 measurements, 1000 steps a call");
    constexpr double dt = 1.0 / 30;
    constexpr int steps = 1000;
    std::mt19937 rng(2017);
    std::normal_distribution<double> noise(0, 2);
    std::vector<std::array<double, measured>> z(steps);
    for (int k = 0; k < steps; ++k) {  // a face drifting in a circle, its width breathing
        const double t = k * dt;
        z[static_cast<std::size_t>(k)] = {320 + 80 * std::cos(t) + noise(rng), 240 + 60 * std::sin(1.3 * t) + noise(rng),
                                          120 + 10 * std::sin(0.5 * t) + noise(rng)};
    }
    const filter start = face_model(dt);
    std::vector<std::array<double, states>> ours(steps), theirs(steps);

    h.add("face tracker, 1000 steps", [&] {
        vigil_bench::bench_case c;
        c.ours.push_back({"kalman_filter", [&] {
                              filter f = start;
                              for (int k = 0; k < steps; ++k) {
                                  f.predict();
                                  const auto& m = z[static_cast<std::size_t>(k)];
                                  f.update({{m[0], m[1], m[2]}});
                                  for (std::size_t i = 0; i < states; ++i) ours[static_cast<std::size_t>(k)][i] = f.state[i];
                              }
                          }});
#if VIGIL_HAVE_OPENCV
        c.peer = {"cv::KalmanFilter", [&] {
                      cv::KalmanFilter kf(static_cast<int>(states), static_cast<int>(measured), 0, CV_64F);
                      for (int r = 0; r < static_cast<int>(states); ++r) {
                          for (int col = 0; col < static_cast<int>(states); ++col) {
                              kf.transitionMatrix.at<double>(r, col) = start.transition(std::size_t(r), std::size_t(col));
                              kf.processNoiseCov.at<double>(r, col) = start.process_noise(std::size_t(r), std::size_t(col));
                              kf.errorCovPost.at<double>(r, col) = start.covariance(std::size_t(r), std::size_t(col));
                          }
                          kf.statePost.at<double>(r) = 0;
                      }
                      for (int r = 0; r < static_cast<int>(measured); ++r)
                          for (int col = 0; col < static_cast<int>(states); ++col)
                              kf.measurementMatrix.at<double>(r, col) = start.measurement(std::size_t(r), std::size_t(col));
                      for (int r = 0; r < static_cast<int>(measured); ++r)
                          for (int col = 0; col < static_cast<int>(measured); ++col)
                              kf.measurementNoiseCov.at<double>(r, col) = start.measurement_noise(std::size_t(r), std::size_t(col));
                      cv::Mat m(static_cast<int>(measured), 1, CV_64F);
                      for (int k = 0; k < steps; ++k) {
                          kf.predict();
                          for (int i = 0; i < static_cast<int>(measured); ++i) m.at<double>(i) = z[static_cast<std::size_t>(k)][std::size_t(i)];
                          const cv::Mat& s = kf.correct(m);
                          for (std::size_t i = 0; i < states; ++i) theirs[static_cast<std::size_t>(k)][i] = s.at<double>(static_cast<int>(i));
                      }
                  }};
        c.outputs = [&] {
            double diff = 0;
            for (int k = 0; k < steps; ++k)
                for (std::size_t i = 0; i < states; ++i)
                    diff = std::max(diff, std::abs(ours[static_cast<std::size_t>(k)][i] - theirs[static_cast<std::size_t>(k)][i]));
            return vigil_bench::max_difference(diff, 1e-6, "states ");
        };
#else
        c.note = "OpenCV not installed: vigil's time only";
#endif
        return c;
    });
    return h.finish();
}
