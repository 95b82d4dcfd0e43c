// Gradient-boosted regression trees (least squares), the peak model of
// LearnParams::peak_model 1 [D, beyond the thesis; issue 10].
//
// Why: trained at the music's onset groups (LearnParams::peak_rows 1), the
// peak model must say from a few hundred groups whether a performer peaks
// on each one. Habits of that kind are thresholds on a few cues (a group
// louder than its context by some amount, a leap of some semitones, a gap
// before the next onset), which a tanh network with weight decay fits
// poorly and a sum of small trees fits directly: on the fidelity benchmark's
// unseen pieces the trees follow the performer's peaks and reach better
// than the network from the same rows and inputs (bench/fidelity/README.md).
//
// The model: F(x) = base + sum over trees of tree(x). base is the targets'
// mean; each tree is grown on the residuals t - F of the trees before it
// (least-squares boosting) and its leaf values are the residuals' mean in
// the leaf times the shrinkage. Decisions [D]:
// - Growth level by level to `depth`: every leaf of the last level whose
//   best split reduces the squared error (by more than 1e-12) splits; a
//   split leaves at least `min_leaf` rows on each side. The best split of a
//   leaf is the largest reduction over all inputs and all thresholds between
//   two consecutive distinct values of the leaf's rows (the first input,
//   then the lowest threshold, on a tie); its threshold lies halfway
//   between the two values, and x <= threshold goes left.
// - Deterministic: no sampling of rows or inputs, no random numbers.
// - Cost: O(n log n) per input once (sorting), then O(depth n inputs) per
//   tree; a few hundred milliseconds for 200 trees on 10,000 rows of 39
//   inputs.
#pragma once

#include <functional>
#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::learn {

// One tree, its nodes in the order they were made: node 0 is the root and
// a split's children come after it (so following them always ends).
struct RegressionTree {
  std::vector<int> feature;       // input column of a split; -1 at a leaf
  std::vector<double> threshold;  // a split: x[feature] <= threshold goes left; 0 at a leaf
  std::vector<int> left, right;   // a split's children (indices > the node's); -1 at a leaf
  std::vector<double> value;      // a leaf's output (the shrinkage applied); 0 at a split

  std::size_t size() const { return feature.size(); }
  // The leaf value for the inputs x (at least as many as the largest feature index + 1).
  double evaluate(const double* x) const;
};

struct TreeEnsemble {
  int inputs = 0;     // input columns; 0 = no ensemble
  double base = 0.0;  // the targets' mean
  std::vector<RegressionTree> trees;

  bool empty() const { return inputs == 0; }
  // F(x) for every row of x (inputs columns); throws core::Error
  // (kInvalidArgument, field "x") for another width.
  core::Vector evaluate(const core::RowMatrix& x) const;
};

struct TreeOptions {
  int rounds = 200;        // trees; >= 1
  int depth = 3;           // levels of splits per tree; >= 1
  double shrinkage = 0.05; // in (0, 1]
  int min_leaf = 20;       // rows on each side of a split; >= 1
};

struct BoostReport {
  int rounds = 0;              // trees grown
  double initial_error = 0.0;  // mean squared error of base alone
  double final_error = 0.0;    // mean squared error of the ensemble
  bool cancelled = false;
};

// progress(trees grown, mean squared error) after each tree; returning false
// stops (report.cancelled) and the ensemble keeps the trees grown so far.
using BoostProgress = std::function<bool(int, double)>;

// Boosts trees on rows x (n x inputs, n >= 1, finite) with targets t (n,
// finite). Throws core::Error(kInvalidArgument) naming the field ("x", "t",
// or the option: "rounds", "depth", "shrinkage", "min_leaf").
TreeEnsemble boost_trees(const core::RowMatrix& x, const core::Vector& t, const TreeOptions& options,
                         const BoostProgress& progress = {}, BoostReport* report = nullptr);

}  // namespace midimotion::learn
