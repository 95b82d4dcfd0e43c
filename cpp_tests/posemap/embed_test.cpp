// Embeddings (posemap/embed.h): exact neighbours against brute force, the
// swiss roll unrolled, landmarks close to exact Isomap, disconnected graphs
// reported, parameters checked.
#include "midimotion/posemap/embed.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "midimotion/core/error.h"
#include "midimotion/posemap/postures.h"
#include "posemap_test_util.h"

namespace pm = midimotion::posemap;
using namespace posemap_test;

namespace {

core::RowMatrix random_postures(int n, int bones, std::uint64_t seed) {
  core::Rng rng(seed);
  core::RowMatrix m(n, 4 * bones);
  std::vector<Eigen::Quaterniond> q(bones);
  for (auto& x : q) x = random_rotation(rng);
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < bones; ++b) {  // a random walk, so frames have near neighbours
      const Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
      q[b] = q[b] * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 + 0.1 * rng.uniform(), axis.normalized()));
      m.row(i).segment(4 * b, 4) << q[b].w(), q[b].x(), q[b].y(), q[b].z();
    }
  pm::prepare_postures(m);
  return m;
}

core::RowMatrix scattered_postures(int n, int bones, std::uint64_t seed) {
  core::Rng rng(seed);
  core::RowMatrix m(n, 4 * bones);
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < bones; ++b) {
      const auto q = random_rotation(rng);
      m.row(i).segment(4 * b, 4) << q.w(), q.x(), q.y(), q.z();
    }
  pm::prepare_postures(m);
  return m;
}

void expect_brute_force_neighbours(const core::RowMatrix& m, const std::vector<double>& w, int k) {
  const pm::Neighbours nb = pm::posture_neighbours(m, w, k, 2);
  for (int i = 0; i < 300; ++i) {
    std::vector<std::pair<double, long>> all;
    for (int j = 0; j < 300; ++j) {
      if (j == i) continue;
      double d = 0.0;
      for (int b = 0; b < m.cols() / 4; ++b) {
        const Eigen::Quaterniond p(m(i, 4 * b), m(i, 4 * b + 1), m(i, 4 * b + 2), m(i, 4 * b + 3));
        const Eigen::Quaterniond q(m(j, 4 * b), m(j, 4 * b + 1), m(j, 4 * b + 2), m(j, 4 * b + 3));
        d += (w.empty() ? 1.0 : w[b]) * p.angularDistance(q);
      }
      all.emplace_back(d, j);
    }
    std::sort(all.begin(), all.end());
    for (int j = 0; j < k; ++j) {
      EXPECT_EQ(nb.index(i, j), all[j].second) << "frame " << i;
      EXPECT_NEAR(nb.distance(i, j), all[j].first, 1e-9);
    }
  }
}

}  // namespace

TEST(PostureNeighbours, EqualBruteForceUnderThePostureDistance) {
  // A walk (near frames near in time) and scattered postures (no such luck).
  expect_brute_force_neighbours(random_postures(300, 3, 11), {1.0, 0.3, 2.0}, 7);
  expect_brute_force_neighbours(scattered_postures(300, 3, 12), {1.0, 0.0, 2.0}, 5);
  expect_brute_force_neighbours(scattered_postures(300, 2, 13), {}, 9);
}

TEST(PointNeighbours, EqualBruteForceUnderEuclideanDistance) {
  core::RowMatrix pts, truth;
  swiss_roll(400, 2, pts, truth);
  const pm::Neighbours nb = pm::point_neighbours(pts, 5, 2);
  for (int i = 0; i < 400; ++i) {
    std::vector<std::pair<double, long>> all;
    for (int j = 0; j < 400; ++j)
      if (j != i) all.emplace_back((pts.row(i) - pts.row(j)).norm(), j);
    std::sort(all.begin(), all.end());
    for (int j = 0; j < 5; ++j) EXPECT_EQ(nb.index(i, j), all[j].second);
  }
}

TEST(Isomap, UnrollsTheSwissRoll) {
  core::RowMatrix pts, truth;
  swiss_roll(1000, 4, pts, truth);
  pm::EmbedParams p;
  p.neighbours = 10;
  const core::RowMatrix y = pm::embed_points(pts, p);
  EXPECT_LT(procrustes(truth, y), 0.005);
}

TEST(Isomap, LandmarksStayCloseToExactIsomap) {
  core::RowMatrix pts, truth;
  swiss_roll(1000, 6, pts, truth);
  pm::EmbedParams p;
  p.landmarks = 0;
  const core::RowMatrix exact = pm::embed_points(pts, p);
  p.landmarks = 200;
  const core::RowMatrix approx = pm::embed_points(pts, p);
  EXPECT_LT(procrustes(exact, approx), 1e-3);
}

TEST(Lle, UnrollsTheSwissRollAndGivesUnitEigenvectors) {
  core::RowMatrix pts, truth;
  swiss_roll(1000, 8, pts, truth);
  pm::EmbedParams p;
  p.method = static_cast<int>(pm::Method::kLle);
  p.neighbours = 12;
  const core::RowMatrix y = pm::embed_points(pts, p);
  EXPECT_NEAR(y.col(0).norm(), 1.0, 1e-9);
  EXPECT_NEAR(y.col(1).norm(), 1.0, 1e-9);
  EXPECT_NEAR(y.col(0).dot(y.col(1)), 0.0, 1e-9);
  EXPECT_NEAR(y.col(0).sum(), 0.0, 1e-9);  // orthogonal to the constant vector
  // LLE's map is not isometric; its first coordinate still orders the roll.
  std::vector<std::pair<double, double>> order;
  for (int i = 0; i < 1000; ++i) order.emplace_back(truth(i, 0), y(i, 0));
  double corr = 0.0;
  {
    Eigen::VectorXd a = truth.col(0), b = y.col(0);
    a.array() -= a.mean();
    b.array() -= b.mean();
    corr = std::abs(a.dot(b)) / (a.norm() * b.norm());
  }
  const double corr2 = [&] {
    Eigen::VectorXd a = truth.col(0), b = y.col(1);
    a.array() -= a.mean();
    b.array() -= b.mean();
    return std::abs(a.dot(b)) / (a.norm() * b.norm());
  }();
  EXPECT_GT(std::max(corr, corr2), 0.9);
}

TEST(EmbedPostures, AWalkOfPosturesEmbedsWithoutNaN) {
  const core::RowMatrix m = random_postures(600, 4, 13);
  for (int method = 0; method < 2; ++method) {
    pm::EmbedParams p;
    p.method = method;
    p.landmarks = 100;
    const core::RowMatrix y = pm::embed_postures(m, {}, p);
    EXPECT_EQ(y.rows(), 600);
    EXPECT_TRUE(y.allFinite());
  }
}

TEST(Embed, ADisconnectedGraphIsReportedWithItsComponentCount) {
  core::RowMatrix pts(90, 2);
  core::Rng rng(1);
  for (int i = 0; i < 90; ++i) pts.row(i) << 1000.0 * (i % 3) + rng.uniform(), rng.uniform();
  for (int method = 0; method < 2; ++method) {
    pm::EmbedParams p;
    p.method = method;
    p.neighbours = 5;
    try {
      pm::embed_points(pts, p);
      FAIL() << "no error";
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidData);
      EXPECT_NE(std::string(e.what()).find("has 3 separate components"), std::string::npos) << e.what();
    }
  }
}

TEST(Embed, ProgressCoversThePhasesAndCancels) {
  core::RowMatrix pts, truth;
  swiss_roll(300, 1, pts, truth);
  std::vector<long> steps;
  pm::embed_points(pts, {}, [&](long s, long total, double) {
    EXPECT_EQ(total, 1000);
    steps.push_back(s);
    return true;
  });
  ASSERT_FALSE(steps.empty());
  EXPECT_TRUE(std::is_sorted(steps.begin(), steps.end()));
  EXPECT_EQ(steps.back(), 1000);
  try {
    pm::embed_points(pts, {}, [](long, long, double) { return false; });
    FAIL() << "not cancelled";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kCancelled);
  }
}

TEST(EmbedParams, EachRuleNamesItsField) {
  auto field_of = [](pm::EmbedParams p) {
    try {
      p.validate();
    } catch (const core::Error& e) {
      return e.where().field;
    }
    return std::string();
  };
  pm::EmbedParams p;
  EXPECT_EQ(field_of(p), "");
  p.method = 2;
  EXPECT_EQ(field_of(p), "EmbedParams.method");
  p = {};
  p.neighbours = 0;
  EXPECT_EQ(field_of(p), "EmbedParams.neighbours");
  p = {};
  p.landmarks = 2;
  EXPECT_EQ(field_of(p), "EmbedParams.landmarks");
  p = {};
  p.regularisation = 0.0;
  EXPECT_EQ(field_of(p), "EmbedParams.regularisation");
  p = {};
  p.tolerance = 0.5;
  EXPECT_EQ(field_of(p), "EmbedParams.tolerance");
  p = {};
  p.max_iterations = 0;
  EXPECT_EQ(field_of(p), "EmbedParams.max_iterations");
  p = {};
  p.threads = -1;
  EXPECT_EQ(field_of(p), "EmbedParams.threads");
  core::RowMatrix pts, truth;
  swiss_roll(20, 1, pts, truth);
  p = {};
  p.neighbours = 20;
  EXPECT_THROW(pm::embed_points(pts, p), core::Error);  // k must be below the frame count
}
