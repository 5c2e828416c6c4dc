// Yaw, pitch and roll of an object (the driver's head, Sect. 6.3) from its rotation matrix, and back.
// The head-pose estimate of Sect. 6.3.2 (EPnP, vigil/geometry/epnp.hpp) gives a rotation R; the
// fuzzy fusion of Chapter 8 reads it as three angles with the signs of Table 8.1:
//     yaw   [-65, 0] deg Left,  [0, +65] deg Right
//     pitch [-45, 0] deg Up,    [0, +45] deg Down
//     roll  [-45, 0] deg Left,  [0, +45] deg Right
// where left and right are the driver's own (Sect. 8.6: looking "toward the left-hand side of the
// road" is yaw = -30 deg). This header fixes one convention that gives exactly those signs.
//
// Frames (both right-handed):
//   camera  Xs to the image right, Ys to the image bottom, Zs along the optical axis into the scene
//           (OpenCV's camera frame; vigil::extrinsics maps object points into it: Ps = R Pw + t).
//   object  the frame of the 3D model (e.g. a generic face model), chosen so that at the reference
//           pose (the subject looks straight into the camera) it is parallel to the camera frame:
//           X towards the image right (the subject's LEFT), Y down (towards the chin), Z away
//           from the camera (from the face into the head; the face looks along -Z).
//           A model written with Y up and Z towards the viewer (common in 3D files) becomes this
//           frame by negating its Y and Z coordinates.
//
// Angles (radians), R = rotation_y(yaw) * rotation_x(pitch) * rotation_z(-roll), rotation_* of
// vigil/geometry/matrix.hpp (right-handed, counter-clockwise seen from the positive axis):
//   yaw    about the camera's vertical Ys axis. > 0: the face turns to the subject's right (the
//          nose moves towards the image left).                                    Range (-pi, pi].
//   pitch  about the head's X axis after the yaw. > 0: the face turns down (chin towards the
//          chest, the nose moves towards the image bottom).                       Range [-pi/2, pi/2].
//   roll   about the head's viewing axis (-Z, out of the face towards the camera) after yaw and
//          pitch. > 0: the head tilts towards the subject's right shoulder (the top of the head
//          moves towards the image left).                                         Range (-pi, pi].
// At pitch = +-pi/2 (looking straight up or down) yaw and roll turn about the same axis (gimbal
// lock); to_yaw_pitch_roll then returns roll = 0 and puts the whole turn into the yaw.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/geometry/matrix.hpp"

namespace vigil::inline VIGIL_ABI {

/// Head-pose angles in radians; see the convention at the top of vigil/geometry/euler.hpp.
struct yaw_pitch_roll {
    double yaw = 0;
    double pitch = 0;
    double roll = 0;

    /// The same angles in degrees (Table 8.1 states its ranges in degrees).
    [[nodiscard]] constexpr yaw_pitch_roll in_degrees() const noexcept {
        constexpr double k = 180.0 / std::numbers::pi;
        return {yaw * k, pitch * k, roll * k};
    }
    /// Angles given in degrees, converted to radians.
    [[nodiscard]] static constexpr yaw_pitch_roll from_degrees(double yaw, double pitch, double roll) noexcept {
        constexpr double k = std::numbers::pi / 180.0;
        return {yaw * k, pitch * k, roll * k};
    }
    friend constexpr bool operator==(const yaw_pitch_roll&, const yaw_pitch_roll&) = default;
};

/// R = rotation_y(yaw) * rotation_x(pitch) * rotation_z(-roll): the object-to-camera rotation of a
/// head with these angles. Any angles are accepted (they need not lie in the ranges above).
[[nodiscard]] inline mat3 rotation_from_yaw_pitch_roll(const yaw_pitch_roll& a) noexcept {
    return rotation_y(a.yaw) * rotation_x(a.pitch) * rotation_z(-a.roll);
}

/// How far a matrix may be from a rotation for to_yaw_pitch_roll: max |(R^T R - I)_ij|.
inline constexpr double rotation_tolerance = 1e-6;

/// The angles of a rotation matrix (the inverse of rotation_from_yaw_pitch_roll), in the ranges
/// yaw (-pi, pi], pitch [-pi/2, pi/2], roll (-pi, pi]. With
///     R = Ry(a) Rx(b) Rz(c),  c = -roll:
///     R(1,2) = -sin b,  R(0,2) = sin a cos b,  R(2,2) = cos a cos b,
///     R(1,0) = cos b sin c,  R(1,1) = cos b cos c
/// so b = atan2(-R(1,2), hypot(R(1,0), R(1,1))), a = atan2(R(0,2), R(2,2)), c = atan2(R(1,0), R(1,1)).
/// At cos b = 0 (gimbal lock) c = 0 and a = atan2(-R(2,0), R(0,0)).
/// Throws vigil::error when an element is not finite, when R is not orthonormal within `tolerance`
/// or when det R < 0 (a reflection).
[[nodiscard]] inline yaw_pitch_roll to_yaw_pitch_roll(const mat3& r, double tolerance = rotation_tolerance) {
    for (std::size_t i = 0; i < 9; ++i)
        if (!std::isfinite(r.values[i]))
            fail("to_yaw_pitch_roll: element " + std::to_string(i) + " of the rotation matrix is not finite");
    const mat3 rtr = transpose(r) * r;
    for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j)
            if (std::abs(rtr(i, j) - (i == j ? 1.0 : 0.0)) > tolerance)
                fail("to_yaw_pitch_roll: the matrix is not a rotation, (R^T R)(" + std::to_string(i) + "," +
                     std::to_string(j) + ") = " + std::to_string(rtr(i, j)) + ", expected " + (i == j ? "1" : "0"));
    if (determinant(r) < 0) fail("to_yaw_pitch_roll: det R < 0, the matrix is a reflection, not a rotation");

    const auto wrap = [](double angle) { return angle <= -std::numbers::pi ? angle + 2 * std::numbers::pi : angle; };
    const double cos_pitch = std::hypot(r(1, 0), r(1, 1));
    yaw_pitch_roll a;
    a.pitch = std::atan2(-r(1, 2), cos_pitch);
    if (cos_pitch > 1e-12) {
        a.yaw = wrap(std::atan2(r(0, 2), r(2, 2)));
        a.roll = wrap(-std::atan2(r(1, 0), r(1, 1)));
    } else {  // gimbal lock: Ry(a) Rx(+-pi/2) has R(0,0) = cos a, R(2,0) = -sin a
        a.yaw = wrap(std::atan2(-r(2, 0), r(0, 0)));
        a.roll = 0;
    }
    return a;
}

}  // namespace vigil::inline VIGIL_ABI
