// Arm inverse kinematics and hand orientation (SPEC 5 step 9, thesis 4.3
// and A.2), producing the local rotations a rig's pose bones need.
//
// Conventions (those of Blender, so the add-on only moves arrays):
// - Matrices are 4x4 rigid transforms in ARMATURE space. A bone's rest
//   matrix is Blender's bone.matrix_local: translation = head, local Y axis
//   along head -> tail.
// - A pose bone's matrix is M = M_parent * (R_parent^-1 * R_bone) * L, where
//   R are rest matrices and L the pose bone's local transform (rotation only
//   here). The chain is upper arm -> forearm -> hand (Blender's "Connected"
//   is not required; offsets between a bone's tail and its child's head are
//   kept rigid). The upper arm's parent (clavicle, shoulder, chest) is given
//   by its rest matrix and, when it is animated, its pose matrix per frame.
// - Bones in between [D]: the forearm need not be the upper arm's child, nor
//   the hand the forearm's (Rigify puts MCH helpers between its FK
//   controls, twist bones between its DEF bones). The IK solves in armature
//   space; each mapped bone B under its mapped ancestor A is then placed by
//   its chain transform C_B, M_B = M_A * C_B * L_B, where
//   C_B = M_A^-1 * M_P * R_P^-1 * R_B with P the bone's real parent and M
//   the pose of A and P when the rig was read (chain_offset). The bones in
//   between are held as they were then (at rest, for a rig at rest); with
//   P = A at rest C_B = R_A^-1 * R_B, the direct child. Bones in between
//   that are moved by constraints depending on other bones are not followed;
//   the add-on checks the evaluated result.
// - Quaternions are (w, x, y, z). Euler angles are stored by axis (x, y, z)
//   like Blender's rotation_euler; the order names the axis applied first:
//   "XYZ" means R = Rz * Ry * Rx (core/rotation.h).
// - The body frame (SPEC 1.2) is x to the performer's left, y up, z forward.
//   ArmRig::body gives its axes in armature space (columns). For a Blender
//   character facing -Y with Z up that is x = +X, y = +Z, z = -Y.
//
// The solution per frame (thesis 4.3): S = shoulder (the upper arm's head,
// moved by the parent's pose), target T for the wrist (the hand bone's head).
//  - Reach: d = |T - S| is clamped into [|L1 - L2| + m (L1 + L2),
//    (L1 + L2)(1 - m)], m = reach_margin; targets outside are counted.
//  - Hand: the palm normal is aligned with w = T - S (phi_x of the thesis;
//    the minimal swing from the default hand, palm forward and fingers up,
//    which is a rotation about the hand's x when w lies in the y-z plane),
//    then the hand rolls about that normal by phi_z = C v_x, v_x the hand's
//    body-frame x velocity (central differences of the targets).
//  - Arm plane: the plane through S and T containing the palm-to-fingertip
//    line; of the two elbows in it, the lower one (body y). When the fingers
//    are almost horizontal (|f . up| < 0.1) the side of the previous frame
//    is kept so the elbow does not flip back and forth [D].
//  - Twist: each arm bone is rotated so that the elbow hinge axis (the rest
//    plane normal (E - S) x (W - E), or for a straight rest arm
//    upper_arm_direction x forward) maps onto the solved plane normal: the
//    elbow is a pure hinge and the forearm's twist goes to the wrist [D].
#pragma once

#include <array>
#include <string>
#include <vector>

#include "midimotion/core/rotation.h"
#include "midimotion/core/types.h"

namespace midimotion::generate {

// Euler orders and conversions live in core (core/rotation.h); the IK's
// callers name them here too.
using core::EulerOrder;
using core::euler_order_from_name;
using core::euler_order_name;
using core::euler_to_matrix;
using core::matrix_to_euler;

// The body frame of a rig in armature space: armature = origin + rotation * body.
struct BodyFrame {
  core::Vec3 origin = core::Vec3::Zero();     // midpoint of the shoulders
  core::Mat3 rotation = core::Mat3::Identity();  // columns: body x (left), y (up), z (forward)
};
// x from the right to the left shoulder, y = `up` made perpendicular to x,
// z = x cross y; origin the shoulders' midpoint. Throws when degenerate.
BodyFrame body_frame_from_shoulders(const core::Vec3& left_shoulder,
                                    const core::Vec3& right_shoulder,
                                    const core::Vec3& up);
// The default orientation of a Blender character facing -Y, Z up.
core::Mat3 blender_body_rotation();
core::Positions body_to_armature(const core::Positions& body, const BodyFrame& frame);
core::Positions armature_to_body(const core::Positions& armature, const BodyFrame& frame);

// One arm of a rig at rest, armature space.
struct ArmRig {
  core::Mat4 upper_arm = core::Mat4::Identity();  // rest matrices (bone.matrix_local)
  core::Mat4 forearm = core::Mat4::Identity();
  core::Mat4 hand = core::Mat4::Identity();
  core::Mat4 parent = core::Mat4::Identity();  // rest of the upper arm's parent; identity if none
  core::Mat3 body = blender_body_rotation();   // body axes in armature space (columns x, y, z)
  core::Vec3 finger_axis = core::Vec3(0, 1, 0);  // hand-local wrist -> fingertips (bone Y)
  // Hand-local direction the palm faces; zero = body down made perpendicular
  // to the finger axis at rest (palms face down in a T- or A-pose).
  core::Vec3 palm_normal = core::Vec3::Zero();
  // Elbow hinge axis in armature space at rest; zero = derived (see above).
  core::Vec3 hinge = core::Vec3::Zero();
  // Chain transforms C of the forearm under the upper arm and of the hand
  // under the forearm (see "Bones in between"); all zero = the direct child
  // at rest (R_upper^-1 * R_forearm, R_forearm^-1 * R_hand). Rigid.
  core::Mat4 forearm_chain = core::Mat4::Zero();
  core::Mat4 hand_chain = core::Mat4::Zero();

  void validate() const;  // throws InvalidArgument naming the field
};

// C_B = ancestor_pose^-1 * parent_pose * parent_rest^-1 * bone_rest: where
// bone B sits in its mapped ancestor's pose frame when its own local
// transform is the identity, through its real parent P (armature-space 4x4
// matrices, rigid). Throws InvalidArgument naming a non-rigid matrix.
core::Mat4 chain_offset(const core::Mat4& ancestor_pose, const core::Mat4& parent_rest,
                        const core::Mat4& parent_pose, const core::Mat4& bone_rest);

struct ArmSolveOptions {
  double fps = 60.0;                 // frame rate of the targets (for v_x); > 0
  double wrist_exaggeration = 0.05;  // C in phi_z = C v_x, rad per (m/s)
  double reach_margin = 1e-3;        // [0, 0.1]
  // Euler order of the upper arm, forearm and hand outputs.
  std::array<EulerOrder, 3> euler = {EulerOrder::kXYZ, EulerOrder::kXYZ, EulerOrder::kXYZ};
  bool pose_matrices = true;  // fill ArmSolution::pose (frames x 16 per bone)
  // Frame 0's elbow side (-1 or +1, ArmSolution::elbow_side) as an earlier
  // solve of that frame found it, taken as it is; 0 = chosen from frame 0's
  // fingers. Lets a solve that goes on from an earlier one (live mode, frame
  // by frame) keep the side's hysteresis.
  double first_elbow_side = 0.0;
};

enum ArmBone : int { kUpperArm = 0, kForearm = 1, kHand = 2 };

struct ArmSolution {
  // Per bone (ArmBone): local rotations L per frame.
  std::array<core::RowMatrix, 3> quaternion;  // frames x 4 (w, x, y, z), sign-continuous
  std::array<core::RowMatrix, 3> euler;       // frames x 3 (x, y, z), continuous
  std::array<core::RowMatrix, 3> pose;        // frames x 16: pose matrices, row-major (if asked)
  core::Positions shoulder, elbow, wrist;     // solved joint positions, armature space
  core::Vector roll;                          // phi_z per frame, rad
  core::Vector elbow_side;                    // per frame: -1 or +1, the side of the arm plane the elbow takes
  int unreachable = 0;                        // targets clamped to the reachable shell
  double unreachable_fraction = 0.0;          // unreachable / frames, [0, 1]
  double max_target_distance = 0.0;           // largest |T - S| before clamping, armature units
  double max_reach_ratio = 0.0;               // max_target_distance / (L1 + L2)
  double upper_length = 0.0, lower_length = 0.0;  // L1, L2
};

// Solves every frame. `parent_pose` is frames x 16 (row-major 4x4 per row)
// or empty for the parent at rest. Throws InvalidArgument naming the field.
ArmSolution solve_arm(const ArmRig& rig, const core::Positions& targets,
                      const core::RowMatrix& parent_pose, const ArmSolveOptions& options);

// Where the wrist (the hand bone's head) goes, armature space, when the
// upper arm and forearm take local rotations `upper`, `forearm` (frames x 4
// quaternions w x y z, normalised here, for mode "QUATERNION"; frames x 3
// Euler angles for an order "XYZ" ... "ZYX") through Blender's pose formula
// and the arm's chain (ArmRig, parent_pose as solve_arm). Used to measure
// what key reduction does at the hand. Throws InvalidArgument naming the
// field.
core::Positions wrist_positions(const ArmRig& rig, const core::RowMatrix& parent_pose,
                                const core::RowMatrix& upper, const std::string& upper_mode,
                                const core::RowMatrix& forearm, const std::string& forearm_mode);

// How well an evaluated rig follows its solution: `expected` (N x 16,
// row-major 4x4 armature-space pose matrices, e.g. ArmSolution::pose[kHand]
// at the checked frames) against `evaluated` (N x 16: the rig's pose
// matrices after constraints, armature space). A frame is off when the
// bone's head is farther than `tolerance` (armature units) or its rotation
// more than `tolerance_deg` away (the rotation parts are orthonormalised
// first, so a scaled bone compares by its rotation). Checking the rotation
// matters: a connected bone's head stays on its parent's tail whatever a
// constraint does to it. Throws InvalidArgument naming the field on a shape
// mismatch, non-finite values or a negative tolerance.
struct FollowCheck {
  double max_error = 0.0;      // head distance, armature units
  double median_error = 0.0;   // head distance, armature units
  double max_angle_deg = 0.0;  // rotation difference, degrees
  int frames_off = 0;          // frames beyond either tolerance
  int frames = 0;              // frames checked
};
// With `expected_parent` and `evaluated_parent` (N x 16 each, the upper
// arm's parent as the solution assumed it and as the rig has it) both are
// compared in that parent's frame, P^-1 M, so a body the user animates
// under the generated arms (moving the shoulders) does not count as the
// hands not following; empty: armature space.
FollowCheck check_follow(const core::RowMatrix& expected, const core::RowMatrix& evaluated, double tolerance,
                         double tolerance_deg, const core::RowMatrix& expected_parent = {},
                         const core::RowMatrix& evaluated_parent = {});

}  // namespace midimotion::generate
