// Gradient-boosted regression trees (learn/trees.h): the best split against
// an exhaustive search, a threshold rule learned and carried to new rows,
// the training error over rounds, and errors naming the field.
#include "midimotion/learn/trees.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"
#include "test_util.h"

namespace midimotion::learn {
namespace {

core::RowMatrix uniform_rows(Eigen::Index n, Eigen::Index cols, std::uint64_t seed) {
  core::Rng rng(seed);
  core::RowMatrix x(n, cols);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.uniform(0, 1);
  return x;
}

// The rule of a performer who peaks on loud groups that are not followed by a louder one.
core::Vector rule(const core::RowMatrix& x) {
  core::Vector t(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) t(i) = x(i, 0) > 0.3 && x(i, 2) < 0.5 ? 0.8 : 0.1;
  return t;
}

TEST(BoostTrees, OneSplitIsTheBestOfAnExhaustiveSearch) {
  const core::RowMatrix x = uniform_rows(60, 3, 5);
  core::Rng rng(6);
  core::Vector t(60);
  for (Eigen::Index i = 0; i < 60; ++i) t(i) = rng.uniform(0, 1) + (x(i, 1) > 0.6 ? 0.5 : 0.0);
  TreeOptions o;
  o.rounds = 1, o.depth = 1, o.shrinkage = 1.0, o.min_leaf = 5;
  const TreeEnsemble e = boost_trees(x, t, o);
  // Every input, every cut between two consecutive distinct values leaving
  // at least 5 rows a side: the smallest sum of squares about the two means.
  double best = std::numeric_limits<double>::infinity(), best_thr = 0, best_left = 0, best_right = 0;
  int best_j = -1;
  for (int j = 0; j < 3; ++j) {
    std::vector<double> v;
    for (Eigen::Index i = 0; i < 60; ++i) v.push_back(x(i, j));
    std::sort(v.begin(), v.end());
    for (std::size_t c = 5; c + 5 <= v.size(); ++c) {
      if (!(v[c - 1] < v[c])) continue;
      const double thr = 0.5 * (v[c - 1] + v[c]);
      double sl = 0, sr = 0, nl = 0, nr = 0;
      for (Eigen::Index i = 0; i < 60; ++i) (x(i, j) <= thr ? (sl += t(i), nl += 1) : (sr += t(i), nr += 1));
      double sse = 0;
      for (Eigen::Index i = 0; i < 60; ++i) {
        const double m = x(i, j) <= thr ? sl / nl : sr / nr;
        sse += (t(i) - m) * (t(i) - m);
      }
      if (sse < best - 1e-12) best = sse, best_j = j, best_thr = thr, best_left = sl / nl, best_right = sr / nr;
    }
  }
  ASSERT_EQ(e.trees.size(), 1u);
  const RegressionTree& tree = e.trees[0];
  ASSERT_EQ(tree.size(), 3u);
  EXPECT_EQ(tree.feature[0], best_j);
  EXPECT_EQ(best_j, 1);  // the input the targets step on
  EXPECT_NEAR(tree.threshold[0], best_thr, 1e-12);
  EXPECT_NEAR(e.base, t.mean(), 1e-12);
  EXPECT_NEAR(tree.value[static_cast<std::size_t>(tree.left[0])], best_left - t.mean(), 1e-12);
  EXPECT_NEAR(tree.value[static_cast<std::size_t>(tree.right[0])], best_right - t.mean(), 1e-12);
}

TEST(BoostTrees, LearnsAThresholdRuleThatHoldsOnNewRowsAndEveryLeafHasMinLeafRows) {
  const core::RowMatrix x = uniform_rows(400, 4, 1);
  const core::Vector t = rule(x);
  TreeOptions o;
  o.rounds = 150, o.depth = 3, o.shrinkage = 0.1, o.min_leaf = 10;
  const TreeEnsemble e = boost_trees(x, t, o);
  EXPECT_LT((e.evaluate(x) - t).cwiseAbs().maxCoeff(), 0.05);
  const core::RowMatrix fresh = uniform_rows(400, 4, 2);
  const core::Vector err = (e.evaluate(fresh) - rule(fresh)).cwiseAbs();
  EXPECT_GT((err.array() < 0.1).cast<double>().mean(), 0.95);
  for (const RegressionTree& tree : e.trees) {
    std::vector<int> rows(tree.size(), 0);
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      std::size_t k = 0;
      while (tree.feature[k] >= 0) k = static_cast<std::size_t>(x(i, tree.feature[k]) <= tree.threshold[k] ? tree.left[k] : tree.right[k]);
      ++rows[k];
    }
    for (std::size_t k = 0; k < tree.size(); ++k) {
      if (tree.feature[k] >= 0) {
        EXPECT_GT(tree.left[k], static_cast<int>(k));  // children after their parent
        EXPECT_GT(tree.right[k], static_cast<int>(k));
      } else {
        EXPECT_GE(rows[k], 10);
      }
    }
  }
}

TEST(BoostTrees, TrainingErrorNeverRisesAndProgressCanStop) {
  const core::RowMatrix x = uniform_rows(200, 3, 3);
  const core::Vector t = rule(x);
  std::vector<double> errors;
  BoostReport rep;
  const TreeEnsemble e = boost_trees(x, t, TreeOptions{}, [&](int done, double error) {
    errors.push_back(error);
    return done < 5;
  }, &rep);
  EXPECT_EQ(e.trees.size(), 5u);
  EXPECT_EQ(rep.rounds, 5);
  EXPECT_TRUE(rep.cancelled);
  EXPECT_NEAR(rep.initial_error, (t.array() - t.mean()).square().mean(), 1e-12);
  for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LE(errors[k], errors[k - 1]);
  EXPECT_LT(rep.final_error, rep.initial_error);
  EXPECT_NEAR(rep.final_error, (e.evaluate(x) - t).squaredNorm() / 200.0, 1e-12);
}

TEST(BoostTrees, ConstantTargetsGiveLeavesOnlyAndTheMean) {
  const core::RowMatrix x = uniform_rows(50, 2, 4);
  const TreeEnsemble e = boost_trees(x, core::Vector::Constant(50, 0.25), TreeOptions{});
  for (const RegressionTree& tree : e.trees) EXPECT_EQ(tree.size(), 1u);
  EXPECT_EQ(e.evaluate(x), core::Vector::Constant(50, 0.25));
}

std::string field_of(const std::function<void()>& f) {
  const core::Error e = testing::thrown_error(f);
  EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
  return e.where().field;
}

TEST(BoostTrees, RefusesBadInputNamingTheField) {
  const core::RowMatrix x = uniform_rows(30, 2, 5);
  const core::Vector t = core::Vector::Zero(30);
  EXPECT_EQ(field_of([&] { boost_trees(x, core::Vector::Zero(29), {}); }), "t");
  core::RowMatrix bad = x;
  bad(3, 1) = NAN;
  EXPECT_EQ(field_of([&] { boost_trees(bad, t, {}); }), "x");
  core::Vector bad_t = t;
  bad_t(0) = INFINITY;
  EXPECT_EQ(field_of([&] { boost_trees(x, bad_t, {}); }), "t");
  EXPECT_EQ(field_of([&] { boost_trees(core::RowMatrix(0, 2), core::Vector(0), {}); }), "x");
  TreeOptions o;
  o.rounds = 0;
  EXPECT_EQ(field_of([&] { boost_trees(x, t, o); }), "rounds");
  o = {}, o.depth = 0;
  EXPECT_EQ(field_of([&] { boost_trees(x, t, o); }), "depth");
  o = {}, o.shrinkage = 0.0;
  EXPECT_EQ(field_of([&] { boost_trees(x, t, o); }), "shrinkage");
  o = {}, o.min_leaf = 0;
  EXPECT_EQ(field_of([&] { boost_trees(x, t, o); }), "min_leaf");
  const TreeEnsemble e = boost_trees(x, t, {});
  EXPECT_EQ(field_of([&] { e.evaluate(uniform_rows(3, 3, 1)); }), "x");
}

}  // namespace
}  // namespace midimotion::learn
