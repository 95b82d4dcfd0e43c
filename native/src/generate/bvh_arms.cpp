#include "midimotion/generate/bvh_arms.h"

#include <Eigen/Geometry>
#include <string>

#include "midimotion/core/math.h"


namespace midimotion::generate {

namespace {

constexpr double kDegPerRad = 180.0 / core::kPi;
constexpr int kRootChannels = 6, kJointChannels = 3;

struct ArmJoints {
  core::Vec3 shoulder, elbow, wrist, tip;
};

ArmJoints arm_joints(double arm_length, int side) {
  const double a = arm_length > 0.0 ? arm_length : 0.6;
  const double sx = side == 0 ? 1.0 : -1.0;  // body x is the performer's left
  ArmJoints j;
  j.shoulder = core::Vec3(sx * 0.3 * a, 0, 0);
  j.elbow = j.shoulder + core::Vec3(sx * 0.52 * a, 0, 0);
  j.wrist = j.elbow + core::Vec3(sx * 0.48 * a, 0, 0);
  j.tip = j.wrist + core::Vec3(sx * 0.18 * a, 0, 0);
  return j;
}

core::Mat3 pose_rotation(const core::RowMatrix& pose, Eigen::Index i) {
  core::Mat3 r;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r(a, b) = pose(i, a * 4 + b);
  return r;
}

// Joints parent-first with contiguous channels: Chest, then the left and
// the right arm (UpperArm, Forearm, Hand, Tip each).
io::Skeleton arms_skeleton(const RigAtRest& rig) {
  io::Skeleton sk;
  io::Joint chest;
  chest.name = "Chest";
  chest.channels = {io::Channel::kXpos, io::Channel::kYpos, io::Channel::kZpos,
                    io::Channel::kZrot, io::Channel::kXrot, io::Channel::kYrot};
  sk.joints.push_back(chest);
  for (int side = 0; side < 2; ++side) {
    const core::Vec3 heads[3] = {rig.bones[arm_role(side, 0)].rest.block<3, 1>(0, 3),
                                 rig.bones[arm_role(side, 1)].rest.block<3, 1>(0, 3),
                                 rig.bones[arm_role(side, 2)].rest.block<3, 1>(0, 3)};
    const RigBone& hand = rig.bones[arm_role(side, 2)];
    const core::Vec3 tip = heads[2] + hand.length * hand.rest.block<3, 1>(0, 1);
    const core::Vec3 offsets[4] = {heads[0], heads[1] - heads[0], heads[2] - heads[1], tip - heads[2]};
    const char* names[4] = {"UpperArm", "Forearm", "Hand", "Tip"};
    const int base = static_cast<int>(sk.joints.size());
    for (int b = 0; b < 4; ++b) {
      io::Joint j;
      j.name = std::string(side == 0 ? "Left" : "Right") + names[b];
      j.parent = b == 0 ? 0 : base + b - 1;
      j.offset = offsets[b];
      j.end_site = b == 3;
      if (b < 3) j.channels = {io::Channel::kZrot, io::Channel::kXrot, io::Channel::kYrot};
      j.first_channel = kRootChannels + (b < 3 ? (side * 3 + b) : 6) * kJointChannels;
      sk.joints.push_back(j);
    }
  }
  return sk;
}

// One arm's BVH rotations: with identity rest frames the world rotation of
// a joint is W = G R_rest^-1; locals are W_parent^-1 W, written as
// Zrotation Xrotation Yrotation (R = Rz Rx Ry, Blender's order "YXZ").
void write_arm(io::Clip& clip, const RigAtRest& rig, const ArmSolution& sol, int side) {
  core::Mat3 rests[3];
  for (int b = 0; b < 3; ++b) rests[b] = rig.bones[arm_role(side, b)].rest.topLeftCorner<3, 3>();
  core::Vec3 prev[3];
  for (Eigen::Index i = 0; i < clip.values.rows(); ++i) {
    core::Mat3 w[3];
    for (int b = 0; b < 3; ++b) w[b] = pose_rotation(sol.pose[b], i) * rests[b].transpose();
    const core::Mat3 local[3] = {w[0], w[0].transpose() * w[1], w[1].transpose() * w[2]};
    for (int b = 0; b < 3; ++b) {
      const core::Vec3 e = matrix_to_euler(local[b], EulerOrder::kYXZ, i == 0 ? nullptr : &prev[b]);
      prev[b] = e;
      const int c = kRootChannels + (side * 3 + b) * kJointChannels;
      clip.values(i, c) = e.z() * kDegPerRad;
      clip.values(i, c + 1) = e.x() * kDegPerRad;
      clip.values(i, c + 2) = e.y() * kDegPerRad;
    }
  }
}

}  // namespace

core::Mat4 rest_bone(const core::Vec3& head, const core::Vec3& tail) {
  const core::Vec3 y = (tail - head).normalized();
  const core::Vec3 x = y.cross(core::Vec3::UnitZ()).normalized();
  core::Mat4 m = core::Mat4::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = y;
  m.block<3, 1>(0, 2) = x.cross(y);
  m.block<3, 1>(0, 3) = head;
  return m;
}

RigAtRest bvh_arms_rig(const std::array<double, 2>& arm_length) {
  RigAtRest rig;  // the chest at the origin, at rest, Y up
  for (int side = 0; side < 2; ++side) {
    const ArmJoints j = arm_joints(arm_length[side], side);
    const core::Vec3 heads[4] = {j.shoulder, j.elbow, j.wrist, j.tip};
    for (int b = 0; b < 3; ++b) {
      RigBone& bone = rig.bones[arm_role(side, b)];
      bone.rest = bone.pose = rest_bone(heads[b], heads[b + 1]);
      bone.length = (heads[b + 1] - heads[b]).norm();
      if (b > 0) bone.parent_rest = bone.parent_pose = rig.bones[arm_role(side, b - 1)].rest;
      bone.rotation_mode = "YXZ";
    }
  }
  return rig;
}

io::Clip bvh_arms_clip(const RigAtRest& rig, const std::array<const ArmSolution*, 2>& arms, double fps) {
  io::Clip clip;
  clip.frame_time = 1.0 / fps;
  clip.radians_per_unit = 1.0 / kDegPerRad;
  clip.skeleton = arms_skeleton(rig);
  const Eigen::Index n = arms[0]->pose[0].rows();
  clip.values = core::RowMatrix::Zero(n, kRootChannels + 6 * kJointChannels);
  for (int side = 0; side < 2; ++side) write_arm(clip, rig, *arms[side], side);
  return clip;
}

io::Clip take_arms_clip(const core::Take& take, double wrist_exaggeration, double reach_margin,
                        int* unreachable) {
  const RigAtRest rig = bvh_arms_rig({take.left_arm_length, take.right_arm_length});
  ArmSolveOptions opt;
  opt.fps = take.fps;
  opt.wrist_exaggeration = wrist_exaggeration;
  opt.reach_margin = reach_margin;
  const RigArms arms = rig_arms(rig);
  std::array<ArmSolution, 2> sol;
  *unreachable = 0;
  for (int side = 0; side < 2; ++side) {
    sol[side] = solve_arm(arms.arm[side], side == 0 ? take.left : take.right, core::RowMatrix(), opt);
    *unreachable += sol[side].unreachable;
  }
  return bvh_arms_clip(rig, {&sol[0], &sol[1]}, take.fps);
}

}  // namespace midimotion::generate
