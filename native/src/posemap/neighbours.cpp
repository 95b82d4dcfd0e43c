// Exact k-nearest-neighbour search (embed.h): brute force over row blocks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/posemap/embed.h"
#include "midimotion/posemap/postures.h"
#include "parallel.h"

namespace midimotion::posemap {

namespace {

constexpr long kBlock = 64;   // rows per work item

// The k best (distance, index) pairs seen so far, as a max-heap.
struct Best {
  int k;
  std::vector<std::pair<double, long>> heap;
  bool full() const { return static_cast<int>(heap.size()) >= k; }
  long size() const { return static_cast<long>(heap.size()); }
  double worst() const { return heap.front().first; }
  void offer(double d, long index) {
    if (!full()) {
      heap.emplace_back(d, index);
      std::push_heap(heap.begin(), heap.end());
    } else if (std::make_pair(d, index) < heap.front()) {
      std::pop_heap(heap.begin(), heap.end());
      heap.back() = {d, index};
      std::push_heap(heap.begin(), heap.end());
    }
  }
};

void check_k(long frames, int k) {
  if (k < 1 || k >= frames) {
    core::Location where;
    where.field = "EmbedParams.neighbours";
    throw core::Error(core::ErrorKind::kInvalidArgument,
                      "must be in 1.." + std::to_string(std::max(1L, frames - 1)) +
                          " (fewer than the " + std::to_string(frames) + " frames)",
                      where);
  }
}

// Keeps the k pairs (distance, index) of `cand` with the smallest distance,
// ties broken by index, into row `row` of `nb`.
void keep_nearest(std::vector<std::pair<double, long>>& cand, int k, long row, Neighbours& nb) {
  std::partial_sort(cand.begin(), cand.begin() + k, cand.end());
  for (int j = 0; j < k; ++j) {
    nb.distance(row, j) = cand[j].first;
    nb.index(row, j) = cand[j].second;
  }
}

Neighbours make_neighbours(long n, int k) {
  Neighbours nb;
  nb.index.resize(n, k);
  nb.distance.resize(n, k);
  return nb;
}

// The number of bones of `quats` (4 columns w, x, y, z each); throws naming
// "postures" otherwise.
int checked_bone_count(const core::RowMatrix& quats) {
  if (quats.cols() == 0 || quats.cols() % 4 != 0) {
    core::Location where;
    where.field = "postures";
    throw core::Error(core::ErrorKind::kInvalidArgument,
                      "expected 4 columns (w, x, y, z) per bone, got " + std::to_string(quats.cols()), where);
  }
  return static_cast<int>(quats.cols() / 4);
}

struct BoneWeights {
  std::vector<double> w;  // per bone, finite, >= 0
  double sum = 0.0;       // > 0
};

// One weight per bone, all 1 when none are given; throws naming
// "bone_weights" on a wrong count, a negative or non-finite weight or all zero.
BoneWeights checked_bone_weights(const std::vector<double>& bone_weights, int bones) {
  BoneWeights out{std::vector<double>(bones, 1.0), 0.0};
  if (!bone_weights.empty()) {
    if (static_cast<int>(bone_weights.size()) != bones) {
      core::Location where;
      where.field = "bone_weights";
      throw core::Error(core::ErrorKind::kInvalidArgument, "expected one weight per bone", where);
    }
    out.w = bone_weights;
  }
  for (double x : out.w) {
    if (!(x >= 0.0) || !std::isfinite(x)) {
      core::Location where;
      where.field = "bone_weights";
      throw core::Error(core::ErrorKind::kInvalidArgument, "must be finite and >= 0", where);
    }
    out.sum += x;
  }
  if (!(out.sum > 0.0)) {
    core::Location where;
    where.field = "bone_weights";
    throw core::Error(core::ErrorKind::kInvalidArgument, "at least one bone weight must be > 0", where);
  }
  return out;
}

// What every frame's search shares. The chord c = |a - s b| =
// sqrt(2 - 2 |a . b|) bounds the angle, 2 c <= angle, so a frame whose
// partial sum of 2 w c over some bones already exceeds the k-th best
// distance is not a neighbour. The k best start from the frames nearest in
// time (in a take they are near), which makes the bound tight.
struct PostureSearch {
  const core::RowMatrix& quats;  // frames x 4 bones
  const std::vector<double>& w;  // per bone
  int bones = 0, k = 0;
  long n = 0;                        // frames
  std::vector<Eigen::ArrayXf> comp;  // per quaternion column: its values in single precision
  std::vector<int> order;            // bones of weight > 0, heaviest first
  float slack = 0.0f;                // single precision's error in the sum of 2 w c
};

PostureSearch posture_search(const core::RowMatrix& quats, const BoneWeights& weights, int bones, int k) {
  PostureSearch s{quats, weights.w, bones, k, static_cast<long>(quats.rows()), {}, {}, 0.0f};
  const long bones_l = bones;
  s.comp.resize(4 * bones_l);
  for (long c = 0; c < 4 * bones_l; ++c) s.comp[c] = quats.col(c).cast<float>().array();
  const std::vector<double>& w = weights.w;
  s.order.resize(bones);
  std::iota(s.order.begin(), s.order.end(), 0);
  std::sort(s.order.begin(), s.order.end(), [&](int a, int b) { return w[a] > w[b]; });
  while (!s.order.empty() && w[s.order.back()] == 0.0) s.order.pop_back();
  s.slack = static_cast<float>(2e-3 * weights.sum);
  return s;
}

// Into `alive`, the frames outside [lo, hi] whose chord bound, summed bone
// by bone in s.order (all frames vectorised for the first, the survivors
// after), stays within the k-th best distance plus the slack.
void chord_survivors(const PostureSearch& s, const double* qi, long lo, long hi, const Best& best,
                     Eigen::ArrayXf& partial, std::vector<long>& alive) {
  const auto& comp = s.comp;
  partial.setZero();
  alive.clear();
  for (std::size_t o = 0; o < s.order.size(); ++o) {
    const int b = s.order[o];
    const float limit = static_cast<float>(best.worst()) + s.slack;
    const float x0 = static_cast<float>(qi[4 * b]), x1 = static_cast<float>(qi[4 * b + 1]);
    const float x2 = static_cast<float>(qi[4 * b + 2]), x3 = static_cast<float>(qi[4 * b + 3]);
    const float wb = static_cast<float>(2.0 * s.w[b]);
    if (o == 0) {  // every frame, vectorised
      partial = wb * (2.0f - 2.0f * (x0 * comp[4 * b] + x1 * comp[4 * b + 1] + x2 * comp[4 * b + 2] +
                                     x3 * comp[4 * b + 3]).abs()).max(0.0f).sqrt();
      for (long j = 0; j < s.n; ++j)
        if (partial[j] <= limit && (j < lo || j > hi)) alive.push_back(j);
    } else {  // the survivors only
      std::size_t kept = 0;
      for (long j : alive) {
        const float d = x0 * comp[4 * b][j] + x1 * comp[4 * b + 1][j] + x2 * comp[4 * b + 2][j] +
                        x3 * comp[4 * b + 3][j];
        partial[j] += wb * std::sqrt(std::max(0.0f, 2.0f - 2.0f * std::fabs(d)));
        if (partial[j] <= limit) alive[kept++] = j;
      }
      alive.resize(kept);
    }
  }
}

// Row i of `nb`: the k nearest frames to frame i, exact distances.
void nearest_postures(const PostureSearch& s, long i, Eigen::ArrayXf& partial, std::vector<long>& alive,
                      Neighbours& nb) {
  const double* qi = s.quats.row(i).data();
  auto exact = [&](long j) { return posture_distance(qi, s.quats.row(j).data(), s.bones, s.w.data()); };
  Best best{s.k, {}};
  const long lo = std::max(0L, i - s.k), hi = std::min(s.n - 1, i + s.k);
  for (long j = lo; j <= hi; ++j)
    if (j != i) best.offer(exact(j), j);
  chord_survivors(s, qi, lo, hi, best, partial, alive);
  for (long j : alive) best.offer(exact(j), j);
  keep_nearest(best.heap, s.k, i, nb);
}

}  // namespace

Neighbours posture_neighbours(const core::RowMatrix& quats, const std::vector<double>& bone_weights,
                              int k, int threads) {
  const int bones = checked_bone_count(quats);
  const long n = static_cast<long>(quats.rows());
  check_k(n, k);
  const BoneWeights weights = checked_bone_weights(bone_weights, bones);
  const PostureSearch search = posture_search(quats, weights, bones, k);
  Neighbours nb = make_neighbours(n, k);
  detail::parallel_chunks(n, kBlock, detail::thread_count(threads), [&](long begin, long end) {
    Eigen::ArrayXf partial(n);
    std::vector<long> alive;
    for (long i = begin; i < end; ++i) nearest_postures(search, i, partial, alive, nb);
  });
  return nb;
}

Neighbours point_neighbours(const core::RowMatrix& points, int k, int threads) {
  const long n = static_cast<long>(points.rows());
  check_k(n, k);
  if (!points.allFinite()) {
    core::Location where;
    where.field = "points";
    throw core::Error(core::ErrorKind::kInvalidData, "the points are not all finite", where);
  }
  // Squared distances summed a few coordinates at a time: a frame is dropped
  // once its partial sum exceeds the k-th best, which starts from the frames
  // nearest in order (in a take, nearest in time).
  const long dims = static_cast<long>(points.cols());
  std::vector<Eigen::ArrayXd> col(dims);
  for (long d = 0; d < dims; ++d) col[d] = points.col(d).array();
  const long first = std::min<long>(dims, 4);
  Neighbours nb = make_neighbours(n, k);
  detail::parallel_chunks(n, kBlock, detail::thread_count(threads), [&](long begin, long end) {
    Eigen::ArrayXd partial(n);
    std::vector<long> alive;
    for (long i = begin; i < end; ++i) {
      auto exact2 = [&](long j) { return (points.row(i) - points.row(j)).squaredNorm(); };
      Best best{k, {}};
      const long lo = std::max(0L, i - k), hi = std::min(n - 1, i + k);
      for (long j = lo; j <= hi; ++j)
        if (j != i) best.offer(exact2(j), j);
      partial.setZero();
      for (long d = 0; d < first; ++d) partial += (col[d] - points(i, d)).square();
      const double limit = best.worst() * (1.0 + 1e-12);  // rounding of the two summation orders
      alive.clear();
      for (long j = 0; j < n; ++j)
        if (partial[j] <= limit && (j < lo || j > hi)) alive.push_back(j);
      for (long d = first; d < dims && !alive.empty(); ++d) {
        std::size_t kept = 0;
        for (long j : alive) {
          const double t = col[d][j] - points(i, d);
          partial[j] += t * t;
          if (partial[j] <= limit) alive[kept++] = j;
        }
        alive.resize(kept);
      }
      for (long j : alive) best.offer(exact2(j), j);
      for (auto& c : best.heap) c.first = std::sqrt(c.first);
      keep_nearest(best.heap, k, i, nb);
    }
  });
  return nb;
}

int count_components(const Neighbours& nb) {
  const long n = static_cast<long>(nb.frames());
  std::vector<long> parent(n);
  std::iota(parent.begin(), parent.end(), 0L);
  auto find = [&](long x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  int components = static_cast<int>(n);
  for (long i = 0; i < n; ++i)
    for (int j = 0; j < nb.k(); ++j) {
      const long a = find(i), b = find(nb.index(i, j));
      if (a != b) {
        parent[a] = b;
        --components;
      }
    }
  return components;
}

}  // namespace midimotion::posemap
