// Arm IK (SPEC 5 step 9): forward kinematics of the returned local rotations,
// evaluated with Blender's pose formula, reaches the targets on moved,
// rotated and scaled rigs; the lower elbow; clamping; Euler conversions.
#include "midimotion/generate/ik.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"

namespace mg = midimotion::generate;
namespace core = midimotion::core;

namespace {

constexpr double kPi = 3.14159265358979323846;

core::Mat3 random_rotation(core::Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

core::Mat4 make(const core::Mat3& r, const core::Vec3& p) {
  core::Mat4 m = core::Mat4::Identity();
  m.topLeftCorner<3, 3>() = r;
  m.topRightCorner<3, 1>() = p;
  return m;
}

// A bone from head to tail with a roll: Blender's convention, local Y along
// the bone.
core::Mat4 bone(const core::Vec3& head, const core::Vec3& tail, double roll) {
  const core::Vec3 y = (tail - head).normalized();
  core::Vec3 ref = std::abs(y.z()) < 0.9 ? core::Vec3(0, 0, 1) : core::Vec3(1, 0, 0);
  const core::Vec3 x0 = y.cross(ref).normalized();
  const core::Vec3 x = Eigen::AngleAxisd(roll, y) * x0;
  core::Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return make(r, head);
}

struct TestRig {
  mg::ArmRig rig;
  double l1, l2;
};

// A left arm of a Blender character facing -Y (T-pose along +X, elbow
// slightly bent back when `bent`), under a similarity transform (g, t, scale).
TestRig make_rig(const core::Mat3& g, const core::Vec3& t, double scale, bool bent, core::Rng& rng) {
  auto X = [&](const core::Vec3& p) -> core::Vec3 { return t + scale * (g * p); };
  const core::Vec3 clav(0.03, 0.0, 1.40), sh(0.18, 0.0, 1.42);
  const core::Vec3 el = bent ? core::Vec3(0.47, 0.03, 1.42) : core::Vec3(0.47, 0.0, 1.42);
  const core::Vec3 wr(0.74, 0.0, 1.42), tip(0.84, 0.0, 1.42);
  TestRig out;
  auto& r = out.rig;
  r.parent = bone(X(clav), X(sh), rng.uniform(-1, 1));
  r.upper_arm = bone(X(sh), X(el), rng.uniform(-3, 3));
  r.forearm = bone(X(el), X(wr), rng.uniform(-3, 3));
  r.hand = bone(X(wr), X(tip), rng.uniform(-3, 3));
  r.body = g * mg::blender_body_rotation();
  out.l1 = scale * (el - sh).norm();
  out.l2 = scale * (wr - el).norm();
  return out;
}

core::Mat3 rot(const core::Mat4& m) { return m.topLeftCorner<3, 3>(); }
core::Vec3 pos(const core::Mat4& m) { return m.topRightCorner<3, 1>(); }

core::Mat4 rigid_inverse(const core::Mat4& m) {
  return make(rot(m).transpose(), -(rot(m).transpose() * pos(m)));
}

core::Mat3 quat_row(const core::RowMatrix& q, Eigen::Index i) {
  return Eigen::Quaterniond(q(i, 0), q(i, 1), q(i, 2), q(i, 3)).normalized().toRotationMatrix();
}

// Blender: M = M_parent * (R_parent^-1 * R_bone) * L.
struct Fk {
  core::Mat4 upper, fore, hand;
};
Fk forward(const mg::ArmRig& r, const core::Mat4& parent_pose, const core::Mat3 local[3]) {
  Fk f;
  f.upper = parent_pose * rigid_inverse(r.parent) * r.upper_arm * make(local[0], core::Vec3::Zero());
  f.fore = f.upper * rigid_inverse(r.upper_arm) * r.forearm * make(local[1], core::Vec3::Zero());
  f.hand = f.fore * rigid_inverse(r.forearm) * r.hand * make(local[2], core::Vec3::Zero());
  return f;
}

core::Positions reachable_targets(const core::Vec3& shoulder, double l1, double l2, int n, core::Rng& rng) {
  core::Positions t(n, 3);
  const double lo = std::abs(l1 - l2) + 0.01 * (l1 + l2), hi = 0.99 * (l1 + l2);
  for (int i = 0; i < n; ++i) {
    core::Vec3 d(rng.normal(), rng.normal(), rng.normal());
    t.row(i) = (shoulder + d.normalized() * rng.uniform(lo, hi)).transpose();
  }
  return t;
}

}  // namespace

TEST(ArmIk, ForwardKinematicsReachesTargetsUnderMovedRotatedScaledRigs) {
  core::Rng rng(5);
  for (int trial = 0; trial < 12; ++trial) {
    const core::Mat3 g = trial == 0 ? core::Mat3::Identity() : random_rotation(rng);
    const core::Vec3 t = trial == 0 ? core::Vec3::Zero() : core::Vec3(rng.normal(), rng.normal(), rng.normal());
    const double scale = trial == 0 ? 1.0 : std::exp(rng.uniform(-2.0, 2.0));
    const TestRig tr = make_rig(g, t, scale, trial % 2 == 0, rng);
    const core::Vec3 sh = pos(tr.rig.upper_arm);
    const core::Positions targets = reachable_targets(sh, tr.l1, tr.l2, 200, rng);
    mg::ArmSolveOptions opt;
    opt.euler = {mg::EulerOrder::kXYZ, mg::EulerOrder::kZXY, mg::EulerOrder::kYZX};
    opt.wrist_exaggeration = 0.3;
    const auto s = mg::solve_arm(tr.rig, targets, core::RowMatrix(), opt);
    EXPECT_EQ(s.unreachable, 0);
    EXPECT_NEAR(s.upper_length, tr.l1, 1e-12 * (1 + scale));
    for (Eigen::Index i = 0; i < targets.rows(); ++i) {
      core::Mat3 lq[3], le[3];
      for (int b = 0; b < 3; ++b) {
        lq[b] = quat_row(s.quaternion[b], i);
        le[b] = mg::euler_to_matrix(s.euler[b].row(i).transpose(), opt.euler[b]);
        EXPECT_LT((lq[b] - le[b]).cwiseAbs().maxCoeff(), 1e-9);
      }
      const Fk fq = forward(tr.rig, tr.rig.parent, lq);
      const Fk fe = forward(tr.rig, tr.rig.parent, le);
      EXPECT_LT((pos(fq.hand) - targets.row(i).transpose()).norm(), 1e-6) << "trial " << trial;
      EXPECT_LT((pos(fe.hand) - targets.row(i).transpose()).norm(), 1e-6) << "trial " << trial;
      EXPECT_LT((pos(fq.fore) - s.elbow.row(i).transpose()).norm(), 1e-6 * (1 + scale));
      // Bone lengths are kept: the elbow is L1 from the shoulder.
      EXPECT_NEAR((s.elbow.row(i) - s.shoulder.row(i)).norm(), tr.l1, 1e-9 * (1 + scale));
      // The returned pose matrices equal the FK.
      core::Mat4 ph;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) ph(a, b) = s.pose[mg::kHand](i, a * 4 + b);
      EXPECT_LT((ph - fq.hand).cwiseAbs().maxCoeff(), 1e-9 * (1 + scale));
    }
  }
}

TEST(ArmIk, AnimatedParentCarriesTheShoulder) {
  core::Rng rng(8);
  const TestRig tr = make_rig(core::Mat3::Identity(), core::Vec3::Zero(), 1.0, true, rng);
  const int n = 100;
  core::RowMatrix parent_pose(n, 16);
  core::Positions targets(n, 3);
  std::vector<core::Mat4> poses(n);
  for (int i = 0; i < n; ++i) {
    const core::Mat3 small = Eigen::AngleAxisd(0.3 * std::sin(0.1 * i), core::Vec3(0.2, 1, 0.3).normalized()).toRotationMatrix();
    poses[i] = make(small * rot(tr.rig.parent), pos(tr.rig.parent) + core::Vec3(0.01 * i, 0, 0));
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) parent_pose(i, a * 4 + b) = poses[i](a, b);
    const core::Vec3 shoulder = pos(poses[i] * rigid_inverse(tr.rig.parent) * tr.rig.upper_arm);
    targets.row(i) = reachable_targets(shoulder, tr.l1, tr.l2, 1, rng).row(0);
  }
  const auto s = mg::solve_arm(tr.rig, targets, parent_pose, {});
  EXPECT_EQ(s.unreachable, 0);
  for (int i = 0; i < n; ++i) {
    core::Mat3 lq[3];
    for (int b = 0; b < 3; ++b) lq[b] = quat_row(s.quaternion[b], i);
    const Fk f = forward(tr.rig, poses[i], lq);
    EXPECT_LT((pos(f.hand) - targets.row(i).transpose()).norm(), 1e-6);
  }
}

TEST(ArmIk, ChoosesTheLowerElbow) {
  core::Rng rng(9);
  for (int trial = 0; trial < 4; ++trial) {
    const core::Mat3 g = random_rotation(rng);
    const TestRig tr = make_rig(g, core::Vec3(1, 2, 3), 0.7, trial % 2 == 1, rng);
    const core::Vec3 up = tr.rig.body.col(1);
    const core::Vec3 sh = pos(tr.rig.upper_arm);
    int strictly_lower = 0;
    for (int k = 0; k < 150; ++k) {
      // One frame per call: no hysteresis from a previous frame.
      const core::Positions t = reachable_targets(sh, tr.l1, tr.l2, 1, rng);
      const auto s = mg::solve_arm(tr.rig, t, core::RowMatrix(), {});
      const core::Vec3 e = s.elbow.row(0).transpose(), w = s.wrist.row(0).transpose();
      const core::Vec3 axis = (w - sh).normalized();
      const core::Vec3 other = sh + 2.0 * (e - sh).dot(axis) * axis - (e - sh);  // mirror in the plane
      EXPECT_LE(e.dot(up), other.dot(up) + 1e-9);
      if (e.dot(up) < other.dot(up) - 1e-6) ++strictly_lower;
    }
    EXPECT_GT(strictly_lower, 100);
  }
}

TEST(ArmIk, HandHeuristics) {
  core::Rng rng(10);
  TestRig tr = make_rig(random_rotation(rng), core::Vec3(0.3, 0, 0), 1.3, true, rng);
  tr.rig.palm_normal = core::Vec3(0, 0, 1);  // hand-local, perpendicular to the finger axis (Y)
  const core::Vec3 sh = pos(tr.rig.upper_arm);
  const int n = 120;
  core::Positions targets(n, 3);
  const core::Vec3 left = tr.rig.body.col(0), up = tr.rig.body.col(1), fwd = tr.rig.body.col(2);
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    targets.row(i) = (sh + 0.4 * fwd - 0.3 * up + 0.25 * std::sin(3 * t) * left).transpose();
  }
  mg::ArmSolveOptions opt;
  opt.wrist_exaggeration = 0.4;
  const auto s = mg::solve_arm(tr.rig, targets, core::RowMatrix(), opt);
  for (int i = 1; i + 1 < n; ++i) {
    core::Mat3 g;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) g(a, b) = s.pose[mg::kHand](i, a * 4 + b);
    const core::Vec3 w = (targets.row(i).transpose() - sh).normalized();
    // phi_x: the palm normal is along shoulder -> hand.
    EXPECT_LT((g * core::Vec3(0, 0, 1) - w).norm(), 1e-9);
    // The arm plane contains the palm-to-fingertip line.
    const core::Vec3 e = s.elbow.row(i).transpose();
    const core::Vec3 normal = (e - sh).cross(targets.row(i).transpose() - e).normalized();
    EXPECT_NEAR(normal.dot(g * core::Vec3(0, 1, 0)), 0.0, 1e-9);
    // phi_z = C v_x (central differences).
    const double vx = (targets.row(i + 1) - targets.row(i - 1)).dot(left.transpose()) * 60.0 / 2.0;
    EXPECT_NEAR(s.roll[i], 0.4 * vx, 1e-9);
  }
  // The roll turns the hand about its palm normal relative to C = 0.
  opt.wrist_exaggeration = 0.0;
  const auto s0 = mg::solve_arm(tr.rig, targets, core::RowMatrix(), opt);
  const int i = 30;
  core::Mat3 g1, g0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      g1(a, b) = s.pose[mg::kHand](i, a * 4 + b);
      g0(a, b) = s0.pose[mg::kHand](i, a * 4 + b);
    }
  const Eigen::AngleAxisd rel(g1 * g0.transpose());
  EXPECT_NEAR(rel.angle(), std::abs(s.roll[i]), 1e-9);
}

TEST(ArmIk, UnreachableTargetsAreClampedAndCounted) {
  core::Rng rng(11);
  const TestRig tr = make_rig(random_rotation(rng), core::Vec3::Zero(), 2.0, false, rng);
  const core::Vec3 sh = pos(tr.rig.upper_arm);
  core::Positions t(4, 3);
  const core::Vec3 dir = core::Vec3(0.3, -1, 0.2).normalized();
  t.row(0) = (sh + dir * 3.0 * (tr.l1 + tr.l2)).transpose();  // far
  t.row(1) = (sh + dir * 0.5 * (tr.l1 + tr.l2)).transpose();  // reachable
  t.row(2) = (sh + dir * 1e-4).transpose();                    // too close (|L1 - L2| ~ 0)
  t.row(3) = (sh + dir * 1.0001 * (tr.l1 + tr.l2)).transpose();
  mg::ArmSolveOptions opt;
  opt.reach_margin = 0.01;
  const auto s = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
  EXPECT_EQ(s.unreachable, 3);
  const double hi = 0.99 * (tr.l1 + tr.l2), lo = std::abs(tr.l1 - tr.l2) + 0.01 * (tr.l1 + tr.l2);
  EXPECT_NEAR((s.wrist.row(0).transpose() - sh).norm(), hi, 1e-9);
  EXPECT_LT(((s.wrist.row(0).transpose() - sh).normalized() - dir).norm(), 1e-9);
  EXPECT_LT((s.wrist.row(1) - t.row(1)).norm(), 1e-9);
  EXPECT_NEAR((s.wrist.row(2).transpose() - sh).norm(), lo, 1e-9);
  EXPECT_NEAR((s.wrist.row(3).transpose() - sh).norm(), hi, 1e-9);
  // The fraction clamped and how far the farthest target was, for the guard.
  EXPECT_DOUBLE_EQ(s.unreachable_fraction, 0.75);
  EXPECT_NEAR(s.max_target_distance, 3.0 * (tr.l1 + tr.l2), 1e-9);
  EXPECT_NEAR(s.max_reach_ratio, 3.0, 1e-9);
}

TEST(ArmIk, QuaternionsAndEulersAreContinuous) {
  core::Rng rng(12);
  const TestRig tr = make_rig(core::Mat3::Identity(), core::Vec3::Zero(), 1.0, true, rng);
  const core::Vec3 sh = pos(tr.rig.upper_arm);
  const int n = 600;
  core::Positions t(n, 3);
  for (int i = 0; i < n; ++i) {  // a slow circle around the shoulder
    const double a = 2 * kPi * i / n;
    t.row(i) = (sh + 0.45 * core::Vec3(std::cos(a) * 0.3 + 0.2, -std::sin(a) * 0.6 - 0.3, std::sin(a) * 0.8)).transpose();
  }
  for (int o = 0; o < 6; ++o) {
    mg::ArmSolveOptions opt;
    opt.euler = {static_cast<mg::EulerOrder>(o), static_cast<mg::EulerOrder>(o), static_cast<mg::EulerOrder>(o)};
    const auto s = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
    int jumps = 0;  // frames where the elbow changes side (the lower-elbow rule)
    for (int b = 0; b < 3; ++b) {
      for (int i = 1; i < n; ++i) {
        EXPECT_GE(s.quaternion[b].row(i).dot(s.quaternion[b].row(i - 1)), 0.0);
        // Euler angles move with the rotation: no 2 pi wraps, no switch to
        // the other solution while the rotation itself moves a little.
        const double step = 2.0 * std::acos(std::min(1.0, std::abs(s.quaternion[b].row(i).dot(s.quaternion[b].row(i - 1)))));
        // Near gimbal lock (middle angle near +-90 degrees) Euler angles move
        // fast for any small rotation; those frames are not judged.
        const int mid = (o == 0 || o == 5) ? 1 : (o == 1 || o == 3) ? 2 : 0;
        const bool gimbal = std::abs(std::cos(s.euler[b](i, mid))) < 0.3;
        if (step < 0.05 && !gimbal) {
          EXPECT_LT((s.euler[b].row(i) - s.euler[b].row(i - 1)).cwiseAbs().maxCoeff(), 0.3)
              << "order " << o << " bone " << b << " frame " << i;
        } else if (step >= 0.05) {
          ++jumps;
        }
      }
    }
    EXPECT_LE(jumps, 3 * 4) << "order " << o;
  }
}

// A solve that goes on from an earlier one (live mode): given the earlier
// solve's elbow side at its first frame, the frames after it are the
// earlier solve's, side hysteresis included.
namespace {

// n targets sweeping in front of and beside `shoulder`, the fingers often
// near horizontal.
core::Positions sweeps(const core::Vec3& shoulder, int n) {
  core::Positions t(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const core::Vec3 d(0.5 + 0.4 * std::cos(3 * a), 0.15 * std::sin(5 * a), -0.6 * std::sin(a));
    t.row(i) = (shoulder + 0.5 * d).transpose();
  }
  return t;
}

}  // namespace

TEST(ArmIk, AGivenFirstElbowSideContinuesAnEarlierSolve) {
  core::Rng rng(12);
  const TestRig tr = make_rig(core::Mat3::Identity(), core::Vec3::Zero(), 1.0, true, rng);
  const int n = 600;
  const core::Positions t = sweeps(pos(tr.rig.upper_arm), n);
  mg::ArmSolveOptions opt;
  opt.wrist_exaggeration = 0.4;
  const auto whole = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
  int kept_by_hysteresis = 0;
  for (int k = 1; k < n - 2; k += 3) {
    mg::ArmSolveOptions from_k = opt;
    from_k.first_elbow_side = whole.elbow_side[k];
    const auto rest = mg::solve_arm(tr.rig, t.bottomRows(n - k), core::RowMatrix(), from_k);
    ASSERT_EQ(rest.elbow_side, whole.elbow_side.tail(n - k)) << "from frame " << k;
    // Row 0's roll is one-sided here, central in the whole solve; the rows after agree.
    EXPECT_LE((rest.elbow.bottomRows(n - k - 1) - whole.elbow.bottomRows(n - k - 1)).cwiseAbs().maxCoeff(), 1e-12);
    from_k.first_elbow_side = -whole.elbow_side[k];
    const auto other = mg::solve_arm(tr.rig, t.bottomRows(n - k), core::RowMatrix(), from_k);
    if (other.elbow_side[1] != whole.elbow_side[k + 1]) ++kept_by_hysteresis;
  }
  EXPECT_GT(kept_by_hysteresis, 0) << "the path never has near-horizontal fingers";
  mg::ArmSolveOptions bad = opt;
  bad.first_elbow_side = 0.5;
  try {
    mg::solve_arm(tr.rig, t, core::RowMatrix(), bad);
    ADD_FAILURE() << "0.5 was taken";
  } catch (const midimotion::core::Error& e) {
    EXPECT_EQ(e.where().field, "first_elbow_side");
  }
}

TEST(Euler, RoundTripsInEveryOrder) {
  core::Rng rng(13);
  for (int o = 0; o < 6; ++o) {
    const auto order = static_cast<mg::EulerOrder>(o);
    EXPECT_EQ(mg::euler_order_from_name(mg::euler_order_name(order)), order);
    for (int k = 0; k < 300; ++k) {
      const core::Mat3 r = random_rotation(rng);
      const core::Vec3 e = mg::matrix_to_euler(r, order);
      EXPECT_LT((mg::euler_to_matrix(e, order) - r).cwiseAbs().maxCoeff(), 1e-9) << mg::euler_order_name(order);
      // And angles -> matrix -> angles (inside the principal range).
      const core::Vec3 a(rng.uniform(-3, 3), rng.uniform(-1.5, 1.5), rng.uniform(-3, 3));
      core::Vec3 e0;
      const int i = o / 2, j = (o == 0 || o == 5) ? 1 : (o == 1 || o == 3) ? 2 : 0;
      e0[i] = a[0];
      e0[j] = a[1];
      e0[3 - i - j] = a[2];
      const core::Vec3 back = mg::matrix_to_euler(mg::euler_to_matrix(e0, order), order, &e0);
      EXPECT_LT((back - e0).cwiseAbs().maxCoeff(), 1e-9);
    }
    // Gimbal lock still gives the same rotation.
    core::Vec3 e(0.3, 0.2, -0.4);
    const int mid = (o == 0 || o == 5) ? 1 : (o == 1 || o == 3) ? 2 : 0;
    e[mid] = kPi / 2;
    const core::Mat3 r = mg::euler_to_matrix(e, order);
    EXPECT_LT((mg::euler_to_matrix(mg::matrix_to_euler(r, order), order) - r).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Blender's XYZ is Rz * Ry * Rx.
  const core::Vec3 e(0.1, 0.2, 0.3);
  const core::Mat3 expect = (Eigen::AngleAxisd(0.3, core::Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, core::Vec3::UnitY()) *
                             Eigen::AngleAxisd(0.1, core::Vec3::UnitX())).toRotationMatrix();
  EXPECT_LT((mg::euler_to_matrix(e, mg::EulerOrder::kXYZ) - expect).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW(mg::euler_order_from_name("QUATERNION"), core::Error);
}

TEST(BodyFrame, FromShouldersAndBack) {
  const auto f = mg::body_frame_from_shoulders(core::Vec3(0.2, 0, 1.4), core::Vec3(-0.2, 0, 1.4), core::Vec3(0, 0, 1));
  EXPECT_LT((f.rotation - mg::blender_body_rotation()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((f.origin - core::Vec3(0, 0, 1.4)).norm(), 1e-15);
  core::Positions p(2, 3);
  p << 0.1, 0.2, 0.3, -0.4, 0.0, 0.5;
  const core::Positions a = mg::body_to_armature(p, f);
  // Body z is forward = Blender -Y.
  EXPECT_NEAR(a(0, 1), -0.3, 1e-15);
  EXPECT_NEAR(a(0, 2), 1.6, 1e-15);
  EXPECT_LT((mg::armature_to_body(a, f) - p).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_THROW(mg::body_frame_from_shoulders(core::Vec3(0, 0, 1), core::Vec3(0, 0, 1), core::Vec3(0, 0, 1)), core::Error);
}

TEST(ArmIk, ValidateNamesTheField) {
  mg::ArmRig r;
  r.forearm(0, 3) = 0.3;
  r.hand(0, 3) = 0.6;
  core::Positions t(1, 3);
  t << 0.3, 0.2, 0.0;
  EXPECT_NO_THROW(mg::solve_arm(r, t, core::RowMatrix(), {}));
  auto field_of = [&](mg::ArmRig rig, const core::RowMatrix& pp) -> std::string {
    try {
      mg::solve_arm(rig, t, pp, {});
    } catch (const core::Error& e) {
      return e.where().field;
    }
    return "";
  };
  mg::ArmRig bad = r;
  bad.upper_arm(0, 0) = 2.0;  // scaled
  EXPECT_EQ(field_of(bad, {}), "upper_arm");
  bad = r;
  bad.hand = bad.forearm;
  EXPECT_EQ(field_of(bad, {}), "hand");
  EXPECT_EQ(field_of(r, core::RowMatrix::Zero(2, 16)), "parent_pose");
}

// The hand's Euler angles describe the same rotation as its quaternion (and
// so do the arm bones') on every frame and in every order, also with a large
// wrist roll (fast body-x motion, large C), and the local matrices are proper
// rotations.
TEST(ArmIk, EulersMatchQuaternionsWithLargeWristRoll) {
  core::Rng rng(14);
  for (int trial = 0; trial < 6; ++trial) {
    const core::Mat3 g = trial == 0 ? core::Mat3::Identity() : random_rotation(rng);
    TestRig tr = make_rig(g, core::Vec3(0.2 * trial, -0.1, 0.3), trial == 0 ? 1.0 : 0.5 + 0.3 * trial,
                          trial % 2 == 0, rng);
    // A hand with an explicit palm normal (hand-local, across the finger axis Y).
    if (trial >= 3) tr.rig.palm_normal = core::Vec3(rng.normal(), 0.0, rng.normal());
    const core::Vec3 sh = pos(tr.rig.upper_arm);
    const core::Vec3 left = tr.rig.body.col(0), up = tr.rig.body.col(1), fwd = tr.rig.body.col(2);
    const double reach = tr.l1 + tr.l2;
    const int n = 400;
    core::Positions t(n, 3);
    for (int i = 0; i < n; ++i) {
      const double s = i / 60.0;
      // Fast side to side (up to ~4 reach/s along x), around, in front,
      // above, below and behind the shoulder.
      const core::Vec3 d = (0.6 * std::sin(7.0 * s) + 0.2 * std::sin(23.0 * s)) * left +
                           0.5 * std::cos(1.3 * s) * up + (0.4 * std::cos(0.7 * s) + 0.1) * fwd;
      t.row(i) = (sh + reach * 0.8 * d.normalized() * (0.5 + 0.4 * std::abs(std::sin(0.5 * s)))).transpose();
    }
    for (double c : {0.5, 2.0}) {
      for (int o = 0; o < 6; ++o) {
        mg::ArmSolveOptions opt;
        const auto order = static_cast<mg::EulerOrder>(o);
        opt.euler = {order, order, order};
        opt.wrist_exaggeration = c;
        const auto sol = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
        double max_roll = 0.0;
        for (int i = 0; i < n; ++i) max_roll = std::max(max_roll, std::abs(sol.roll[i]));
        EXPECT_GT(max_roll, 1.0);
        for (int i = 0; i < n; ++i) {
          core::Mat3 lq[3];
          for (int b = 0; b < 3; ++b) {
            const Eigen::Quaterniond q(sol.quaternion[b](i, 0), sol.quaternion[b](i, 1), sol.quaternion[b](i, 2),
                                       sol.quaternion[b](i, 3));
            EXPECT_NEAR(q.norm(), 1.0, 1e-12);
            lq[b] = q.toRotationMatrix();
            EXPECT_LT((lq[b].transpose() * lq[b] - core::Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
            EXPECT_NEAR(lq[b].determinant(), 1.0, 1e-12);
            const core::Mat3 le = mg::euler_to_matrix(sol.euler[b].row(i).transpose(), order);
            EXPECT_LT((le - lq[b]).cwiseAbs().maxCoeff(), 1e-9)
                << "trial " << trial << " C " << c << " order " << mg::euler_order_name(order) << " bone " << b
                << " frame " << i;
          }
          // The local rotations are those of the pose matrices (Blender's
          // formula), so they are orthonormal with det +1 wherever the pose
          // matrices are.
          const Fk f = forward(tr.rig, tr.rig.parent, lq);
          core::Mat4 pose[3];
          for (int b = 0; b < 3; ++b)
            for (int a = 0; a < 4; ++a)
              for (int k = 0; k < 4; ++k) pose[b](a, k) = sol.pose[b](i, a * 4 + k);
          EXPECT_LT((pose[mg::kUpperArm] - f.upper).cwiseAbs().maxCoeff(), 1e-9 * reach);
          EXPECT_LT((pose[mg::kForearm] - f.fore).cwiseAbs().maxCoeff(), 1e-9 * reach);
          EXPECT_LT((pose[mg::kHand] - f.hand).cwiseAbs().maxCoeff(), 1e-9 * reach);
          for (int b = 0; b < 3; ++b) {
            const core::Mat3 r = rot(pose[b]);
            EXPECT_LT((r.transpose() * r - core::Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
            EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
          }
        }
      }
    }
  }
}

// Near gimbal lock the angles still reproduce the matrix (the third angle is
// solved consistently with the first), and so does the hand of a rig whose
// rest matrices are rigid only to single precision when its local rotation
// is at (or next to) gimbal lock.
TEST(ArmIk, EulersMatchQuaternionsAtGimbalLockWithSinglePrecisionRest) {
  core::Rng rng(15);
  for (int o = 0; o < 6; ++o) {
    const auto order = static_cast<mg::EulerOrder>(o);
    const int mid = (o == 0 || o == 5) ? 1 : (o == 1 || o == 3) ? 2 : 0;
    for (double delta : {0.0, 1e-13, 1e-11, 1e-9, 1e-8, 1e-6}) {
      for (double sign : {1.0, -1.0}) {
        core::Vec3 e(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
        e[mid] = sign * (kPi / 2 - delta);
        const core::Mat3 r = mg::euler_to_matrix(e, order);
        EXPECT_LT((mg::euler_to_matrix(mg::matrix_to_euler(r, order), order) - r).cwiseAbs().maxCoeff(), 1e-12)
            << mg::euler_order_name(order) << " delta " << delta;
        EXPECT_LT((mg::euler_to_matrix(mg::matrix_to_euler(r, order, &e), order) - r).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
  }
  for (int o = 0; o < 6; ++o) {
    const auto order = static_cast<mg::EulerOrder>(o);
    const int mid = (o == 0 || o == 5) ? 1 : (o == 1 || o == 3) ? 2 : 0;
    TestRig tr = make_rig(core::Mat3::Identity(), core::Vec3::Zero(), 1.0, true, rng);
    tr.rig.palm_normal = core::Vec3(0, 0, 1);  // the hand's frame does not depend on its rest then
    const core::Vec3 sh = pos(tr.rig.upper_arm);
    const core::Vec3 left = tr.rig.body.col(0), up = tr.rig.body.col(1), fwd = tr.rig.body.col(2);
    const int n = 40, at = 20;
    core::Positions t(n, 3);
    for (int i = 0; i < n; ++i)
      t.row(i) = (sh + 0.3 * fwd - 0.3 * up + 0.3 * std::sin(0.4 * i) * left).transpose();
    mg::ArmSolveOptions opt;
    opt.euler = {order, order, order};
    opt.wrist_exaggeration = 0.5;
    const auto s0 = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
    // A hand rest that puts the hand's local rotation at frame `at` at
    // gimbal lock: L = R_hand^T A with A independent of R_hand.
    const core::Mat3 a = rot(tr.rig.hand) * quat_row(s0.quaternion[mg::kHand], at);
    core::Vec3 e(0.4, -0.7, 1.1);
    e[mid] = kPi / 2 - 1e-9;
    core::Mat3 rh = a * mg::euler_to_matrix(e, order).transpose();
    // Rounded to single precision as Blender stores it (rigid to ~1e-7).
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rh(r, c) = static_cast<double>(static_cast<float>(rh(r, c))) + 2e-7 * (r == c);
    tr.rig.hand.topLeftCorner<3, 3>() = rh;
    const auto s = mg::solve_arm(tr.rig, t, core::RowMatrix(), opt);
    for (int i = 0; i < n; ++i)
      for (int b = 0; b < 3; ++b) {
        const core::Mat3 lq = quat_row(s.quaternion[b], i);
        const core::Mat3 le = mg::euler_to_matrix(s.euler[b].row(i).transpose(), order);
        EXPECT_LT((le - lq).cwiseAbs().maxCoeff(), 1e-9)
            << mg::euler_order_name(order) << " bone " << b << " frame " << i;
      }
    EXPECT_LT(std::abs(std::cos(s.euler[mg::kHand](at, mid))), 1e-5);  // at gimbal lock indeed
  }
}

// Bones in between (Rigify's MCH helper under the hand control, a twist bone
// between upper arm and forearm), each with its own rest orientation and held
// in a pose of its own: forward kinematics through the real chain, with the
// in-between bones as they were when the chain transforms were taken,
// reaches the targets.
TEST(ArmIk, ChainsWithBonesInBetweenReachTheTargets) {
  core::Rng rng(21);
  const TestRig tr = make_rig(random_rotation(rng), core::Vec3(0.3, -0.2, 0.5), 1.3, true, rng);
  const mg::ArmRig& r = tr.rig;
  // Twist bone T: child of the upper arm, head halfway along it, its own roll;
  // the forearm is T's child. Helper H: child of the forearm at the wrist;
  // the hand is H's child.
  const core::Vec3 mid = 0.5 * (pos(r.upper_arm) + pos(r.forearm));
  const core::Mat4 twist_rest = bone(mid, pos(r.forearm), 0.7);
  const core::Mat4 helper_rest = bone(pos(r.hand), pos(r.hand) + rot(r.forearm).col(0) * 0.1, -1.1);
  // Their local poses when the rig is read (a held twist, a held offset).
  const core::Mat4 twist_local = make(Eigen::AngleAxisd(0.4, core::Vec3::UnitY()).toRotationMatrix(), core::Vec3::Zero());
  const core::Mat4 helper_local = make(Eigen::AngleAxisd(-0.3, core::Vec3(1, 2, 0.5).normalized()).toRotationMatrix(),
                                       core::Vec3::Zero());
  // Pose when read, everything else at rest.
  const core::Mat4 upper_pose = r.upper_arm;
  const core::Mat4 twist_pose = upper_pose * rigid_inverse(r.upper_arm) * twist_rest * twist_local;
  const core::Mat4 fore_pose = twist_pose * rigid_inverse(twist_rest) * r.forearm;
  const core::Mat4 helper_pose = fore_pose * rigid_inverse(r.forearm) * helper_rest * helper_local;
  mg::ArmRig chained = r;
  chained.forearm_chain = mg::chain_offset(upper_pose, twist_rest, twist_pose, r.forearm);
  chained.hand_chain = mg::chain_offset(fore_pose, helper_rest, helper_pose, r.hand);

  const core::Vec3 shoulder = pos(r.upper_arm);
  const core::Positions targets = reachable_targets(shoulder, tr.l1, tr.l2, 200, rng);
  const auto s = mg::solve_arm(chained, targets, core::RowMatrix(), {});
  EXPECT_EQ(s.unreachable, 0);
  for (Eigen::Index i = 0; i < targets.rows(); ++i) {
    core::Mat3 lq[3];
    for (int b = 0; b < 3; ++b) lq[b] = quat_row(s.quaternion[b], i);
    // Blender's formula bone by bone through the real chain.
    const core::Mat4 up = r.parent * rigid_inverse(r.parent) * r.upper_arm * make(lq[0], core::Vec3::Zero());
    const core::Mat4 tw = up * rigid_inverse(r.upper_arm) * twist_rest * twist_local;
    const core::Mat4 fo = tw * rigid_inverse(twist_rest) * r.forearm * make(lq[1], core::Vec3::Zero());
    const core::Mat4 he = fo * rigid_inverse(r.forearm) * helper_rest * helper_local;
    const core::Mat4 ha = he * rigid_inverse(helper_rest) * r.hand * make(lq[2], core::Vec3::Zero());
    EXPECT_LT((pos(ha) - targets.row(i).transpose()).norm(), 1e-6) << i;
    // And the solved elbow and wrist are where the chain puts them.
    EXPECT_LT((pos(fo) - s.elbow.row(i).transpose()).norm(), 1e-6) << i;
    EXPECT_LT((pos(ha) - s.wrist.row(i).transpose()).norm(), 1e-6) << i;
  }
  // Direct children at rest: the chain transform is R_A^-1 R_B and the
  // solution equals the one without chains.
  mg::ArmRig direct = r;
  direct.forearm_chain = mg::chain_offset(r.upper_arm, r.upper_arm, r.upper_arm, r.forearm);
  direct.hand_chain = mg::chain_offset(r.forearm, r.forearm, r.forearm, r.hand);
  const auto a = mg::solve_arm(direct, targets, core::RowMatrix(), {});
  const auto b = mg::solve_arm(r, targets, core::RowMatrix(), {});
  for (int k = 0; k < 3; ++k)
    for (Eigen::Index i = 0; i < targets.rows(); ++i)
      EXPECT_LT((quat_row(a.quaternion[k], i) - quat_row(b.quaternion[k], i)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ArmIk, ChainOffsetNamesANonRigidMatrix) {
  core::Mat4 scaled = core::Mat4::Identity();
  scaled(0, 0) = 2.0;
  try {
    mg::chain_offset(core::Mat4::Identity(), core::Mat4::Identity(), scaled, core::Mat4::Identity());
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "parent_pose");
  }
}

core::Mat4 matrix_of_row(const core::RowMatrix& m, int i) {
  core::Mat4 out;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) out(a, b) = m(i, a * 4 + b);
  return out;
}

// Head distances and rotation differences against a direct computation; a
// rotation alone (a connected bone turned by a constraint) puts a frame off;
// a scaled bone compares by its rotation.
TEST(FollowCheck, CountsFramesOffByPositionOrRotation) {
  core::Rng rng(5);
  const int n = 9;
  core::RowMatrix expected(n, 16), evaluated(n, 16);
  auto put = [](core::RowMatrix& m, int i, const core::Mat4& x) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) m(i, a * 4 + b) = x(a, b);
  };
  for (int i = 0; i < n; ++i) {
    const core::Mat4 e = make(random_rotation(rng), core::Vec3(rng.normal(), rng.normal(), rng.normal()));
    const core::Vec3 d = core::Vec3(rng.normal(), rng.normal(), rng.normal()).normalized() * (0.001 * i);
    core::Mat4 v = e;
    v.topRightCorner<3, 1>() += d;
    if (i == 0) v.topLeftCorner<3, 3>() = rot(e) * Eigen::AngleAxisd(kPi / 18.0, core::Vec3::UnitX()).toRotationMatrix();
    if (i == 1) v.topLeftCorner<3, 3>() *= 1.7;  // scaled, same rotation
    put(expected, i, e);
    put(evaluated, i, v);
  }
  const auto c = mg::check_follow(expected, evaluated, 0.0045, 1.0);
  EXPECT_EQ(c.frames, n);
  EXPECT_EQ(c.frames_off, 5);  // frame 0 (10 degrees), 5, 6, 7, 8 mm
  EXPECT_NEAR(c.max_error, 0.008, 1e-12);
  EXPECT_NEAR(c.median_error, 0.004, 1e-12);
  EXPECT_NEAR(c.max_angle_deg, 10.0, 1e-9);
  // A parent that moves both alike (the body under the arms) changes nothing
  // in its frame, while in armature space every frame is off.
  core::RowMatrix still(n, 16), moved_parent(n, 16), moved(n, 16);
  for (int i = 0; i < n; ++i) {
    const core::Mat4 p = make(random_rotation(rng), core::Vec3(rng.normal(), 0, 0));
    put(still, i, core::Mat4::Identity());
    put(moved_parent, i, p);
    put(moved, i, p * matrix_of_row(evaluated, i));
  }
  const auto in_parent = mg::check_follow(expected, moved, 0.0045, 1.0, still, moved_parent);
  EXPECT_EQ(in_parent.frames_off, 5);
  EXPECT_NEAR(in_parent.max_error, 0.008, 1e-9);
  EXPECT_EQ(mg::check_follow(expected, moved, 0.0045, 1.0).frames_off, n);
  try {
    mg::check_follow(expected, core::RowMatrix(n - 1, 16), 0.001, 1.0);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "evaluated");
  }
}

// The wrist where Blender's pose formula puts it for the solved local
// rotations, through chains with bones in between, quaternions or Eulers:
// the solution's own wrist.
TEST(ArmIk, WristPositionsOfTheSolvedRotationsAreTheSolvedWrist) {
  core::Rng rng(33);
  const TestRig tr = make_rig(random_rotation(rng), core::Vec3(0.1, 0.2, -0.3), 0.9, true, rng);
  mg::ArmRig r = tr.rig;
  const core::Mat4 twist_rest = bone(0.5 * (pos(r.upper_arm) + pos(r.forearm)), pos(r.forearm), 0.3);
  const core::Mat4 twist_pose = twist_rest * make(Eigen::AngleAxisd(0.2, core::Vec3::UnitY()).toRotationMatrix(),
                                                  core::Vec3::Zero());
  r.forearm_chain = mg::chain_offset(r.upper_arm, twist_rest, twist_pose, r.forearm);
  const core::Positions targets = reachable_targets(pos(r.upper_arm), tr.l1, tr.l2, 50, rng);
  mg::ArmSolveOptions opt;
  opt.euler = {mg::EulerOrder::kYZX, mg::EulerOrder::kXZY, mg::EulerOrder::kXYZ};
  const auto s = mg::solve_arm(r, targets, core::RowMatrix(), opt);
  const core::Positions wq = mg::wrist_positions(r, core::RowMatrix(), s.quaternion[0], "QUATERNION",
                                                 s.quaternion[1], "QUATERNION");
  const core::Positions we = mg::wrist_positions(r, core::RowMatrix(), s.euler[0], "YZX", s.euler[1], "XZY");
  EXPECT_LT((wq - s.wrist).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((we - s.wrist).cwiseAbs().maxCoeff(), 1e-9);
  try {
    mg::wrist_positions(r, core::RowMatrix(), s.euler[0], "QUATERNION", s.euler[1], "XZY");
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "upper");
  }
}
