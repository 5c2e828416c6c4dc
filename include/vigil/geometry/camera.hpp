// The pinhole camera of Sect. 3.5 and canonical stereo geometry of Sect. 3.6:
// central projection (Eq. 3.14), intrinsics K and extrinsics A (Eq. 3.15-3.16), and the left and
// right projections of a rectified stereo pair (Eq. 3.17-3.18) with disparity <-> depth.
// Everything here is constexpr except what needs a square root or trigonometry.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/geometry/matrix.hpp"

namespace vigil::inline VIGIL_ABI {

/// Eq. 3.14: central projection of a point (Xs, Ys, Zs) in camera coordinates onto the undistorted
/// image plane at focal length f, origin at the principal point: (f Xs / Zs, f Ys / Zs).
/// Zs must not be zero (points with Zs <= 0 are behind the camera; their image is returned as is).
[[nodiscard]] constexpr vec2 pinhole_project(const vec3& camera_point, double focal_length) noexcept {
    return {{focal_length * camera_point[0] / camera_point[2], focal_length * camera_point[1] / camera_point[2]}};
}

/// Intrinsic parameters (Sect. 3.5): the matrix
///     K = [ fx  skew  cx ]      fx = f / ex, fy = f / ey (focal length in units of the sensor
///         [ 0   fy    cy ]      cell edge lengths ex, ey), skew s, principal point (cx, cy)
///         [ 0   0     1  ]
/// in pixels. The same layout as OpenCV's camera matrix.
struct intrinsics {
    double fx = 1;
    double fy = 1;
    double cx = 0;
    double cy = 0;
    double skew = 0;

    /// From the book's parameters: focal length f, cell edge lengths ex and ey, skew s and the
    /// principal point (cx, cy). Throws vigil::error for non-positive cell sizes.
    [[nodiscard]] static constexpr intrinsics from_sensor(double focal_length, double cell_width, double cell_height,
                                                          double cx, double cy, double skew = 0) {
        if (!(cell_width > 0) || !(cell_height > 0))
            fail("intrinsics::from_sensor: cell edge lengths must be positive, got " + std::to_string(cell_width) +
                 " and " + std::to_string(cell_height));
        return {focal_length / cell_width, focal_length / cell_height, cx, cy, skew};
    }
    /// From a 3x3 camera matrix (row 2 must be 0 0 1, element (1,0) zero).
    [[nodiscard]] static constexpr intrinsics from_matrix(const mat3& k) {
        if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
            fail("intrinsics::from_matrix: expected an upper triangular matrix with K(2,2) = 1");
        return {k(0, 0), k(1, 1), k(0, 2), k(1, 2), k(0, 1)};
    }

    [[nodiscard]] constexpr mat3 matrix() const noexcept { return {{fx, skew, cx, 0, fy, cy, 0, 0, 1}}; }

    /// K (X, Y, Z)^T dehomogenised: the pixel of a point in camera coordinates (Zs != 0).
    [[nodiscard]] constexpr vec2 to_pixel(const vec3& camera_point) const noexcept {
        const double x = camera_point[0] / camera_point[2], y = camera_point[1] / camera_point[2];
        return {{fx * x + skew * y + cx, fy * y + cy}};
    }
    /// The ray through pixel (x, y): the camera point at depth Zs = 1 that projects onto it.
    [[nodiscard]] constexpr vec3 to_ray(const vec2& pixel) const noexcept {
        const double y = (pixel[1] - cy) / fy;
        return {{(pixel[0] - cx - skew * y) / fx, y, 1.0}};
    }
    friend constexpr bool operator==(const intrinsics&, const intrinsics&) = default;
};

/// Extrinsic parameters: the Euclidean transform from world to camera coordinates,
/// Ps = rotation * Pw + translation (OpenCV's rvec/tvec convention).
///
/// The book (Eq. 3.15) states the camera's *pose* instead: R and t map camera coordinates into the
/// world, Pw = R Ps + t, so that the 4x4 extrinsic matrix is A = [R^T, -R^T t; 0^T, 1]
/// (this is how we read the garbled matrix of Eq. 3.15; see docs/geometry.md). from_pose() builds
/// that; pose_rotation() and pose_translation() give R and t back.
struct extrinsics {
    mat3 rotation = mat3::identity();
    vec3 translation{};

    /// From the book's camera pose (R, t) of Eq. 3.15: rotation = R^T, translation = -R^T t.
    [[nodiscard]] static constexpr extrinsics from_pose(const mat3& r, const vec3& t) noexcept {
        const mat3 rt = transpose(r);
        return {rt, -(rt * t)};
    }
    [[nodiscard]] constexpr mat3 pose_rotation() const noexcept { return transpose(rotation); }
    [[nodiscard]] constexpr vec3 pose_translation() const noexcept { return -(transpose(rotation) * translation); }

    /// The 4x4 matrix A of Eq. 3.16.
    [[nodiscard]] constexpr mat4 matrix() const noexcept {
        mat4 a{};
        for (std::size_t r = 0; r < 3; ++r) {
            for (std::size_t c = 0; c < 3; ++c) a(r, c) = rotation(r, c);
            a(r, 3) = translation[r];
        }
        a(3, 3) = 1;
        return a;
    }
    /// World point -> camera coordinates.
    [[nodiscard]] constexpr vec3 to_camera(const vec3& world_point) const noexcept {
        return rotation * world_point + translation;
    }
    friend constexpr bool operator==(const extrinsics&, const extrinsics&) = default;
};

/// The 3x4 camera matrix C = [K | 0] A of Eq. 3.16.
[[nodiscard]] constexpr mat3x4 camera_matrix(const intrinsics& k, const extrinsics& a) noexcept {
    mat3x4 k0{};
    const mat3 km = k.matrix();
    for (std::size_t r = 0; r < 3; ++r)
        for (std::size_t c = 0; c < 3; ++c) k0(r, c) = km(r, c);
    return k0 * a.matrix();
}

/// Eq. 3.15: the pixel p = (x, y) with k (x, y, 1)^T = [K | 0] A (Xw, Yw, Zw, 1)^T, k != 0.
/// The point must not lie in the camera's focal plane (Zs = 0).
[[nodiscard]] constexpr vec2 project(const intrinsics& k, const extrinsics& a, const vec3& world_point) noexcept {
    return k.to_pixel(a.to_camera(world_point));
}
/// The same through a precomputed camera matrix C: dehomogenise(C (Xw, Yw, Zw, 1)^T).
[[nodiscard]] constexpr vec2 project(const mat3x4& c, const vec3& world_point) noexcept {
    return dehomogenise(c * homogeneous(world_point));
}

/// Canonical (rectified) stereo geometry (Sect. 3.6): two identical pinhole cameras, the right one
/// translated by the baseline b along the Xs axis of the left one. `focal_length` and the
/// principal point (of the left camera) are in pixels. `disparity_offset` (Middlebury's doffs) is
/// the x difference of the two principal points, doffs = cx_right - cx_left in Middlebury's
/// calib.txt (cx1 - cx0): an image disparity d corresponds to the geometric disparity
/// d + doffs of Eq. 3.17-3.18 (0 for an ideally rectified pair with a shared principal point).
/// The baseline's unit is the unit of all 3D coordinates.
struct canonical_stereo {
    double focal_length = 1;
    double baseline = 1;
    double cx = 0;
    double cy = 0;
    double disparity_offset = 0;

    /// Eq. 3.17: (f Xs / Zs, f Ys / Zs) in left image-plane coordinates (origin at the principal point).
    [[nodiscard]] constexpr vec2 project_left(const vec3& p) const noexcept {
        return {{focal_length * p[0] / p[2], focal_length * p[1] / p[2]}};
    }
    /// Eq. 3.18: (f (Xs - b) / Zs, f Ys / Zs) in right image-plane coordinates.
    [[nodiscard]] constexpr vec2 project_right(const vec3& p) const noexcept {
        return {{focal_length * (p[0] - baseline) / p[2], focal_length * p[1] / p[2]}};
    }
    /// x_L - x_R = f b / Zs (from Eq. 3.17-3.18), minus the disparity offset: the disparity an
    /// image-based matcher finds. Zs must not be zero.
    [[nodiscard]] constexpr double disparity(double depth) const noexcept {
        return focal_length * baseline / depth - disparity_offset;
    }
    /// Zs = f b / (d + doffs). Returns +infinity for d + doffs <= 0 (at or beyond infinity).
    [[nodiscard]] constexpr double depth(double disparity) const noexcept {
        const double d = disparity + disparity_offset;
        return d > 0 ? focal_length * baseline / d : std::numeric_limits<double>::infinity();
    }
    /// The camera point seen at left pixel (x, y) with disparity d: Zs = f b / (d + doffs),
    /// Xs = (x - cx) Zs / f, Ys = (y - cy) Zs / f. d + doffs must be positive.
    [[nodiscard]] constexpr vec3 triangulate(double x, double y, double disparity) const noexcept {
        const double z = depth(disparity);
        return {{(x - cx) * z / focal_length, (y - cy) * z / focal_length, z}};
    }
    friend constexpr bool operator==(const canonical_stereo&, const canonical_stereo&) = default;
};

}  // namespace vigil::inline VIGIL_ABI
