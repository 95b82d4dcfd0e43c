// Postures (posemap/postures.h): the distance is the sum of rotation angles
// as Eigen measures them, independent of sign; the blend stays on the arc.
#include "midimotion/posemap/postures.h"

#include <gtest/gtest.h>

#include "midimotion/core/error.h"
#include "posemap_test_util.h"

namespace pm = midimotion::posemap;
using namespace posemap_test;

namespace {
void put(core::RowMatrix& m, int row, int bone, const Eigen::Quaterniond& q) {
  m.row(row).segment(4 * bone, 4) << q.w(), q.x(), q.y(), q.z();
}
Eigen::Quaterniond get(const double* p) { return Eigen::Quaterniond(p[0], p[1], p[2], p[3]); }
}  // namespace

TEST(PostureDistance, IsTheWeightedSumOfEigensRotationAngles) {
  core::Rng rng(3);
  core::RowMatrix m(2, 12);
  for (int trial = 0; trial < 200; ++trial) {
    double expected = 0.0;
    const double w[3] = {1.0, 0.5, 2.0};
    for (int b = 0; b < 3; ++b) {
      const auto p = random_rotation(rng), q = random_rotation(rng);
      put(m, 0, b, p);
      put(m, 1, b, q);
      expected += w[b] * p.angularDistance(q);
    }
    EXPECT_NEAR(pm::posture_distance(m.row(0).data(), m.row(1).data(), 3, w), expected, 1e-12);
  }
}

TEST(PostureDistance, DoesNotDependOnQuaternionSignAndIsExactNearZero) {
  core::RowMatrix m(2, 4);
  const Eigen::Quaterniond p(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond q = p * Eigen::Quaterniond(Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitX()));
  put(m, 0, 0, p);
  put(m, 1, 0, q);
  const double d = pm::posture_distance(m.row(0).data(), m.row(1).data(), 1, nullptr);
  EXPECT_NEAR(d, 1e-9, 1e-15);
  m.row(1) *= -1.0;
  EXPECT_NEAR(pm::posture_distance(m.row(0).data(), m.row(1).data(), 1, nullptr), d, 1e-15);
}

TEST(PreparePostures, NormalisesAndKeepsNeighbouringFramesInOneHemisphere) {
  core::Rng rng(5);
  core::RowMatrix m(50, 8);
  Eigen::Quaterniond q = random_rotation(rng);
  for (int i = 0; i < 50; ++i) {
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
    put(m, i, 0, q);
    put(m, i, 1, q.inverse());
    m.row(i) *= (i % 3 == 0 ? -2.0 : 0.5);  // wrong lengths and flipped signs
  }
  pm::prepare_postures(m, {0, 20});
  for (int i = 0; i < 50; ++i)
    for (int b = 0; b < 2; ++b) {
      EXPECT_NEAR(m.row(i).segment(4 * b, 4).norm(), 1.0, 1e-14);
      if (i == 0 || i == 20)
        EXPECT_GE(m(i, 4 * b), 0.0);
      else
        EXPECT_GT(m.row(i).segment(4 * b, 4).dot(m.row(i - 1).segment(4 * b, 4)), 0.0);
    }
}

TEST(PreparePostures, AZeroQuaternionIsAnErrorNamingFrameAndBone) {
  core::RowMatrix m = core::RowMatrix::Ones(3, 8);
  m.row(2).segment(4, 4).setZero();
  try {
    pm::prepare_postures(m);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidData);
    EXPECT_EQ(e.where().field, "postures[frame 2, bone 1]");
  }
  core::RowMatrix odd(2, 6);
  EXPECT_THROW(pm::prepare_postures(odd), core::Error);
}

TEST(BlendPostures, OneNonzeroWeightGivesExactlyThatFrame) {
  core::Rng rng(7);
  core::RowMatrix m(3, 8);
  for (int i = 0; i < 3; ++i)
    for (int b = 0; b < 2; ++b) put(m, i, b, random_rotation(rng));
  pm::prepare_postures(m);
  std::vector<double> out(8);
  pm::blend_postures(m, {0, 1, 2}, {0.0, 3.0, 0.0}, out.data());
  for (int c = 0; c < 8; ++c) EXPECT_EQ(out[c], m(1, c));
}

TEST(BlendPostures, TwoFramesBlendOnTheArcBetweenThem) {
  core::Rng rng(9);
  core::RowMatrix m(2, 4);
  for (int trial = 0; trial < 100; ++trial) {
    const auto p = random_rotation(rng), q = random_rotation(rng);
    put(m, 0, 0, p);
    put(m, 1, 0, q);
    m.row(1) *= (trial % 2 ? -1.0 : 1.0);  // either sign of the second
    const double total = p.angularDistance(q);
    double last = 0.0;
    for (double t = 0.1; t < 1.0; t += 0.1) {
      std::vector<double> out(4);
      pm::blend_postures(m, {0, 1}, {1.0 - t, t}, out.data());
      const Eigen::Quaterniond r = get(out.data());
      EXPECT_NEAR(r.norm(), 1.0, 1e-14);
      const double from_p = p.angularDistance(r), to_q = r.angularDistance(q);
      EXPECT_NEAR(from_p + to_q, total, 1e-9) << "off the arc at t=" << t;
      EXPECT_GE(from_p, last - 1e-12) << "not monotonic";
      last = from_p;
    }
  }
}

TEST(PostureDistance, TheMatrixFormEqualsThePointerFormAndChecksItsSizes) {
  midimotion::core::RowMatrix a(1, 8), b(1, 8);
  a << 1, 0, 0, 0, 0.6, 0.8, 0, 0;
  b << 0.6, 0, 0.8, 0, 1, 0, 0, 0;
  const std::vector<double> w = {1.0, 2.0};
  EXPECT_EQ(pm::posture_distance(a, b, w), pm::posture_distance(a.data(), b.data(), 2, w.data()));
  EXPECT_EQ(pm::posture_distance(a, b, {}), pm::posture_distance(a.data(), b.data(), 2, nullptr));
  EXPECT_THROW(pm::posture_distance(a, midimotion::core::RowMatrix(1, 4), {}), midimotion::core::Error);
  EXPECT_THROW(pm::posture_distance(a, b, {1.0}), midimotion::core::Error);
}
