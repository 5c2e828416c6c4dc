// bench_pnp: vigil::solve_epnp against cv::solvePnP(..., SOLVEPNP_EPNP) on the same synthetic scenes
// (n = 5 (the book's EP5P), 6, 20, 68, 200 points in [-1, 1]^3, random pose 3..7 units in front of
// an 800 px camera, 1 px Gaussian pixel noise), single thread. Prints the median time per call of
// repeated runs, the ratio OpenCV / vigil, and how well the poses agree (with each other and with
// the generating pose). Usage: bench_pnp [scenes per n (default 200)] [runs (default 15)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>
#include <vigil/geometry/epnp.hpp>

#include "pnp_scene.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

using namespace vigil;

namespace {

using vigil_test::rotation_angle;

/// A synthetic scene (tests/support/pnp_scene.hpp) and, for OpenCV, the same points as cv types.
struct scene : vigil_test::pnp_scene {
    explicit scene(vigil_test::pnp_scene s) : vigil_test::pnp_scene(std::move(s)) {
#if VIGIL_HAVE_OPENCV
        for (const vec3& p : object) cv_object.emplace_back(p[0], p[1], p[2]);
        for (const vec2& x : image) cv_image.emplace_back(x[0], x[1]);
#endif
    }
#if VIGIL_HAVE_OPENCV
    std::vector<cv::Point3d> cv_object;
    std::vector<cv::Point2d> cv_image;
#endif
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}
template <class F>
double seconds(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    const int scenes_per_n = argc > 1 ? std::max(1, std::atoi(argv[1])) : 200;
    const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 15;
    const intrinsics k = vigil_test::pnp_test_camera;
#if VIGIL_HAVE_OPENCV
    cv::setNumThreads(1);
    const cv::Mat km = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
#else
    std::printf("OpenCV not installed: timing vigil only\n");
#endif
    std::printf("%5s %12s %12s %8s %14s %14s %14s %14s\n", "n", "vigil us", "opencv us", "ratio", "med |dR| deg",
                "max |dR| deg", "vigil err deg", "opencv err deg");
    std::mt19937_64 rng(2026);
    for (const std::size_t n : {5u, 6u, 20u, 68u, 200u}) {
        std::vector<scene> scenes;
        for (int i = 0; i < scenes_per_n; ++i) scenes.emplace_back(vigil_test::make_pnp_scene(rng, n, false, 1.0, k));
        std::vector<pnp_result> ours(scenes.size());
        std::vector<double> ours_times, cv_times;
        for (int run = 0; run < runs; ++run) {
            ours_times.push_back(seconds([&] {
                for (std::size_t i = 0; i < scenes.size(); ++i) ours[i] = solve_epnp(scenes[i].object, scenes[i].image, k);
            }));
        }
#if VIGIL_HAVE_OPENCV
        std::vector<cv::Mat> rvecs(scenes.size()), tvecs(scenes.size());
        for (int run = 0; run < runs; ++run) {
            cv_times.push_back(seconds([&] {
                for (std::size_t i = 0; i < scenes.size(); ++i)
                    cv::solvePnP(scenes[i].cv_object, scenes[i].cv_image, km, cv::noArray(), rvecs[i], tvecs[i], false,
                                 cv::SOLVEPNP_EPNP);
            }));
        }
        std::vector<double> between, ours_err, cv_err;
        for (std::size_t i = 0; i < scenes.size(); ++i) {
            cv::Mat r;
            cv::Rodrigues(rvecs[i], r);
            mat3 rc;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) rc(static_cast<std::size_t>(a), static_cast<std::size_t>(b)) = r.at<double>(a, b);
            between.push_back(rotation_angle(ours[i].rotation, rc));
            ours_err.push_back(rotation_angle(ours[i].rotation, scenes[i].rotation));
            cv_err.push_back(rotation_angle(rc, scenes[i].rotation));
        }
        const double deg = 180 / 3.14159265358979323846;
        const double t_ours = median(ours_times) / static_cast<double>(scenes.size()) * 1e6;
        const double t_cv = median(cv_times) / static_cast<double>(scenes.size()) * 1e6;
        std::printf("%5zu %12.2f %12.2f %8.2f %14.4f %14.4f %14.4f %14.4f\n", n, t_ours, t_cv, t_cv / t_ours,
                    median(between) * deg, *std::max_element(between.begin(), between.end()) * deg,
                    median(ours_err) * deg, median(cv_err) * deg);
#else
        std::printf("%5zu %12.2f\n", n, median(ours_times) / static_cast<double>(scenes.size()) * 1e6);
#endif
    }
    std::printf("ratio = OpenCV time / vigil time (median of %d runs over %d scenes each); |dR| = angle between the\n"
                "two rotations; err = median angle to the generating rotation (1 px noise).\n",
                runs, scenes_per_n);
    return 0;
}
