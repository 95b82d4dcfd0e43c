// Takes from skeletons: which joints are the arms, and each hand's path in
// the performer's body frame (SPEC 1.2).
//
// The body frame, precisely. Let S_L, S_R be the shoulder positions (the
// origins/heads of the left and right upper-arm joints), W_L, W_R the wrists
// (heads of the hand joints) and C(f) the chest joint's world orientation in
// frame f (rotation part only; scale is removed by polar decomposition).
//   - origin O(f) = (S_L(f) + S_R(f)) / 2;
//   - the axes are fixed in the chest: B(f) = C(f) * Q, with Q a constant
//     rotation found once per take:
//       with a rest pose (skeletons): x0 = S_L - S_R at rest, y0 = the file's
//       up axis made orthogonal to x0, z0 = x0 x y0, all normalised, and
//       Q = C_rest^T [x0 y0 z0];
//       without one (tracks from a Blender armature without rest data): x0 is
//       the mean over frames of C(f)^T (S_L - S_R), y0 the mean of C(f)^T up,
//       made orthogonal to x0, z0 = x0 x y0 — the same axes expressed in the
//       chest's own frame, averaged;
//   - hand position h(f) = B(f)^T (W(f) - O(f)) * metres_per_unit.
// So x points from the right shoulder to the left (the performer's left), y up,
// z = x cross y forward (right-handed), metres. A rigid move of the whole body
// (walking, turning) changes C, S and W together and leaves h unchanged;
// bending or twisting the chest does count as moving the hands, shrugging
// moves the origin.
// Arm length = |elbow - shoulder| + |wrist - elbow| at rest (the straight
// arm's reach); without a rest pose, the median of that over frames, and
// without elbows the 99th percentile of |wrist - shoulder|.
// Resampling to the requested fps is linear interpolation in time, which
// keeps every peak at its time (no filter, no phase shift): output frame k
// is at k / fps from the first source frame, up to the last source frame.
#pragma once

#include <string>
#include <vector>

#include "midimotion/core/types.h"
#include "midimotion/io/skeleton.h"

namespace midimotion::io {

// The joints a take is made from; each names the joint whose HEAD (origin,
// ASF bone start) lies at the shoulder, elbow and wrist respectively; chest is
// the joint whose orientation defines the body frame.
struct ArmJoints {
  std::string convention;  // "cmu_asf", "mixamo", "rigify"... or "custom"
  std::string left_upper_arm, left_forearm, left_hand;
  std::string right_upper_arm, right_forearm, right_hand;
  std::string chest;
};

// Names of the conventions detect_arm_joints knows, in the order tried.
std::vector<std::string> arm_conventions();

// Finds the arm joints among `names` for the known conventions: CMU ASF
// (lhumerus, lradius, lwrist; thorax), CMU BVH conversions (hip/abdomen/chest
// with lShldr/lForeArm/lHand; LeftShoulder/LeftElbow/LeftWrist with
// Chest2; LeftArm/LeftForeArm/LeftHand with Spine1), Biovision
// (LeftUpArm/LeftLowArm/LeftHand), Mixamo (mixamorig:LeftArm...; any
// "namespace:" prefix is ignored), a generated Rigify rig (its FK controls
// upper_arm_fk.L, forearm_fk.L, hand_fk.L; ORG-spine.003; convention
// "rigify_fk", tried before the meta-rig's), Rigify's meta-rig (upper_arm.L,
// forearm.L, hand.L, spine.003, with ORG-/DEF- variants: "rigify"), Auto-Rig Pro (arm_stretch.l,
// forearm_stretch.l, hand.l, or c_arm_fk.l...), MakeHuman (upperarm01.L,
// lowerarm01.L, wrist.L, spine01) and its game skeleton (upperarm_l,
// lowerarm_l, hand_l, spine_03), VRM humanoid (leftUpperArm, leftLowerArm,
// leftHand, upperChest/chest) and VRoid (J_Bip_L_UpperArm...). Names compare
// case-insensitively; the result holds them as given.
// Throws InvalidData listing the names found when no convention matches.
ArmJoints detect_arm_joints(const std::vector<std::string>& names);

// The IK/FK switch of an arm whose upper arm is `upper_arm`, when the rig's
// convention has one among `names`: the pose bone holding the custom
// property, the property's name and its value for FK. A generated Rigify
// rig: upper_arm_fk.L -> upper_arm_parent.L ["IK_FK"], 1 = FK. `bone` is
// empty when there is none.
struct FkSwitch {
  std::string bone, property;
  double fk_value = 1.0;
};
FkSwitch arm_fk_switch(const std::vector<std::string>& names, const std::string& upper_arm);

// The bones whose evaluated motion a take is read from, for a mapping made
// to be keyed: a generated Rigify rig's FK controls (upper_arm_fk.L, ...)
// move only in FK, while its ORG bones (ORG-upper_arm.L, ...) follow the arm
// in IK and FK alike, so each FK control is replaced by its ORG bone when
// that is among `names`; every other joint is kept.
ArmJoints arm_followers(const std::vector<std::string>& names, const ArmJoints& joints);

// Detection with overrides: every non-empty field of `given` is used as is
// (and must be among `names`); the others are detected. All seven given:
// convention "custom", no detection.
ArmJoints resolve_arm_joints(const std::vector<std::string>& names, const ArmJoints& given);

// World tracks of the joints a take is made from, in any units and axes.
struct WorldTracks {
  double fps = 0.0;  // frames per second of the tracks
  core::Positions left_shoulder, right_shoulder, left_wrist, right_wrist;  // N x 3
  core::Positions left_elbow, right_elbow;  // N x 3, or 0 rows when unknown
  std::vector<core::Mat3> chest;            // N world orientations (scale allowed)
  core::Vec3 up = core::Vec3::UnitY();      // world up axis of the tracks
  double metres_per_unit = 1.0;
  bool has_rest = false;                    // rest data below is valid
  core::Mat3 chest_rest = core::Mat3::Identity();
  core::Vec3 left_shoulder_rest = core::Vec3::Zero(), right_shoulder_rest = core::Vec3::Zero();
  double left_arm_length = 0.0, right_arm_length = 0.0;  // metres; 0 = compute
};

// The take of these tracks resampled to `fps` (see the body frame above).
// Throws InvalidArgument/InvalidData naming the field on inconsistent sizes,
// non-finite values or coincident shoulders.
core::Take take_from_world_tracks(const WorldTracks& tracks, double fps, const std::string& source = {});

// The take of a skeletal clip: world positions by forward kinematics, the
// rest pose for the body axes and arm lengths, metres by the skeleton's
// metres_per_unit. `joints` fields left empty are detected.
core::Take extract_take(const Clip& clip, const ArmJoints& joints, double fps = 60.0);

// Linear resampling of N x 3 tracks from fps_in to fps_out (see above).
core::Positions resample_linear(const core::Positions& x, double fps_in, double fps_out);

}  // namespace midimotion::io
