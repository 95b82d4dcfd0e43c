#include "midimotion/learn/trees.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::learn {

namespace {

constexpr double kMinGain = 1e-12;

void check(const core::RowMatrix& x, const core::Vector& t, const TreeOptions& o) {
  if (x.rows() < 1 || x.cols() < 1) core::throw_invalid_argument("x", "needs at least one row and one column");
  if (t.size() != x.rows()) core::throw_invalid_argument("t", "must have one target per row of x");
  if (!x.allFinite()) core::throw_invalid_argument("x", "must be finite");
  if (!t.allFinite()) core::throw_invalid_argument("t", "must be finite");
  if (o.rounds < 1 || o.rounds > 100000) core::throw_invalid_argument("rounds", "must be in 1..100000");
  if (o.depth < 1 || o.depth > 16) core::throw_invalid_argument("depth", "must be in 1..16");
  if (!(o.shrinkage > 0.0 && o.shrinkage <= 1.0)) core::throw_invalid_argument("shrinkage", "must be in (0, 1]");
  if (o.min_leaf < 1) core::throw_invalid_argument("min_leaf", "must be >= 1");
}

// Row indices in increasing order of each column (stable: equal values keep row order).
std::vector<std::vector<Eigen::Index>> sorted_columns(const core::RowMatrix& x) {
  std::vector<std::vector<Eigen::Index>> order(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    auto& o = order[static_cast<std::size_t>(j)];
    o.resize(static_cast<std::size_t>(x.rows()));
    std::iota(o.begin(), o.end(), Eigen::Index{0});
    std::stable_sort(o.begin(), o.end(), [&](Eigen::Index a, Eigen::Index b) { return x(a, j) < x(b, j); });
  }
  return order;
}

// A leaf of the level being split: its rows' count and residual sum, and
// the best split found so far.
struct Open {
  long n = 0;
  double sum = 0.0;
  double gain = kMinGain;
  int feature = -1;
  double threshold = 0.0;
  // Scan state of the current column.
  long n_left = 0;
  double sum_left = 0.0;
  double prev = 0.0;
  bool seen = false;
};

// Updates each open leaf's best split with column j (rows in increasing x_j).
void scan_column(const core::RowMatrix& x, const core::Vector& r, Eigen::Index j,
                 const std::vector<Eigen::Index>& order, const std::vector<int>& slot, int min_leaf,
                 std::vector<Open>& open) {
  for (Open& o : open) o.n_left = 0, o.sum_left = 0.0, o.seen = false;
  for (const Eigen::Index i : order) {
    const int s = slot[static_cast<std::size_t>(i)];
    if (s < 0) continue;
    Open& o = open[static_cast<std::size_t>(s)];
    const double v = x(i, j);
    const long n_right = o.n - o.n_left;
    if (o.seen && v > o.prev && o.n_left >= min_leaf && n_right >= min_leaf) {
      const double sr = o.sum - o.sum_left;
      const double gain = o.sum_left * o.sum_left / static_cast<double>(o.n_left) +
                          sr * sr / static_cast<double>(n_right) - o.sum * o.sum / static_cast<double>(o.n);
      if (gain > o.gain) {
        double thr = o.prev + 0.5 * (v - o.prev);
        if (!(thr < v)) thr = o.prev;
        o.gain = gain, o.feature = static_cast<int>(j), o.threshold = thr;
      }
    }
    ++o.n_left, o.sum_left += r(i), o.prev = v, o.seen = true;
  }
}

int add_node(RegressionTree& tree) {
  tree.feature.push_back(-1);
  tree.threshold.push_back(0.0);
  tree.left.push_back(-1);
  tree.right.push_back(-1);
  tree.value.push_back(0.0);
  return static_cast<int>(tree.size()) - 1;
}

// One tree on the residuals r: level by level, every open leaf with a split
// that gains splits. node_of[i] is row i's node throughout.
RegressionTree grow_tree(const core::RowMatrix& x, const core::Vector& r,
                         const std::vector<std::vector<Eigen::Index>>& order, const TreeOptions& o) {
  RegressionTree tree;
  add_node(tree);
  std::vector<int> node_of(static_cast<std::size_t>(x.rows()), 0);
  std::vector<int> level = {0};
  for (int d = 0; d < o.depth && !level.empty(); ++d) {
    std::vector<int> slot(node_of.size(), -1);  // row -> index into `level`, or -1
    std::vector<int> slot_of_node(tree.size(), -1);
    for (std::size_t k = 0; k < level.size(); ++k) slot_of_node[static_cast<std::size_t>(level[k])] = static_cast<int>(k);
    std::vector<Open> open(level.size());
    for (std::size_t i = 0; i < node_of.size(); ++i) {
      const int s = slot_of_node[static_cast<std::size_t>(node_of[i])];
      slot[i] = s;
      if (s >= 0) ++open[static_cast<std::size_t>(s)].n, open[static_cast<std::size_t>(s)].sum += r(static_cast<Eigen::Index>(i));
    }
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      scan_column(x, r, j, order[static_cast<std::size_t>(j)], slot, o.min_leaf, open);
    std::vector<int> next;
    for (std::size_t k = 0; k < level.size(); ++k) {
      if (open[k].feature < 0) continue;
      const auto node = static_cast<std::size_t>(level[k]);
      tree.feature[node] = open[k].feature;
      tree.threshold[node] = open[k].threshold;
      const int l = add_node(tree), rt = add_node(tree);
      tree.left[node] = l, tree.right[node] = rt;
      next.push_back(l), next.push_back(rt);
    }
    for (std::size_t i = 0; i < node_of.size(); ++i) {
      const auto node = static_cast<std::size_t>(node_of[i]);
      if (slot[i] < 0 || tree.feature[node] < 0) continue;
      node_of[i] = x(static_cast<Eigen::Index>(i), tree.feature[node]) <= tree.threshold[node] ? tree.left[node]
                                                                                                : tree.right[node];
    }
    level = std::move(next);
  }
  std::vector<double> sum(tree.size(), 0.0);
  std::vector<long> count(tree.size(), 0);
  for (std::size_t i = 0; i < node_of.size(); ++i)
    sum[static_cast<std::size_t>(node_of[i])] += r(static_cast<Eigen::Index>(i)), ++count[static_cast<std::size_t>(node_of[i])];
  for (std::size_t k = 0; k < tree.size(); ++k)
    if (tree.feature[k] < 0 && count[k] > 0) tree.value[k] = o.shrinkage * sum[k] / static_cast<double>(count[k]);
  return tree;
}

double mean_square(const core::Vector& r) { return r.squaredNorm() / static_cast<double>(r.size()); }

}  // namespace

double RegressionTree::evaluate(const double* x) const {
  std::size_t k = 0;
  while (feature[k] >= 0) k = static_cast<std::size_t>(x[feature[k]] <= threshold[k] ? left[k] : right[k]);
  return value[k];
}

core::Vector TreeEnsemble::evaluate(const core::RowMatrix& x) const {
  if (x.cols() != inputs)
    core::throw_invalid_argument("x", "expected " + std::to_string(inputs) + " columns, got " + std::to_string(x.cols()));
  core::Vector f = core::Vector::Constant(x.rows(), base);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (const RegressionTree& tree : trees) f(i) += tree.evaluate(&x(i, 0));
  return f;
}

TreeEnsemble boost_trees(const core::RowMatrix& x, const core::Vector& t, const TreeOptions& options,
                         const BoostProgress& progress, BoostReport* report) {
  check(x, t, options);
  BoostReport rep;
  TreeEnsemble ens;
  ens.inputs = static_cast<int>(x.cols());
  ens.base = t.mean();
  const auto order = sorted_columns(x);
  core::Vector r = t.array() - ens.base;
  rep.initial_error = rep.final_error = mean_square(r);
  for (int m = 0; m < options.rounds; ++m) {
    ens.trees.push_back(grow_tree(x, r, order, options));
    const RegressionTree& tree = ens.trees.back();
    for (Eigen::Index i = 0; i < x.rows(); ++i) r(i) -= tree.evaluate(&x(i, 0));
    rep.rounds = m + 1;
    rep.final_error = mean_square(r);
    if (progress && !progress(rep.rounds, rep.final_error)) {
      rep.cancelled = true;
      break;
    }
  }
  if (report != nullptr) *report = rep;
  return ens;
}

}  // namespace midimotion::learn
