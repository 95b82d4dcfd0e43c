#include "midimotion/posemap/pose_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/posemap/postures.h"

namespace midimotion::posemap {

namespace {

constexpr long kLeaf = 8;

// The k best (distance^2, index) seen so far, as a max-heap on the pair.
struct Best {
  int k;
  std::vector<std::pair<double, long>> heap;
  double worst() const {
    return static_cast<int>(heap.size()) < k ? std::numeric_limits<double>::infinity() : heap.front().first;
  }
  void offer(double d2, long index) {
    if (static_cast<int>(heap.size()) < k) {
      heap.emplace_back(d2, index);
      std::push_heap(heap.begin(), heap.end());
    } else if (std::make_pair(d2, index) < heap.front()) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = {d2, index};
      std::push_heap(heap.begin(), heap.end());
    }
  }
};

}  // namespace

KdTree2::KdTree2(const core::RowMatrix& points) {
  const long n = static_cast<long>(points.rows());
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0L);
  xy_.assign(points.data(), points.data() + 2 * n);  // order_ is the identity for now
  nodes_.reserve(static_cast<std::size_t>(2 * (n / kLeaf + 1)));
  if (n > 0) build(0, n, 0);
  std::vector<double> sorted(2 * n);
  for (long i = 0; i < n; ++i) {
    sorted[2 * i] = points(order_[i], 0);
    sorted[2 * i + 1] = points(order_[i], 1);
  }
  xy_.swap(sorted);
}

int KdTree2::build(long begin, long end, int depth) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end, -1, 0.0, -1, -1});
  if (end - begin <= kLeaf) return id;
  const int axis = depth % 2;
  const long mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](long a, long b) { return xy_[2 * a + axis] < xy_[2 * b + axis]; });
  const double split = xy_[2 * order_[mid] + axis];
  const int left = build(begin, mid, depth + 1);
  const int right = build(mid, end, depth + 1);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

void KdTree2::nearest(double x, double y, int k, std::vector<long>& index, std::vector<double>& dist) const {
  index.clear();
  dist.clear();
  if (order_.empty() || k < 1) return;
  Best best{std::min<int>(k, static_cast<int>(order_.size())), {}};
  // Depth-first, nearer child first; a far child is skipped when the split
  // plane is farther than the k-th best.
  std::vector<std::pair<int, double>> stack{{0, 0.0}};  // node, squared plane distance
  while (!stack.empty()) {
    const auto [id, plane2] = stack.back();
    stack.pop_back();
    if (plane2 > best.worst()) continue;
    const Node& node = nodes_[id];
    if (node.axis < 0) {
      for (long i = node.begin; i < node.end; ++i) {
        const double dx = xy_[2 * i] - x, dy = xy_[2 * i + 1] - y;
        best.offer(dx * dx + dy * dy, order_[i]);
      }
      continue;
    }
    const double delta = (node.axis == 0 ? x : y) - node.split;
    const int near = delta < 0.0 ? node.left : node.right;
    const int far = delta < 0.0 ? node.right : node.left;
    stack.emplace_back(far, delta * delta);
    stack.emplace_back(near, 0.0);
  }
  std::sort(best.heap.begin(), best.heap.end());
  for (const auto& [d2, i] : best.heap) {
    index.push_back(i);
    dist.push_back(std::sqrt(d2));
  }
}

PoseMap::PoseMap(core::RowMatrix points, core::RowMatrix quats)
    : points_(std::move(points)), quats_(std::move(quats)) {
  if (points_.cols() != 2) core::throw_invalid_argument("points", "expected N x 2 map points");
  if (points_.rows() < 1) core::throw_invalid_argument("points", "the map has no frames");
  if (!points_.allFinite()) core::throw_invalid_argument("points", "the map points are not all finite");
  if (quats_.rows() != points_.rows())
    core::throw_invalid_argument("postures",
                                 "expected one posture per map point (" + std::to_string(points_.rows()) + ")");
  if (quats_.cols() % 4 != 0 || quats_.cols() == 0)
    core::throw_invalid_argument("postures", "expected 4 columns per bone");
  for (Eigen::Index i = 0; i < quats_.rows(); ++i)
    for (Eigen::Index b = 0; b < quats_.cols(); b += 4) {
      auto q = quats_.row(i).segment(b, 4);
      const double len = q.norm();
      if (!(len > 1e-12) || !std::isfinite(len))
        core::throw_invalid_argument("postures", "frame " + std::to_string(i) + ", bone " + std::to_string(b / 4) +
                                                     ": the quaternion is zero or not finite");
      if (std::abs(len - 1.0) > 1e-12) q /= len;  // unit input stays bit for bit
    }
  tree_ = KdTree2(points_);
  extent_ = (points_.colwise().maxCoeff() - points_.colwise().minCoeff()).maxCoeff();
}

QueryResult PoseMap::query(double x, double y, int k, double power) const {
  if (k < 1) core::throw_invalid_argument("k", "must be >= 1");
  if (!(power > 0.0) || !std::isfinite(power)) core::throw_invalid_argument("power", "must be a finite number > 0");
  if (!std::isfinite(x) || !std::isfinite(y)) core::throw_invalid_argument("point", "must be finite");
  QueryResult r;
  tree_.nearest(x, y, k, r.frames, r.distance);
  const double on_frame = 1e-12 * std::max(extent_, 1e-300);
  r.weight.assign(r.frames.size(), 0.0);
  double sum = 0.0;
  if (r.distance.front() <= on_frame) {
    for (std::size_t i = 0; i < r.frames.size(); ++i)
      if (r.distance[i] <= on_frame) r.weight[i] = 1.0, sum += 1.0;
  } else {
    for (std::size_t i = 0; i < r.frames.size(); ++i) {
      r.weight[i] = 1.0 / std::pow(r.distance[i], power);
      sum += r.weight[i];
    }
  }
  for (double& w : r.weight) w /= sum;
  return r;
}

std::vector<double> PoseMap::blend(double x, double y, int k, double power) const {
  const QueryResult r = query(x, y, k, power);
  std::vector<double> out(static_cast<std::size_t>(quats_.cols()));
  blend_postures(quats_, r.frames, r.weight, out.data());
  return out;
}

core::RowMatrix to_map_units(const core::RowMatrix& points) {
  if (points.cols() != 2 || !points.allFinite()) core::throw_invalid_argument("points", "expected N x 2 finite map points");
  if (points.rows() == 0) return points;
  const Eigen::RowVector2d lo = points.colwise().minCoeff(), hi = points.colwise().maxCoeff();
  const double span = std::max((hi - lo).maxCoeff(), 1e-300);
  const Eigen::RowVector2d mid = 0.5 * (lo + hi);
  return (points.rowwise() - mid) / span;
}

}  // namespace midimotion::posemap
