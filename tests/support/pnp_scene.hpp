// Synthetic perspective-n-point scenes with a known pose, shared by tests/geometry/epnp.cpp and
// bench/bench_pnp.cpp (the truth a PnP solver is compared with is the R, t that made the pixels).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>
#include <vigil/geometry/camera.hpp>
#include <vigil/geometry/matrix.hpp>

namespace vigil_test {

/// Object points, their pixels, and the pose that projected them.
struct pnp_scene {
    std::vector<vigil::vec3> object;
    std::vector<vigil::vec2> image;
    vigil::mat3 rotation;
    vigil::vec3 translation;
};

/// The camera of the tests and the bench: 800 x 780 px focal lengths, principal point (320, 240).
inline constexpr vigil::intrinsics pnp_test_camera{800, 780, 320, 240, 0};

/// n points uniform in [-1, 1]^3 (or in a tilted plane through the origin), a random rotation and a
/// translation 3..7 units in front of the camera; pixels projected exactly, plus Gaussian noise of
/// `noise_px` pixels. Draws from `rng` in a fixed order (rotation, translation, then per point its
/// coordinates and the two noise values), so a seed gives the same scenes on every platform.
inline pnp_scene make_pnp_scene(std::mt19937_64& rng, std::size_t n, bool planar, double noise_px,
                                const vigil::intrinsics& k = pnp_test_camera) {
    using vigil::vec2;
    using vigil::vec3;
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> g(0, 1);
    pnp_scene s;
    s.rotation = vigil::rotation_from_vector(vec3{{2 * u(rng), 2 * u(rng), 2 * u(rng)}});
    s.translation = vec3{{0.5 * u(rng), 0.5 * u(rng), 5 + 2 * u(rng)}};
    const vigil::mat3 tilt = vigil::rotation_x(0.3) * vigil::rotation_y(-0.7);
    for (std::size_t i = 0; i < n; ++i) {
        vec3 p{{u(rng), u(rng), planar ? 0.0 : u(rng)}};
        if (planar) p = tilt * p;
        s.object.push_back(p);
        vec2 x = k.to_pixel(s.rotation * p + s.translation);
        x[0] += noise_px * g(rng);
        x[1] += noise_px * g(rng);
        s.image.push_back(x);
    }
    return s;
}

/// The angle of the rotation a b^T, from |a - b|_F = 2 sqrt(2) sin(angle / 2) (accurate near 0,
/// unlike acos of the trace).
inline double rotation_angle(const vigil::mat3& a, const vigil::mat3& b) {
    double f = 0;
    for (std::size_t i = 0; i < 9; ++i) f += (a.values[i] - b.values[i]) * (a.values[i] - b.values[i]);
    return 2 * std::asin(std::min(1.0, std::sqrt(f) / (2 * std::sqrt(2.0))));
}

}  // namespace vigil_test
