// bench_pnp: vigil::solve_epnp against cv::solvePnP(..., SOLVEPNP_EPNP) on the same synthetic scenes
// (n = 5 (the book's EP5P), 6, 20, 68, 200 points in [-1, 1]^3, random pose 3..7 units in front of
// an 800 px camera, 1 px Gaussian pixel noise), single thread, through the bench harness (thread CPU
// time, interleaved batches, median [min, max] of the per-batch ratios). A unit is one solve per
// scene of the case (200 scenes): the times shown are for 200 solves. Outputs: the median angle between
// the two rotations and each side's median angle to the generating rotation; DIFFERENT when
// vigil's median error exceeds OpenCV's by more than 10% (+0.01 degrees).
//   bench_pnp [harness options: --batches N --batch-seconds S --fresh --case n=5]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <memory>
#include <random>
#include <utility>
#include <vector>
#include <vigil/geometry/epnp.hpp>

#include "harness.hpp"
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

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    vigil_bench::harness h(argc, argv, "bench_pnp: vigil::solve_epnp vs cv::solvePnP(SOLVEPNP_EPNP), a call = 200 scenes (us per call / 200 = per solve)");
    constexpr int scenes_per_n = 200;
    const intrinsics k = vigil_test::pnp_test_camera;
#if VIGIL_HAVE_OPENCV
    cv::setNumThreads(1);
    const cv::Mat km = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
#endif
    std::mt19937_64 rng(2026);
    for (const std::size_t n : {5u, 6u, 20u, 68u, 200u}) {
        std::vector<scene> scenes;  // drawn for every n (also when filtered out: the same scenes for --case)
        for (int i = 0; i < scenes_per_n; ++i) scenes.emplace_back(vigil_test::make_pnp_scene(rng, n, false, 1.0, k));
        h.add("n=" + std::to_string(n), [&scenes, &k
#if VIGIL_HAVE_OPENCV
                                         , &km
#endif
        ] {
            vigil_bench::bench_case c;
            auto ours = std::make_shared<std::vector<pnp_result>>(scenes.size());
            c.ours.push_back({"solve_epnp", [&scenes, &k, ours] {
                                  for (std::size_t i = 0; i < scenes.size(); ++i)
                                      (*ours)[i] = solve_epnp(scenes[i].object, scenes[i].image, k);
                              }});
#if VIGIL_HAVE_OPENCV
            auto rvecs = std::make_shared<std::vector<cv::Mat>>(scenes.size());
            auto tvecs = std::make_shared<std::vector<cv::Mat>>(scenes.size());
            c.peer = {"cv::solvePnP", [&scenes, &km, rvecs, tvecs] {
                          for (std::size_t i = 0; i < scenes.size(); ++i)
                              cv::solvePnP(scenes[i].cv_object, scenes[i].cv_image, km, cv::noArray(), (*rvecs)[i],
                                           (*tvecs)[i], false, cv::SOLVEPNP_EPNP);
                      }};
            c.outputs = [&scenes, ours, rvecs] {
                std::vector<double> between, ours_err, cv_err;
                for (std::size_t i = 0; i < scenes.size(); ++i) {
                    cv::Mat r;
                    cv::Rodrigues((*rvecs)[i], r);
                    mat3 rc;
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) rc(std::size_t(a), std::size_t(b)) = r.at<double>(a, b);
                    between.push_back(rotation_angle((*ours)[i].rotation, rc));
                    ours_err.push_back(rotation_angle((*ours)[i].rotation, scenes[i].rotation));
                    cv_err.push_back(rotation_angle(rc, scenes[i].rotation));
                }
                const double deg = 180 / 3.14159265358979323846;
                const double e_ours = median_of(ours_err) * deg, e_cv = median_of(cv_err) * deg;
                char text[160];
                std::snprintf(text, sizeof text, "%serr vigil %.4f, OpenCV %.4f deg; median |dR| %.4f deg",
                              e_ours > 1.1 * e_cv + 0.01 ? "DIFFERENT: " : "", e_ours, e_cv, median_of(between) * deg);
                return std::string(text);
            };
#else
            c.note = "OpenCV not installed: vigil's time only";
#endif
            return c;
        });
    }
    return h.finish();
}
