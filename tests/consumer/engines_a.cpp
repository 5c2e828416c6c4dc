// First translation unit: EPnP against the pose that made the pixels; main prints both reports and
// fails on a wrong pose.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <vigil/core/image.hpp>
#include <vigil/geometry/epnp.hpp>
#include <vigil/haar/detect.hpp>
#include <vigil/haar/load.hpp>

#include "engines.hpp"

namespace {
const vigil::intrinsics camera{800, 780, 320, 240, 0};
const vigil::extrinsics truth{vigil::rotation_from_vector(vigil::vec3{{0.1, -0.2, 0.3}}), vigil::vec3{{0.1, -0.2, 5}}};
double pose_error = 1;
}  // namespace

std::string pose_report() {
    const std::vector<vigil::vec3> object{{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 1, 0.5}}, {{-1, 0.5, 0.2}}};
    std::vector<vigil::vec2> pixels;
    for (const vigil::vec3& p : object) pixels.push_back(vigil::project(camera, truth, p));
    const vigil::pnp_result r = vigil::solve_epnp(object, pixels, camera);
    pose_error = 0;
    for (std::size_t i = 0; i < 9; ++i) pose_error = std::max(pose_error, std::abs(r.rotation.values[i] - truth.rotation.values[i]));
    char text[200];
    std::snprintf(text, sizeof text, "pose t = %.12f %.12f %.12f, N = %d\n", r.translation[0], r.translation[1],
                  r.translation[2], r.beta_count);
    return text;
}

int main() {
    const std::string a = pose_report(), b = detect_report();
    std::fputs(a.c_str(), stdout);
    std::fputs(b.c_str(), stdout);
    return pose_error < 1e-9 ? 0 : 1;
}
