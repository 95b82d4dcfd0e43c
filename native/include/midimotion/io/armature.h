// What a Blender importer writes for a skeletal clip, computed here so the
// add-on does no maths: the armature's rest bones and each bone's pose per
// frame, as flat arrays for bulk writes.
//
// Spaces. "Armature space" is the skeleton's world space at rest converted by
// the axis matrix A and scaled by `scale`: p_arm = scale * A * p_file. With
// z_up (the default, as Blender's own BVH importer with axis_forward='-Z',
// axis_up='Y') A maps the file's (x, y, z) to (x, -z, y): file Y-up becomes
// Blender Z-up and the file's forward +Z (the way BVH and CMU figures face)
// becomes -Y, Blender's front. Without z_up A is the identity.
//
// Bones. One bone per joint that is not an end site, in skeleton order, each
// parented to its joint's parent. head = the joint's rest origin; tail = head
// + the mean of its children's offsets (an ASF bone's tip; a BVH joint's end
// site or the mean of its children); when that is shorter than 1% of the
// figure, tail = head + 5% of the figure's extent along the parent bone (or
// up). Rest matrix R_b (4x4, armature space) = Blender's bone convention:
// translation = head, Y axis along head->tail, X/Z by the smallest rotation of
// the armature's Y axis onto the bone (roll 0; 180 degrees about Z for bones
// pointing down -Y). Set edit_bone.head/.tail, then edit_bone.matrix = R_b.
//
// Pose. Blender evaluates a pose bone's armature-space matrix as
//     M_b = M_parent * (R_parent^-1 * R_b) * L_b      (M_root = R_root * L_root)
// with L_b = Translation(location) * Rotation(quaternion) in the bone's rest
// frame. For the clip to play back as forward kinematics computes it,
// M_b(f) = D_b(f) * R_b with D_b(f) = G_b(f) * G_b(rest)^-1 (G = joint world
// transform in armature space), so
//     L_b(f) = R_b^-1 * D_parent(f)^-1 * D_b(f) * R_b.
// Quaternions are (w, x, y, z) with signs chosen frame to frame so that
// consecutive ones lie in the same hemisphere (smooth F-curves); locations are
// armature units (0 for joints without position channels, up to rounding).
#pragma once

#include <string>
#include <vector>

#include "midimotion/io/skeleton.h"

namespace midimotion::io {

struct ArmatureRest {
  std::vector<std::string> names;  // bone names (joint names)
  std::vector<int> parents;        // parent bone index or -1
  std::vector<int> joints;         // skeleton joint index of each bone
  core::RowMatrix heads, tails;    // B x 3, armature space
  std::vector<core::Mat4> matrices;  // B rest matrices R_b, armature space
  double scale = 1.0;              // armature units per file unit
  core::Mat3 axes = core::Mat3::Identity();  // A
};

// `scale` <= 0 means skeleton.metres_per_unit (an armature in metres).
ArmatureRest armature_rest(const Skeleton& skeleton, double scale = 0.0, bool z_up = true);

struct PoseTracks {
  Eigen::Index frames = 0;
  int bones = 0;
  std::vector<double> quaternions;  // [(f * bones + b) * 4 + k], (w, x, y, z)
  std::vector<double> locations;    // [(f * bones + b) * 3 + k]
};

// Throws InvalidArgument when `rest` was not made from this clip's skeleton.
PoseTracks pose_tracks(const Clip& clip, const ArmatureRest& rest);

}  // namespace midimotion::io
