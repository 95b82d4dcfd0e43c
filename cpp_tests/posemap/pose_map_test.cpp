// The pose map's query (posemap/pose_map.h): the kd-tree equals brute force,
// the weights are the documented inverse distances, k = 1 on a frame is
// that frame.
#include "midimotion/posemap/pose_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "midimotion/core/error.h"
#include "posemap_test_util.h"

namespace pm = midimotion::posemap;
using namespace posemap_test;

namespace {
pm::PoseMap random_map(int n, std::uint64_t seed) {
  core::Rng rng(seed);
  core::RowMatrix pts(n, 2), quats(n, 8);
  for (int i = 0; i < n; ++i) {
    pts.row(i) << rng.normal(), 3.0 * rng.uniform();
    for (int b = 0; b < 2; ++b) {
      const auto q = random_rotation(rng);
      quats.row(i).segment(4 * b, 4) << q.w(), q.x(), q.y(), q.z();
    }
  }
  return pm::PoseMap(pts, quats);
}
}  // namespace

TEST(KdTree2, NearestEqualBruteForce) {
  const pm::PoseMap map = random_map(5000, 3);
  core::Rng rng(4);
  for (int trial = 0; trial < 300; ++trial) {
    const double x = rng.uniform(-3, 3), y = rng.uniform(-1, 4);
    const int k = 1 + static_cast<int>(rng.below(20));
    const pm::QueryResult r = map.query(x, y, k);
    std::vector<std::pair<double, long>> all;
    for (long i = 0; i < 5000; ++i)
      all.emplace_back(std::hypot(map.points()(i, 0) - x, map.points()(i, 1) - y), i);
    std::sort(all.begin(), all.end());
    ASSERT_EQ(static_cast<int>(r.frames.size()), k);
    for (int j = 0; j < k; ++j) {
      EXPECT_EQ(r.frames[j], all[j].second);
      EXPECT_NEAR(r.distance[j], all[j].first, 1e-12);
    }
  }
}

TEST(PoseMapQuery, WeightsAreNormalisedInverseDistances) {
  const pm::PoseMap map = random_map(200, 5);
  const pm::QueryResult r = map.query(0.1, 1.2, 6, 1.0);
  double sum = 0.0;
  for (double d : r.distance) sum += 1.0 / d;
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(r.weight[j], 1.0 / r.distance[j] / sum, 1e-14);
  const pm::QueryResult r2 = map.query(0.1, 1.2, 6, 2.0);
  sum = 0.0;
  for (double d : r2.distance) sum += 1.0 / (d * d);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(r2.weight[j], 1.0 / (r2.distance[j] * r2.distance[j]) / sum, 1e-14);
}

TEST(PoseMapQuery, AtAnEmbeddedFrameAnyKGivesExactlyThatFrame) {
  const pm::PoseMap map = random_map(300, 6);
  for (long i : {0L, 17L, 299L})
    for (int k : {1, 5}) {
      const std::vector<double> q = map.blend(map.points()(i, 0), map.points()(i, 1), k);
      for (int c = 0; c < 8; ++c) EXPECT_EQ(q[c], map.postures()(i, c));
    }
}

TEST(PoseMapQuery, KLargerThanTheMapIsClampedAndBadInputIsRefused) {
  const pm::PoseMap map = random_map(4, 7);
  EXPECT_EQ(map.query(0.0, 0.0, 10).frames.size(), 4u);
  EXPECT_THROW(map.query(0.0, 0.0, 0), core::Error);
  EXPECT_THROW(map.query(std::nan(""), 0.0, 1), core::Error);
  EXPECT_THROW(pm::PoseMap(core::RowMatrix::Zero(3, 2), core::RowMatrix::Ones(2, 4)), core::Error);
  EXPECT_THROW(pm::PoseMap(core::RowMatrix::Zero(3, 2), core::RowMatrix::Zero(3, 4)), core::Error);
}

TEST(MapUnits, CentredWithTheLargerSideSpanningOneAndTheShapeKept) {
  core::RowMatrix p(4, 2);
  p << 2, 10, 6, 11, 4, 12, 3, 10.5;  // box x [2, 6], y [10, 12]
  const core::RowMatrix u = pm::to_map_units(p);
  EXPECT_DOUBLE_EQ(u.col(0).maxCoeff() - u.col(0).minCoeff(), 1.0);
  EXPECT_DOUBLE_EQ(u.col(1).maxCoeff() - u.col(1).minCoeff(), 0.5);
  EXPECT_DOUBLE_EQ(u.col(0).maxCoeff() + u.col(0).minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(u.col(1).maxCoeff() + u.col(1).minCoeff(), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(u(i, 0) * 4.0 + 4.0, p(i, 0), 1e-12);  // one scale for both
  core::RowMatrix same = core::RowMatrix::Constant(3, 2, 7.0);
  EXPECT_TRUE(pm::to_map_units(same).isZero());
  core::RowMatrix bad = p;
  bad(1, 1) = std::nan("");
  EXPECT_THROW(pm::to_map_units(bad), core::Error);
  EXPECT_THROW(pm::to_map_units(core::RowMatrix::Zero(3, 3)), core::Error);
}
