#include "midimotion/generate/rig_generation.h"

#include <algorithm>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/music/features.h"

namespace midimotion::generate {

namespace {

constexpr const char* kRoleNames[kRigRoles] = {"chest",          "left_upper_arm", "left_forearm", "left_hand",
                                               "right_upper_arm", "right_forearm", "right_hand"};


std::string bone_label(const RigBone& bone, int role) {
  return bone.name.empty() ? std::string(kRoleNames[role]) : "bone '" + bone.name + "'";
}

core::RowMatrix repeated(const core::Mat4& m, Eigen::Index frames) {
  core::RowMatrix out(frames, 16);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.col(r * 4 + c).setConstant(m(r, c));
  return out;
}

ArmRig arm_rig(const RigAtRest& rig, int side, const core::Mat3& body) {
  const RigBone& upper = rig.bones[arm_role(side, kUpperArm)];
  const RigBone& fore = rig.bones[arm_role(side, kForearm)];
  const RigBone& hand = rig.bones[arm_role(side, kHand)];
  ArmRig arm;
  arm.upper_arm = upper.rest;
  arm.forearm = fore.rest;
  arm.hand = hand.rest;
  arm.parent = upper.parent_rest;
  arm.body = body;
  // Bones in between: the chain through the real parent, as posed when read.
  if (!fore.child_of_mapped_above)
    arm.forearm_chain = chain_offset(upper.pose, fore.parent_rest, fore.parent_pose, fore.rest);
  if (!hand.child_of_mapped_above)
    arm.hand_chain = chain_offset(fore.pose, hand.parent_rest, hand.parent_pose, hand.rest);
  return arm;
}

bool is_posed(const core::Mat4& pose, const core::Mat4& rest) {
  return !((pose - rest).cwiseAbs().array() <= 1e-9 + 1e-5 * rest.cwiseAbs().array()).all();
}

SideSolution solve_side(const RigArms& arms, int side, const core::Positions& motion, const RigAtRest& rig,
                        const core::GenerateParams& params) {
  SideSolution s;
  s.targets = body_to_armature(motion, arms.body);
  s.parent_pose = held_parent_pose(arms, side, s.targets.rows());
  ArmSolveOptions opt = arm_solve_options(rig, side, params);
  opt.pose_matrices = true;
  s.ik = solve_arm(arms.arm[side], s.targets, s.parent_pose, opt);
  return s;
}

// The chosen keys of one bone's curves.
void choose_keys(BoneCurves& bone, const KeyOptions& keys, const std::vector<double>& control_times_s,
                 double fps) {
  const auto n = bone.values.rows();
  bone.keys = bone.values.size();
  if (keys.choice == KeyChoice::kReduced) {
    bone.reduced = reduce_keys(bone.values, bone.mode, keys.tolerance_deg);
    bone.keys = static_cast<std::int64_t>(bone.reduced.total_keys);
    bone.max_error_deg = bone.reduced.max_error_deg;
  } else if (keys.choice == KeyChoice::kSparse) {
    const SparseKeys fit =
        fit_sparse_keys(bone.values, bone.mode, keys.tolerance_deg, structure_frames(control_times_s, fps, n));
    for (const auto& c : fit.curves) {
      bone.bezier.push_back(bezier_handles(c, keys.first_frame));
      bone.key_frames.push_back(c.frames);
    }
    bone.keys = static_cast<std::int64_t>(fit.total_keys);
    bone.max_error_deg = fit.max_error_deg;
    bone.values_rebuilt = fit.rebuilt;
  }
}

BoneCurves bone_curves(const RigAtRest& rig, const SideSolution& s, int side, int b) {
  BoneCurves bone;
  bone.role = arm_role(side, b);
  bone.mode = rig.bones[bone.role].rotation_mode;
  bone.values = bone.mode == "QUATERNION" ? s.ik.quaternion[b] : s.ik.euler[b];
  return bone;
}

// Largest wrist distance between the rebuilt sparse curves and the solution.
double sparse_hand_error(const RigArms& arms, const RigVariation& v, int side) {
  const BoneCurves& upper = v.bones[3 * side + kUpperArm];
  const BoneCurves& fore = v.bones[3 * side + kForearm];
  const SideSolution& s = v.sides[side];
  const core::Positions w = wrist_positions(arms.arm[side], s.parent_pose, upper.values_rebuilt, upper.mode,
                                            fore.values_rebuilt, fore.mode);
  return w.rows() ? (w - s.ik.wrist).rowwise().norm().maxCoeff() : 0.0;
}

}  // namespace

const char* rig_role_name(int role) {
  if (role < 0 || role >= kRigRoles) core::throw_invalid_argument("role", "must be 0..6, not " + std::to_string(role));
  return kRoleNames[role];
}

ArmSolveOptions arm_solve_options(const RigAtRest& rig, int side, const core::GenerateParams& params) {
  ArmSolveOptions opt;
  opt.fps = params.fps;
  opt.wrist_exaggeration = params.wrist_exaggeration;
  opt.reach_margin = params.reach_margin;
  opt.pose_matrices = false;
  for (int b = 0; b < 3; ++b) {
    const std::string& mode = rig.bones[arm_role(side, b)].rotation_mode;
    opt.euler[b] = core::is_euler_order(mode) ? euler_order_from_name(mode) : EulerOrder::kXYZ;
  }
  return opt;
}

core::RowMatrix held_parent_pose(const RigArms& arms, int side, Eigen::Index frames) {
  return arms.parent_posed[side] ? repeated(arms.parent_pose[side], frames) : core::RowMatrix();
}

void RigAtRest::validate() const {
  for (int role = 0; role < kRigRoles; ++role) {
    const RigBone& b = bones[role];
    const std::string label = bone_label(b, role), field = kRoleNames[role];
    for (const core::Mat4* m : {&b.rest, &b.pose, &b.parent_rest, &b.parent_pose})
      if (!m->allFinite()) core::throw_invalid_argument(field + ".matrix", label + " has a non-finite matrix");
    if (role == kChest) continue;
    if (!(std::isfinite(b.length) && b.length > 0.0))
      core::throw_invalid_argument(field + ".length", label + " has no length (" + std::to_string(b.length) + ")");
    if (b.rotation_mode != "QUATERNION" && !core::is_euler_order(b.rotation_mode))
      core::throw_invalid_argument(field + ".rotation_mode", label + " uses rotation mode " + b.rotation_mode +
                                                                 "; use quaternion or an Euler order");
  }
}

RigArms rig_arms(const RigAtRest& rig) {
  rig.validate();
  RigArms out;
  // Shoulders where the (possibly posed) clavicles put them; up along the chest bone.
  const core::Vec3 left = rig.bones[kLeftUpperArm].pose.block<3, 1>(0, 3);
  const core::Vec3 right = rig.bones[kRightUpperArm].pose.block<3, 1>(0, 3);
  const core::Vec3 up = rig.bones[kChest].pose.block<3, 1>(0, 1);
  out.body = body_frame_from_shoulders(left, right, up);
  for (int side = 0; side < 2; ++side) {
    const RigBone& upper = rig.bones[arm_role(side, kUpperArm)];
    out.arm[side] = arm_rig(rig, side, out.body.rotation);
    out.parent_pose[side] = upper.parent_pose;
    out.parent_posed[side] = is_posed(upper.parent_pose, upper.parent_rest);
    out.arm_length[side] = upper.length + rig.bones[arm_role(side, kForearm)].length;
  }
  return out;
}

Eigen::Index output_frames(double duration_s, double fps) {
  if (duration_s < 0.0) return -1;
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  where.field = "duration_s";
  core::check_duration(duration_s, core::ErrorKind::kInvalidArgument, where);
  return static_cast<Eigen::Index>(std::llround(duration_s * fps));
}

RigGeneration::RigGeneration(const RigGenerationJob& job, const RigAtRest& rig) {
  if (job.model == nullptr || job.notes == nullptr) core::throw_invalid_argument("job", "generation needs a model and notes");
  if (job.variations < 1 || job.variations > kMaxVariations)
    core::throw_invalid_argument("variations", "variations must be 1.." + std::to_string(kMaxVariations) + ", not " +
                              std::to_string(job.variations));
  if (job.keys.choice != KeyChoice::kEveryFrame && !(job.keys.tolerance_deg > 0.0))
    core::throw_invalid_argument("tolerance_deg", "the key tolerance must be above 0 degrees");
  if (!std::isfinite(job.keys.first_frame)) core::throw_invalid_argument("first_frame", "the first frame must be finite");
  job.params.validate();
  model_ = *job.model;
  params_ = job.params;
  keys_ = job.keys;
  variations_ = job.variations;
  rig_ = rig;
  arms_ = rig_arms(rig);
  frames_ = generated_frames(*job.notes, job.params.fps, output_frames(job.duration_s, job.params.fps));
  features_ = music::extract_features(*job.notes, job.program, model_.music, params_.fps, frames_);
}

RigVariation RigGeneration::variation(int k) const {
  if (k < 0 || k >= variations_)
    core::throw_invalid_argument("variation", "variation " + std::to_string(k) + " of " + std::to_string(variations_));
  RigVariation v;
  core::GenerateParams params = params_;
  params.seed = params_.seed + static_cast<std::uint64_t>(k);
  v.seed = params.seed;
  RigPlacement placement;
  placement.arm_length = arms_.arm_length;
  v.motion = generate_motion(model_, features_, params, placement, frames_);
  v.phrases = features_.phrases;
  for (int side = 0; side < 2; ++side) {
    v.sides[side] = solve_side(arms_, side, side == 0 ? v.motion.take.left : v.motion.take.right, rig_, params);
    for (int b = 0; b < 3; ++b) {
      BoneCurves& bone = v.bones[3 * side + b];
      bone = bone_curves(rig_, v.sides[side], side, b);
      choose_keys(bone, keys_, v.motion.hands[side].control_times_s, params.fps);
      v.keys += bone.keys;
      v.every_frame_keys += bone.values.size();
      v.max_error_deg = std::max(v.max_error_deg, bone.max_error_deg);
    }
  }
  if (keys_.choice == KeyChoice::kSparse)
    for (int side = 0; side < 2; ++side) v.hand_error = std::max(v.hand_error, sparse_hand_error(arms_, v, side));
  return v;
}

std::vector<RigVariation> generate_on_rig(const RigGenerationJob& job, const RigAtRest& rig) {
  const RigGeneration generation(job, rig);
  std::vector<RigVariation> out;
  out.reserve(static_cast<std::size_t>(generation.size()));
  for (int k = 0; k < generation.size(); ++k) out.push_back(generation.variation(k));
  return out;
}

}  // namespace midimotion::generate
