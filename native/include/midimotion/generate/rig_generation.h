// Generation onto a rig in one call (SPEC 5, steps 1-9): a trained model and
// a track's notes in; per variation the hands' motion, both arms solved by
// the IK in the rig's armature space, and every mapped pose bone's local
// rotation in its own rotation mode, with the keys to write (every frame,
// reduced, or sparse Bezier). The music features are extracted once for all
// variations. What the add-on's Generate and the command line's
// `generate --bvh` both call; they only read the rig and write the result.
//
// Spaces: matrices are 4x4 rigid transforms in the rig's ARMATURE space
// (Blender's conventions, see ik.h); positions of the hands' motion are in
// the body frame (SPEC 1.2), metres; lengths are armature units.
//
// Decisions [D]:
// - The body frame of the rig: origin the midpoint of the upper arms' heads
//   as posed when read (clavicles keep the user's pose), x towards the left
//   one, up along the chest bone's Y axis as posed (body_frame_from_shoulders).
// - The rig's arm length per side is its upper arm's plus its forearm's bone
//   length (full extension); the motion is retargeted to it about the body
//   origin, the shoulders' midpoint (model_generation.h, RigPlacement with
//   the shoulders left at zero).
// - A posed parent of an upper arm (a clavicle the user rotated) is held at
//   that pose over the whole generated range.
// - A bone whose real parent is not the mapped bone above it is placed
//   through its chain transform (ik.h, "Bones in between"), from the pose
//   when read.
// - Rotation modes: "QUATERNION" gives quaternions (w x y z); an Euler order
//   ("XYZ" ... "ZYX") continuous Euler angles in that order; any other mode
//   (axis-angle) is refused, naming the bone's role.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "midimotion/core/params.h"
#include "midimotion/core/types.h"
#include "midimotion/generate/ik.h"
#include "midimotion/generate/keys.h"
#include "midimotion/generate/model_generation.h"
#include "midimotion/learn/model.h"
#include "midimotion/music/features.h"

namespace midimotion::generate {

// The mapped bones, in role order.
enum RigRole : int {
  kChest = 0,
  kLeftUpperArm = 1, kLeftForearm = 2, kLeftHand = 3,
  kRightUpperArm = 4, kRightForearm = 5, kRightHand = 6,
};
constexpr int kRigRoles = 7;
// The role of side s (0 left, 1 right) and arm bone b (ArmBone).
constexpr int arm_role(int side, int bone) { return 1 + 3 * side + bone; }
// A role's name: "chest", "left_upper_arm", "left_forearm", "left_hand",
// "right_upper_arm", "right_forearm", "right_hand".
const char* rig_role_name(int role);

// One mapped bone as read from the rig.
struct RigBone {
  std::string name;  // the rig's bone name, for messages (may be empty)
  core::Mat4 rest = core::Mat4::Identity();         // Bone.matrix_local
  core::Mat4 pose = core::Mat4::Identity();         // PoseBone.matrix when read
  core::Mat4 parent_rest = core::Mat4::Identity();  // its real parent's; identity for a root bone
  core::Mat4 parent_pose = core::Mat4::Identity();
  double length = 0.0;                 // head to tail, armature units; > 0 for the arm bones
  bool child_of_mapped_above = true;   // its real parent is the mapped bone before it (forearm, hand)
  std::string rotation_mode = "QUATERNION";
};

struct RigAtRest {
  std::array<RigBone, kRigRoles> bones;
  void validate() const;  // throws InvalidArgument naming the role and field
};

// What generation needs of the rig, derived from RigAtRest (decisions above).
struct RigArms {
  BodyFrame body;
  std::array<ArmRig, 2> arm;             // per side, body axes and chains filled
  std::array<core::Mat4, 2> parent_pose; // per side: the upper arm's parent as held
  std::array<bool, 2> parent_posed = {false, false};  // that parent is not at rest
  std::array<double, 2> arm_length = {0.0, 0.0};      // upper arm + forearm length
};
RigArms rig_arms(const RigAtRest& rig);

// How generation solves side s (0 left, 1 right) of the rig: the IK options
// (params' fps, wrist exaggeration and reach margin; each bone's Euler
// order from its rotation mode; no pose matrices).
ArmSolveOptions arm_solve_options(const RigAtRest& rig, int side, const core::GenerateParams& params);
// The upper arm's parent of side s held as posed over `frames` frames
// (frames x 16), or empty when it is at rest.
core::RowMatrix held_parent_pose(const RigArms& arms, int side, Eigen::Index frames);

// Which keys to write.
enum class KeyChoice : int { kEveryFrame = 0, kReduced = 1, kSparse = 2 };
struct KeyOptions {
  KeyChoice choice = KeyChoice::kEveryFrame;
  double tolerance_deg = 0.5;  // kReduced / kSparse: the largest rotation error; > 0
  double first_frame = 0.0;    // scene frame of generated frame 0 (Bezier handles)
};

// One pose bone's rotation curves and its keys.
struct BoneCurves {
  int role = 0;               // RigRole
  std::string mode;           // its rotation mode
  core::RowMatrix values;     // frames x 4 (quaternion) or x 3 (Euler), every frame
  KeyReduction reduced;       // kReduced: kept frames per channel
  std::vector<BezierHandles> bezier;           // kSparse: per channel
  std::vector<std::vector<Eigen::Index>> key_frames;  // kSparse: key indices per channel
  core::RowMatrix values_rebuilt;  // kSparse: the Bezier curves evaluated at every frame
  double max_error_deg = 0.0;  // of the chosen keys (0 for every frame)
  std::int64_t keys = 0;       // keys written for this bone
};

// One arm's solution: the IK (with pose matrices) and its inputs.
struct SideSolution {
  core::Positions targets;    // wrist targets, armature space
  ArmSolution ik;
  core::RowMatrix parent_pose;  // frames x 16 when the parent is posed, else empty (at rest)
};

struct RigVariation {
  std::uint64_t seed = 0;
  MotionResult motion;                 // body frame, retargeted to the rig's arm lengths
  std::array<SideSolution, 2> sides;
  std::array<BoneCurves, 6> bones;     // roles 1..6 in order
  std::int64_t keys = 0;               // over the six bones
  std::int64_t every_frame_keys = 0;   // what keying every frame would write
  double max_error_deg = 0.0;          // of the chosen keys
  // kSparse: the largest distance (armature units) between the wrist the
  // keyed upper-arm and forearm curves put and the solution's; else 0.
  double hand_error = 0.0;
  std::vector<std::pair<double, double>> phrases;  // the music's phrases (start_s, end_s)
};

struct RigGenerationJob {
  const learn::Model* model = nullptr;
  const core::NoteArrays* notes = nullptr;
  int program = 0;                 // General MIDI program of the track, 0-based
  core::GenerateParams params;     // variation k uses seed params.seed + k
  int variations = 1;              // [1, kMaxVariations]
  double duration_s = -1.0;        // output length; < 0 covers the notes
  KeyOptions keys;
};
constexpr int kMaxVariations = 1000;

// The variations of a job on one rig, made one at a time (memory holds the
// ones the caller keeps). Construction validates the job and the rig,
// derives the rig's arms and extracts the music features once; it keeps a
// copy of the model, not the notes. Throws core::Error naming the field.
class RigGeneration {
 public:
  RigGeneration(const RigGenerationJob& job, const RigAtRest& rig);
  int size() const { return variations_; }
  RigVariation variation(int k) const;  // 0 <= k < size(); seed params.seed + k
  const RigArms& arms() const { return arms_; }
  const music::Features& features() const { return features_; }

 private:
  learn::Model model_;
  core::GenerateParams params_;
  KeyOptions keys_;
  int variations_ = 1;
  Eigen::Index frames_ = -1;
  RigAtRest rig_;
  RigArms arms_;
  music::Features features_;
};

// Every variation of the job on `rig`.
std::vector<RigVariation> generate_on_rig(const RigGenerationJob& job, const RigAtRest& rig);

// Output frames for duration_s at fps (within the size policy); -1 when
// duration_s < 0 (cover the notes).
Eigen::Index output_frames(double duration_s, double fps);

}  // namespace midimotion::generate
