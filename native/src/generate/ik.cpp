#include "midimotion/generate/ik.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"

namespace midimotion::generate {

namespace {

// Rotation with columns (a, b', a x b'), b' = b made perpendicular to a.
core::Mat3 frame_of(const core::Vec3& a, const core::Vec3& b) {
  const core::Vec3 x = a.normalized();
  const core::Vec3 y = (b - b.dot(x) * x).normalized();
  core::Mat3 m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = x.cross(y);
  return m;
}

core::Mat3 rot(const core::Mat4& m) { return m.topLeftCorner<3, 3>(); }
// A rotation within rounding of an (almost) orthonormal matrix, exactly
// orthonormal to rounding. Rest and pose matrices are accepted when rigid to
// 1e-5 (Blender stores them in single precision); products of such matrices
// are not rotations, and their quaternion and Euler angles would then differ.
core::Mat3 rotation_of(const core::Mat3& m) { return Eigen::Quaterniond(m).normalized().toRotationMatrix(); }
core::Vec3 pos(const core::Mat4& m) { return m.topRightCorner<3, 1>(); }

bool is_rigid(const core::Mat4& m) {
  if (!m.allFinite()) return false;
  const core::Mat3 r = rot(m);
  if ((r.transpose() * r - core::Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-5) return false;
  if (r.determinant() < 0.0) return false;
  return std::abs(m(3, 0)) + std::abs(m(3, 1)) + std::abs(m(3, 2)) + std::abs(m(3, 3) - 1.0) < 1e-9;
}

// Rotation taking unit vector a to unit vector b by the shortest arc; for
// opposite vectors a half turn about `fallback_axis`.
core::Mat3 swing(const core::Vec3& a, const core::Vec3& b, const core::Vec3& fallback_axis) {
  const core::Vec3 axis = a.cross(b);
  const double sn = axis.norm();
  const double cs = a.dot(b);
  if (sn < 1e-12) {
    if (cs > 0.0) return core::Mat3::Identity();
    return Eigen::AngleAxisd(core::kPi, fallback_axis.normalized()).toRotationMatrix();
  }
  return Eigen::AngleAxisd(std::atan2(sn, cs), axis / sn).toRotationMatrix();
}

// swing(a, b, fallback_axis) * v without building the matrix (Rodrigues
// with k = a x b: R v = c v + k x v + (k . v) k / (1 + c)).
core::Vec3 swing_apply(const core::Vec3& a, const core::Vec3& b, const core::Vec3& fallback_axis,
                       const core::Vec3& v) {
  const core::Vec3 k = a.cross(b);
  const double c = a.dot(b);
  if (k.norm() < 1e-12 || c < -1.0 + 1e-9) return swing(a, b, fallback_axis) * v;
  return c * v + k.cross(v) + (k.dot(v) / (1.0 + c)) * k;
}

void store_pose(core::RowMatrix& out, Eigen::Index row, const core::Mat3& r, const core::Vec3& p) {
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) out(row, a * 4 + b) = r(a, b);
    out(row, a * 4 + 3) = p[a];
  }
  out(row, 12) = 0.0;
  out(row, 13) = 0.0;
  out(row, 14) = 0.0;
  out(row, 15) = 1.0;
}

}  // namespace

core::Mat3 blender_body_rotation() {
  core::Mat3 r;
  r.col(0) = core::Vec3(1, 0, 0);   // left = +X
  r.col(1) = core::Vec3(0, 0, 1);   // up = +Z
  r.col(2) = core::Vec3(0, -1, 0);  // forward = -Y
  return r;
}

BodyFrame body_frame_from_shoulders(const core::Vec3& left, const core::Vec3& right,
                                    const core::Vec3& up) {
  const core::Vec3 x = left - right;
  if (!(x.norm() > 1e-9) || !x.allFinite())
    core::throw_invalid_argument("left_shoulder", "the shoulders must be apart");
  const core::Vec3 xn = x.normalized();
  const core::Vec3 y = up - up.dot(xn) * xn;
  if (!(y.norm() > 1e-9) || !y.allFinite())
    core::throw_invalid_argument("up", "must not be parallel to the shoulder line");
  BodyFrame f;
  f.origin = 0.5 * (left + right);
  f.rotation.col(0) = xn;
  f.rotation.col(1) = y.normalized();
  f.rotation.col(2) = xn.cross(f.rotation.col(1));
  return f;
}

core::Positions body_to_armature(const core::Positions& body, const BodyFrame& f) {
  core::Positions out(body.rows(), 3);
  out = (body * f.rotation.transpose()).rowwise() + f.origin.transpose();
  return out;
}

core::Positions armature_to_body(const core::Positions& arm, const BodyFrame& f) {
  core::Positions out(arm.rows(), 3);
  out = (arm.rowwise() - f.origin.transpose()) * f.rotation;
  return out;
}

namespace {

core::Mat4 rigid_inverse(const core::Mat4& m) {
  core::Mat4 out = core::Mat4::Identity();
  out.topLeftCorner<3, 3>() = rot(m).transpose();
  out.topRightCorner<3, 1>() = -(rot(m).transpose() * pos(m));
  return out;
}

core::Mat4 orthonormalised(const core::Mat4& m) {
  core::Mat4 out = m;
  out.topLeftCorner<3, 3>() = rotation_of(rot(m));
  return out;
}

bool chain_given(const core::Mat4& c) { return c.cwiseAbs().maxCoeff() > 0.0; }

}  // namespace

core::Mat4 chain_offset(const core::Mat4& ancestor_pose, const core::Mat4& parent_rest,
                        const core::Mat4& parent_pose, const core::Mat4& bone_rest) {
  const std::pair<const char*, const core::Mat4*> mats[] = {{"ancestor_pose", &ancestor_pose},
                                                            {"parent_rest", &parent_rest},
                                                            {"parent_pose", &parent_pose},
                                                            {"bone_rest", &bone_rest}};
  for (const auto& [name, m] : mats)
    if (!is_rigid(*m))
      core::throw_invalid_argument(name, "must be a rigid 4x4 transform (rotation and translation, no scale)");
  return orthonormalised(rigid_inverse(ancestor_pose) * parent_pose * rigid_inverse(parent_rest) * bone_rest);
}

void ArmRig::validate() const {
  const std::pair<const char*, const core::Mat4*> mats[] = {
      {"upper_arm", &upper_arm}, {"forearm", &forearm}, {"hand", &hand}, {"parent", &parent}};
  for (const auto& [name, m] : mats)
    if (!is_rigid(*m))
      core::throw_invalid_argument(name, "must be a rigid 4x4 transform (rotation and translation, no scale)");
  if (chain_given(forearm_chain) && !is_rigid(forearm_chain))
    core::throw_invalid_argument("forearm_chain", "must be all zero or a rigid 4x4 transform");
  if (chain_given(hand_chain) && !is_rigid(hand_chain))
    core::throw_invalid_argument("hand_chain", "must be all zero or a rigid 4x4 transform");
  if ((body.transpose() * body - core::Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-5 ||
      body.determinant() < 0.0)
    core::throw_invalid_argument("body", "must be a rotation (columns: body x, y, z in armature space)");
  const double l1 = chain_given(forearm_chain) ? pos(forearm_chain).norm() : (pos(forearm) - pos(upper_arm)).norm();
  const double l2 = chain_given(hand_chain) ? pos(hand_chain).norm() : (pos(hand) - pos(forearm)).norm();
  if (!(l1 > 1e-9)) core::throw_invalid_argument("forearm", "the elbow (forearm head) must be away from the shoulder");
  if (!(l2 > 1e-9)) core::throw_invalid_argument("hand", "the wrist (hand head) must be away from the elbow");
  if (!(finger_axis.norm() > 1e-9) || !finger_axis.allFinite())
    core::throw_invalid_argument("finger_axis", "must be a non-zero vector");
  if (!palm_normal.allFinite()) core::throw_invalid_argument("palm_normal", "must be finite");
  if (palm_normal.norm() > 0.0 && palm_normal.normalized().cross(finger_axis.normalized()).norm() < 1e-3)
    core::throw_invalid_argument("palm_normal", "must not be parallel to finger_axis");
  if (!hinge.allFinite()) core::throw_invalid_argument("hinge", "must be finite");
}

namespace {

void check_solve_inputs(const core::Positions& targets, const core::RowMatrix& parent_pose,
                        const ArmSolveOptions& opt) {
  if (!(opt.fps > 0.0) || !std::isfinite(opt.fps)) core::throw_invalid_argument("fps", "must be > 0");
  if (!std::isfinite(opt.wrist_exaggeration)) core::throw_invalid_argument("wrist_exaggeration", "must be finite");
  if (!(opt.reach_margin >= 0.0 && opt.reach_margin <= 0.1))
    core::throw_invalid_argument("reach_margin", "must be in [0, 0.1]");
  if (!targets.allFinite()) core::throw_invalid_argument("targets", "must be finite");
  const Eigen::Index n = targets.rows();
  if (parent_pose.size() != 0 && (parent_pose.rows() != n || parent_pose.cols() != 16))
    core::throw_invalid_argument("parent_pose", "must be empty or frames x 16 (one 4x4 matrix per frame)");
  if (opt.first_elbow_side != 0.0 && opt.first_elbow_side != 1.0 && opt.first_elbow_side != -1.0)
    core::throw_invalid_argument("first_elbow_side", "must be -1, +1 or 0 (chosen)");
}

// The arm at rest as the solver uses it, derived once per solve.
struct ArmRest {
  core::Vec3 head_u, head_f, head_h;  // upper arm, forearm, hand heads, armature space
  core::Mat3 ru, rf, rh;              // their rest rotations (orthonormalised)
  core::Mat3 rp;                      // rest rotation of the upper arm's parent
  core::Vec3 parent_head;             // rest position of the upper arm's parent
  core::Vec3 left, up, fwd;           // body axes, armature space (unit)
  double l1 = 0.0, l2 = 0.0;          // upper arm and forearm lengths, armature units
  double lo = 0.0, hi = 0.0;          // reachable shell [lo, hi] for |T - S|
  core::Mat3 local_frame[3];          // per ArmBone: rest frame of (bone vector, hinge or palm), transposed
};

// The elbow hinge axis at rest, armature space, not normalised: the rig's,
// else the rest plane normal, else (straight arm) upper arm x forward or up.
core::Vec3 rest_hinge(const core::Vec3& given, const ArmRest& a) {
  core::Vec3 hinge = given;
  if (!(hinge.norm() > 1e-12)) {
    hinge = (a.head_f - a.head_u).cross(a.head_h - a.head_f);
    if (hinge.norm() < 1e-4 * a.l1 * a.l2) {
      const core::Vec3 dir = (a.head_f - a.head_u).normalized();
      hinge = dir.cross(a.fwd);
      if (hinge.norm() < 1e-3) hinge = dir.cross(a.up);
    }
  }
  return hinge;
}

// The hand-local palm normal, unit and perpendicular to `fingers_l`: the
// rig's, else body down (or, fingers pointing down, back) at rest.
core::Vec3 rest_palm(const core::Vec3& given, const core::Vec3& fingers_l, const ArmRest& a) {
  core::Vec3 palm_l = given;
  if (!(palm_l.norm() > 0.0)) {
    const core::Vec3 down_l = a.rh.transpose() * (-a.up);
    palm_l = down_l - down_l.dot(fingers_l) * fingers_l;
    if (palm_l.norm() < 1e-3) {  // fingers pointing down at rest: the palm faces back
      const core::Vec3 back_l = a.rh.transpose() * (-a.fwd);
      palm_l = back_l - back_l.dot(fingers_l) * fingers_l;
    }
  }
  return (palm_l - palm_l.dot(fingers_l) * fingers_l).normalized();
}

ArmRest arm_rest(const ArmRig& rig, double reach_margin) {
  // The forearm and hand as their chains place them under an upper arm at
  // rest: the mapped bones themselves for direct children at rest.
  const core::Mat4 forearm_rest = chain_given(rig.forearm_chain) ? core::Mat4(rig.upper_arm * rig.forearm_chain)
                                                                 : rig.forearm;
  // A direct hand sits under the forearm's own rest (Blender's formula uses
  // the real parent's rest), wherever the forearm's chain puts it.
  const core::Mat4 hand_rest =
      chain_given(rig.hand_chain)      ? core::Mat4(forearm_rest * rig.hand_chain)
      : chain_given(rig.forearm_chain) ? core::Mat4(forearm_rest * rigid_inverse(rig.forearm) * rig.hand)
                                       : rig.hand;
  ArmRest a;
  a.head_u = pos(rig.upper_arm);
  a.head_f = pos(forearm_rest);
  a.head_h = pos(hand_rest);
  a.ru = rotation_of(rot(rig.upper_arm));
  a.rf = rotation_of(rot(forearm_rest));
  a.rh = rotation_of(rot(hand_rest));
  a.rp = rotation_of(rot(rig.parent));
  a.parent_head = pos(rig.parent);
  const core::Mat3 body = rotation_of(rig.body);
  a.left = body.col(0);
  a.up = body.col(1);
  a.fwd = body.col(2);
  a.l1 = (a.head_f - a.head_u).norm();
  a.l2 = (a.head_h - a.head_f).norm();

  // Rest vectors in each bone's local frame.
  const core::Vec3 r1 = a.ru.transpose() * (a.head_f - a.head_u);
  const core::Vec3 r2 = a.rf.transpose() * (a.head_h - a.head_f);
  const core::Vec3 hinge = rest_hinge(rig.hinge, a);
  const core::Vec3 hinge_u = a.ru.transpose() * hinge.normalized();
  const core::Vec3 hinge_f = a.rf.transpose() * hinge.normalized();
  const core::Vec3 fingers_l = rig.finger_axis.normalized();
  const core::Vec3 palm_l = rest_palm(rig.palm_normal, fingers_l, a);

  a.lo = std::abs(a.l1 - a.l2) + reach_margin * (a.l1 + a.l2);
  a.hi = (a.l1 + a.l2) * (1.0 - reach_margin);
  a.local_frame[kUpperArm] = frame_of(r1, hinge_u).transpose();
  a.local_frame[kForearm] = frame_of(r2, hinge_f).transpose();
  a.local_frame[kHand] = frame_of(fingers_l, palm_l).transpose();
  return a;
}

ArmSolution sized_solution(Eigen::Index n, const ArmRest& a, bool pose_matrices) {
  ArmSolution out;
  out.upper_length = a.l1;
  out.lower_length = a.l2;
  for (int b = 0; b < 3; ++b) {
    out.quaternion[b].resize(n, 4);
    out.euler[b].resize(n, 3);
    if (pose_matrices) out.pose[b].resize(n, 16);
  }
  out.shoulder.resize(n, 3);
  out.elbow.resize(n, 3);
  out.wrist.resize(n, 3);
  out.roll.resize(n);
  out.elbow_side.resize(n);
  return out;
}

// The parent's pose at frame i and the shoulder S it carries (rigid).
struct CarriedShoulder {
  core::Mat3 pr;     // parent's pose rotation
  core::Mat3 carry;  // rest -> pose rotation of the parent
  core::Vec3 s;      // shoulder, armature space
};

CarriedShoulder carried_shoulder(const ArmRest& a, const core::RowMatrix& parent_pose, Eigen::Index i) {
  core::Mat3 pr = a.rp;
  core::Vec3 pp = a.parent_head;
  if (parent_pose.size() != 0) {
    core::Mat4 m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = parent_pose(i, r * 4 + c);
    if (!is_rigid(m))
      core::throw_invalid_argument("parent_pose[" + std::to_string(i) + "]", "must be a rigid transform");
    pr = rotation_of(rot(m));
    pp = pos(m);
  }
  const core::Mat3 carry = pr * a.rp.transpose();
  const core::Vec3 s = pp + carry * (a.head_u - a.parent_head);
  return {pr, carry, s};
}

// The wrist W = S + d wn, d = |T - S| clamped into the reachable shell;
// counts the unreachable target and the largest distance into `out`.
struct Reach {
  core::Vec3 wn;     // unit direction S -> T
  double d;          // clamped distance
  core::Vec3 wrist;  // armature space
};

Reach clamp_reach(const ArmRest& a, const CarriedShoulder& sh, const core::Vec3& target, ArmSolution& out) {
  const core::Vec3 w = target - sh.s;
  double d = w.norm();
  out.max_target_distance = std::max(out.max_target_distance, d);
  const core::Vec3 wn = d > 1e-12 ? core::Vec3(w / d) : core::Vec3(sh.carry * (a.head_h - a.head_u).normalized());
  if (d < a.lo - 1e-12 || d > a.hi + 1e-12) ++out.unreachable;
  d = std::clamp(d, a.lo, a.hi);
  return {wn, d, sh.s + d * wn};
}

// phi_z = C v_x, v_x the targets' body-frame x velocity at frame i (central
// differences, one-sided at the ends, zero for a single frame).
double wrist_roll(const core::Positions& targets, Eigen::Index i, const core::Vec3& left, const ArmSolveOptions& opt) {
  const Eigen::Index n = targets.rows();
  const Eigen::Index i0 = i > 0 ? i - 1 : i, i1 = i + 1 < n ? i + 1 : i;
  const double vx = i1 > i0 ? (targets.row(i1) - targets.row(i0)).dot(left.transpose()) * opt.fps /
                                  static_cast<double>(i1 - i0)
                            : 0.0;
  return opt.wrist_exaggeration * vx;
}

// The palm-to-fingertip direction: the default hand (fingers up) swung so
// the palm normal lies along wn, then rolled about wn by phi_z.
core::Vec3 hand_fingers(const ArmRest& a, const core::Vec3& wn, double phi_z) {
  const core::Vec3 f0 = swing_apply(a.fwd, wn, a.up, a.up);
  return (Eigen::AngleAxisd(phi_z, wn) * f0).normalized();
}

struct ArmPlane {
  core::Vec3 elbow;   // armature space
  core::Vec3 normal;  // solved hinge axis (plane normal)
};

// How a frame's elbow side is found: from its fingers, from them unless they
// are almost horizontal (then the previous frame's), or as given.
enum class SideRule { kChoose, kKeepWhenHorizontal, kGiven };

// The elbow in the plane through S and T containing the fingers, on the
// lower side; `side` keeps the previous frame's side when the fingers are
// almost horizontal (first frame: always chosen, unless given).
ArmPlane arm_plane(const ArmRest& a, const core::Vec3& s, const Reach& r, const core::Vec3& fingers,
                   SideRule rule, double& side) {
  const double fu = fingers.dot(a.up);
  if (rule == SideRule::kChoose || (rule == SideRule::kKeepWhenHorizontal && std::abs(fu) >= 0.1))
    side = fu >= 0.0 ? -1.0 : 1.0;
  const double l1 = a.l1, l2 = a.l2, d = r.d;
  const double ca = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0);
  const double sa = std::sqrt(std::max(0.0, 1.0 - ca * ca));
  const core::Vec3 elbow = s + l1 * (ca * r.wn + side * sa * fingers);
  return {elbow, side * fingers.cross(r.wn)};
}

// Twist: each bone's armature-space pose rotation g (its rest hinge or palm
// onto the solved plane normal or wn) and its local rotation L.
void bone_rotations(const ArmRest& a, const core::Mat3& pr, const core::Vec3& s, const ArmPlane& plane,
                    const Reach& r, const core::Vec3& fingers, core::Mat3 (&g)[3], core::Mat3 (&local)[3]) {
  g[kUpperArm] = frame_of(plane.elbow - s, plane.normal) * a.local_frame[kUpperArm];
  g[kForearm] = frame_of(r.wrist - plane.elbow, plane.normal) * a.local_frame[kForearm];
  g[kHand] = frame_of(fingers, r.wn) * a.local_frame[kHand];

  local[kUpperArm] = a.ru.transpose() * a.rp * pr.transpose() * g[kUpperArm];
  local[kForearm] = a.rf.transpose() * a.ru * g[kUpperArm].transpose() * g[kForearm];
  local[kHand] = a.rh.transpose() * a.rf * g[kForearm].transpose() * g[kHand];
}

// Previous frame's outputs, for sign- and angle-continuity.
struct Continuity {
  Eigen::Quaterniond q[3];
  core::Vec3 e[3];
};

// Row i of each bone's quaternion (sign-continuous) and Euler angles (of the
// quaternion's own matrix, so both describe one rotation, continuous).
void store_rotations(const core::Mat3 (&local)[3], Eigen::Index i, const ArmSolveOptions& opt, Continuity& prev,
                     ArmSolution& out) {
  for (int b = 0; b < 3; ++b) {
    Eigen::Quaterniond q(local[b]);
    q.normalize();
    if (i == 0 ? q.w() < 0.0 : q.coeffs().dot(prev.q[b].coeffs()) < 0.0) q.coeffs() = -q.coeffs();
    prev.q[b] = q;
    out.quaternion[b](i, 0) = q.w();
    out.quaternion[b](i, 1) = q.x();
    out.quaternion[b](i, 2) = q.y();
    out.quaternion[b](i, 3) = q.z();
    const core::Vec3 e = matrix_to_euler(q.toRotationMatrix(), opt.euler[b], i == 0 ? nullptr : &prev.e[b]);
    prev.e[b] = e;
    out.euler[b].row(i) = e.transpose();
  }
}

// Row i of the joint positions and (if asked) the pose matrices.
void store_joints(const core::Mat3 (&g)[3], const core::Vec3& s, const core::Vec3& elbow, const core::Vec3& wrist,
                  Eigen::Index i, bool pose_matrices, ArmSolution& out) {
  if (pose_matrices) {
    store_pose(out.pose[kUpperArm], i, g[kUpperArm], s);
    store_pose(out.pose[kForearm], i, g[kForearm], elbow);
    store_pose(out.pose[kHand], i, g[kHand], wrist);
  }
  out.shoulder.row(i) = s.transpose();
  out.elbow.row(i) = elbow.transpose();
  out.wrist.row(i) = wrist.transpose();
}

}  // namespace

ArmSolution solve_arm(const ArmRig& rig, const core::Positions& targets,
                      const core::RowMatrix& parent_pose, const ArmSolveOptions& opt) {
  rig.validate();
  check_solve_inputs(targets, parent_pose, opt);
  const Eigen::Index n = targets.rows();
  const ArmRest a = arm_rest(rig, opt.reach_margin);
  ArmSolution out = sized_solution(n, a, opt.pose_matrices);
  Continuity prev;
  double side = opt.first_elbow_side != 0.0 ? opt.first_elbow_side : -1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const CarriedShoulder sh = carried_shoulder(a, parent_pose, i);
    const Reach r = clamp_reach(a, sh, targets.row(i).transpose(), out);
    const double phi_z = wrist_roll(targets, i, a.left, opt);
    out.roll[i] = phi_z;
    const core::Vec3 fingers = hand_fingers(a, r.wn, phi_z);
    const SideRule rule = i > 0                          ? SideRule::kKeepWhenHorizontal
                          : opt.first_elbow_side != 0.0 ? SideRule::kGiven
                                                        : SideRule::kChoose;
    const ArmPlane plane = arm_plane(a, sh.s, r, fingers, rule, side);
    out.elbow_side[i] = side;
    core::Mat3 g[3], local[3];
    bone_rotations(a, sh.pr, sh.s, plane, r, fingers, g, local);
    store_joints(g, sh.s, plane.elbow, r.wrist, i, opt.pose_matrices, out);
    store_rotations(local, i, opt, prev, out);
  }
  if (n > 0) out.unreachable_fraction = static_cast<double>(out.unreachable) / static_cast<double>(n);
  out.max_reach_ratio = out.max_target_distance / (a.l1 + a.l2);
  return out;
}

namespace {

core::Mat4 matrix_row(const core::RowMatrix& m, Eigen::Index i);

// The local rotation of row i of `values` in `mode` (see wrist_positions).
core::Mat4 local_rotation(const core::RowMatrix& values, const std::string& mode, Eigen::Index i) {
  core::Mat4 m = core::Mat4::Identity();
  if (mode == "QUATERNION") {
    m.topLeftCorner<3, 3>() =
        Eigen::Quaterniond(values(i, 0), values(i, 1), values(i, 2), values(i, 3)).normalized().toRotationMatrix();
  } else {
    m.topLeftCorner<3, 3>() = euler_to_matrix(values.row(i).transpose(), euler_order_from_name(mode));
  }
  return m;
}

void check_rotations(const core::RowMatrix& v, const std::string& mode, Eigen::Index n, const char* field) {
  const Eigen::Index want = mode == "QUATERNION" ? 4 : 3;
  if (mode != "QUATERNION") euler_order_from_name(mode);
  if (v.rows() != n || v.cols() != want)
    core::throw_invalid_argument(field, "must be frames x " + std::to_string(want) + " for mode " + mode);
  if (!v.allFinite()) core::throw_invalid_argument(field, "must be finite");
}

}  // namespace

core::Positions wrist_positions(const ArmRig& rig, const core::RowMatrix& parent_pose,
                                const core::RowMatrix& upper, const std::string& upper_mode,
                                const core::RowMatrix& forearm, const std::string& forearm_mode) {
  rig.validate();
  const Eigen::Index n = upper.rows();
  check_rotations(upper, upper_mode, n, "upper");
  check_rotations(forearm, forearm_mode, n, "forearm");
  if (parent_pose.size() != 0 && (parent_pose.rows() != n || parent_pose.cols() != 16))
    core::throw_invalid_argument("parent_pose", "must be empty or frames x 16 (one 4x4 matrix per frame)");
  const core::Mat4 fc = chain_given(rig.forearm_chain) ? rig.forearm_chain
                                                       : core::Mat4(rigid_inverse(rig.upper_arm) * rig.forearm);
  const core::Mat4 hc = chain_given(rig.hand_chain) ? rig.hand_chain
                                                    : core::Mat4(rigid_inverse(rig.forearm) * rig.hand);
  const core::Mat4 to_upper = rigid_inverse(rig.parent) * rig.upper_arm;
  core::Positions out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const core::Mat4 p = parent_pose.size() != 0 ? matrix_row(parent_pose, i) : rig.parent;
    const core::Mat4 mu = p * to_upper * local_rotation(upper, upper_mode, i);
    const core::Mat4 mf = mu * fc * local_rotation(forearm, forearm_mode, i);
    out.row(i) = pos(core::Mat4(mf * hc)).transpose();
  }
  return out;
}

namespace {

core::Mat4 matrix_row(const core::RowMatrix& m, Eigen::Index i) {
  core::Mat4 out;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) out(a, b) = m(i, a * 4 + b);
  return out;
}

}  // namespace

FollowCheck check_follow(const core::RowMatrix& expected, const core::RowMatrix& evaluated, double tolerance,
                         double tolerance_deg, const core::RowMatrix& expected_parent,
                         const core::RowMatrix& evaluated_parent) {
  if (expected.cols() != 16)
    core::throw_invalid_argument("expected", "must be N x 16 (one row-major 4x4 matrix per frame)");
  if (evaluated.cols() != 16 || evaluated.rows() != expected.rows())
    core::throw_invalid_argument("evaluated", "must be N x 16 with as many rows as expected");
  if (!expected.allFinite()) core::throw_invalid_argument("expected", "must be finite");
  if (!evaluated.allFinite()) core::throw_invalid_argument("evaluated", "must be finite");
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) core::throw_invalid_argument("tolerance", "must be >= 0");
  if (!(tolerance_deg >= 0.0) || !std::isfinite(tolerance_deg))
    core::throw_invalid_argument("tolerance_deg", "must be >= 0");
  const bool in_parent = expected_parent.size() != 0 || evaluated_parent.size() != 0;
  if (in_parent) {
    if (expected_parent.rows() != expected.rows() || expected_parent.cols() != 16 || !expected_parent.allFinite())
      core::throw_invalid_argument("expected_parent", "must be N x 16 finite matrices, as many as expected");
    if (evaluated_parent.rows() != expected.rows() || evaluated_parent.cols() != 16 || !evaluated_parent.allFinite())
      core::throw_invalid_argument("evaluated_parent", "must be N x 16 finite matrices, as many as expected");
  }
  FollowCheck out;
  out.frames = static_cast<int>(expected.rows());
  std::vector<double> errors(static_cast<std::size_t>(expected.rows()));
  for (Eigen::Index i = 0; i < expected.rows(); ++i) {
    core::Mat4 e = matrix_row(expected, i), v = matrix_row(evaluated, i);
    if (in_parent) {
      e = matrix_row(expected_parent, i).inverse() * e;
      v = matrix_row(evaluated_parent, i).inverse() * v;
    }
    const double d = (pos(e) - pos(v)).norm();
    // Columns normalised first: a bone's pose matrix may carry its scale.
    const Eigen::Quaterniond qe(core::Mat3(rot(e).colwise().normalized())), qv(core::Mat3(rot(v).colwise().normalized()));
    const double angle = Eigen::AngleAxisd(qe.normalized().conjugate() * qv.normalized()).angle() * 180.0 / core::kPi;
    errors[static_cast<std::size_t>(i)] = d;
    out.max_error = std::max(out.max_error, d);
    out.max_angle_deg = std::max(out.max_angle_deg, angle);
    if (d > tolerance || angle > tolerance_deg) ++out.frames_off;
  }
  if (!errors.empty()) {
    const auto mid = errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2);
    std::nth_element(errors.begin(), mid, errors.end());
    out.median_error = *mid;
  }
  return out;
}

}  // namespace midimotion::generate
