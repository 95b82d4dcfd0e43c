// Rotations in Blender's conventions: Euler orders and the conversions
// between a pose bone's rotation modes and quaternions. One home for them:
// the arm IK (generate), key reduction and the pose map (posemap) all read
// and write rotations this way.
//
// Conventions:
// - Quaternions are (w, x, y, z), as PoseBone.rotation_quaternion.
// - Euler angles are stored by axis (x, y, z), as PoseBone.rotation_euler,
//   in radians; the order names the axis applied first: "XYZ" means
//   R = Rz * Ry * Rx.
// - Axis-angle is (angle, x, y, z), as PoseBone.rotation_axis_angle: a
//   rotation by `angle` radians about the axis (normalised here; a zero
//   axis is no rotation, as in Blender).
// - A rotation mode is "QUATERNION", "AXIS_ANGLE" or an Euler order.
//
// Decisions [D]:
// - Euler angles from a quaternion or matrix: of the two solutions (and
//   their 2 pi shifts) the one closest to `previous` when given (so a
//   sequence has no jumps, like Blender's compatible Euler), else the one
//   with the smaller angles.
// - Axis-angle to a quaternion: the angle is wrapped into [-pi, pi] first
//   (as mathutils does), so the quaternion has w >= 0.
// - Axis-angle from a quaternion: the angle in [0, pi] (the quaternion's
//   sign is chosen with w >= 0), axis (0, 1, 0) for no rotation (Blender's
//   default axis).
#pragma once

#include <string>

#include "midimotion/core/types.h"

namespace midimotion::core {

enum class EulerOrder : int { kXYZ = 0, kXZY = 1, kYXZ = 2, kYZX = 3, kZXY = 4, kZYX = 5 };
EulerOrder euler_order_from_name(const std::string& name);  // throws InvalidArgument
const char* euler_order_name(EulerOrder order);
bool is_euler_order(const std::string& name);

// Rotation matrix of Euler angles (x, y, z by axis, radians) in `order`.
Mat3 euler_to_matrix(const Vec3& xyz, EulerOrder order);
// Euler angles (x, y, z by axis) of a rotation matrix (see [D]).
Vec3 matrix_to_euler(const Mat3& rotation, EulerOrder order, const Vec3* previous = nullptr);

// Channels of a rotation mode: 4 (quaternion, axis-angle) or 3 (Euler).
// Throws InvalidArgument (field "rotation_mode") for any other name.
int rotation_channels(const std::string& mode);

// Rows of `values` (N x rotation_channels(mode), in `mode`) as quaternions
// (N x 4). Quaternion rows are returned as they are; the others are unit
// quaternions (Euler: q_k q_j q_i of the half angles, Blender's sign).
// Throws InvalidArgument naming the field on a wrong width or mode.
RowMatrix rotations_to_quaternions(const RowMatrix& values, const std::string& mode);

// Quaternions (N x 4, any length but zero) as rows in `mode`: quaternions
// normalised, axis-angle, or Euler angles each closest to the previous row
// (the first to `previous` when given; see [D]). Throws InvalidArgument
// naming the field on a wrong width, a zero or non-finite quaternion.
RowMatrix quaternions_to_rotations(const RowMatrix& quats, const std::string& mode,
                                   const Vec3* previous = nullptr);

}  // namespace midimotion::core
