// Rotation modes (core/rotation.h): every mode's channels to quaternions and
// back give the rotation the Euler matrices (an independent path: R = Rk Rj
// Ri of axis rotations) give; Euler sequences are continuous; errors name
// the field.
#include "midimotion/core/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"

namespace core = midimotion::core;

namespace {

constexpr const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

core::Mat3 quat_matrix(const core::RowMatrix& q, Eigen::Index i) {
  return Eigen::Quaterniond(q(i, 0), q(i, 1), q(i, 2), q(i, 3)).normalized().toRotationMatrix();
}

core::RowMatrix random_euler(core::Rng& rng, int n) {
  core::RowMatrix e(n, 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) e(i, c) = rng.uniform(-7.0, 7.0);
  return e;
}

}  // namespace

TEST(Rotation, EulerChannelsGiveTheQuaternionOfTheirMatrix) {
  core::Rng rng(3);
  for (const char* name : kOrders) {
    const core::RowMatrix e = random_euler(rng, 100);
    const core::RowMatrix q = core::rotations_to_quaternions(e, name);
    for (Eigen::Index i = 0; i < e.rows(); ++i) {
      const core::Mat3 r = core::euler_to_matrix(e.row(i).transpose(), core::euler_order_from_name(name));
      EXPECT_NEAR((quat_matrix(q, i) - r).cwiseAbs().maxCoeff(), 0.0, 1e-12) << name << " row " << i;
      EXPECT_NEAR(q.row(i).norm(), 1.0, 1e-12);
    }
  }
}

TEST(Rotation, QuaternionsToEveryModeAndBackAreTheSameRotation) {
  core::Rng rng(4);
  core::RowMatrix q(50, 4);
  for (int i = 0; i < 50; ++i)
    for (int c = 0; c < 4; ++c) q(i, c) = rng.normal();
  for (const char* mode : {"QUATERNION", "AXIS_ANGLE", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    const core::RowMatrix values = core::quaternions_to_rotations(q, mode);
    EXPECT_EQ(values.cols(), core::rotation_channels(mode));
    const core::RowMatrix back = core::rotations_to_quaternions(values, mode);
    for (Eigen::Index i = 0; i < q.rows(); ++i)
      EXPECT_NEAR((quat_matrix(back, i) - quat_matrix(q, i)).cwiseAbs().maxCoeff(), 0.0, 1e-12) << mode;
  }
}

TEST(Rotation, EulerSequencesHaveNoJumpsAndStartNearPrevious) {
  // Several turns about a tilted axis: continuous angles change by little
  // per step although each turn wraps.
  const core::Vec3 axis = core::Vec3(0.3, 0.8, -0.5).normalized();
  core::RowMatrix q(400, 4);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Quaterniond r(Eigen::AngleAxisd(5 * 3.14159265358979 * i / 399.0, axis));
    q.row(i) << r.w(), r.x(), r.y(), r.z();
  }
  const core::Vec3 start(2 * 3.14159265358979, 0, 0);  // one turn up
  for (const char* name : kOrders) {
    const core::RowMatrix e = core::quaternions_to_rotations(q, name, &start);
    EXPECT_LT((e.row(0).transpose() - start).cwiseAbs().maxCoeff(), 1e-9) << name;
    for (Eigen::Index i = 1; i < e.rows(); ++i)
      EXPECT_LT((e.row(i) - e.row(i - 1)).cwiseAbs().sum(), 0.5) << name << " step " << i;
  }
}

TEST(Rotation, AxisAngleAnglesAreWithinHalfATurnAndAZeroAxisIsNoRotation) {
  core::RowMatrix aa(3, 4);
  aa << 7.0, 0, 2, 0,   // more than a turn about +Y
      1.0, 0, 0, 0,     // a zero axis
      -2.0, 1, 1, 0;
  const core::RowMatrix q = core::rotations_to_quaternions(aa, "AXIS_ANGLE");
  EXPECT_NEAR(q(1, 0), 1.0, 0.0);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_GE(q(i, 0), 0.0);
  const core::RowMatrix back = core::quaternions_to_rotations(q, "AXIS_ANGLE");
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_GE(back(i, 0), 0.0);
    EXPECT_LE(back(i, 0), 3.14159265358979 + 1e-12);
  }
  EXPECT_NEAR(back(0, 0), 7.0 - 2 * 3.14159265358979, 1e-12);
  EXPECT_EQ(back.row(1), Eigen::RowVector4d(0, 0, 1, 0));
}

TEST(Rotation, BadModesWidthsAndQuaternionsNameTheField) {
  const auto field_of = [](auto call) {
    try {
      call();
    } catch (const core::Error& e) {
      return e.where().field;
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of([] { core::rotations_to_quaternions(core::RowMatrix::Zero(2, 3), "AXIS_ANGEL"); }),
            "rotation_mode");
  EXPECT_EQ(field_of([] { core::rotations_to_quaternions(core::RowMatrix::Zero(2, 4), "XYZ"); }), "values");
  EXPECT_EQ(field_of([] { core::quaternions_to_rotations(core::RowMatrix::Zero(1, 4), "XYZ"); }), "quaternions");
  EXPECT_EQ(field_of([] { core::euler_order_from_name("xyz"); }), "euler_order");
}
