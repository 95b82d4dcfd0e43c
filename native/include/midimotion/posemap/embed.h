// 2-D embeddings of postures (or of plain points): Isomap and Locally Linear
// Embedding (thesis B.3, SPEC 6).
//
// Both start from the k-nearest-neighbour graph: for postures under the
// distance of postures.h, for plain points (N x D) under the Euclidean
// distance. The neighbour search is exact, by brute force on `threads`
// threads. For postures it is pruned: the chord c = |a - s b| of each bone
// bounds its angle from below (2 c <= angle), the k best start from the
// frames nearest in time, and a frame is dropped as soon as its partial sum
// of 2 w c over the bones exceeds the k-th best distance; only the few left
// get the exact angles (20,000 frames of 6 bones: about a second). Points
// are pruned the same way, by partial sums of squared coordinate
// differences.
//
// Isomap: geodesic distances are shortest paths in the symmetrised graph
// (an edge when either frame is among the other's neighbours); classical MDS
// of their squares gives the coordinates: the top two eigenvectors of
// B = -1/2 J D^2 J, scaled by the square roots of their eigenvalues (as
// scikit-learn's Isomap).
// [D] Landmarks. With more frames than `landmarks`, Landmark Isomap (de Silva
//     and Tenenbaum 2003): shortest paths only from `landmarks` frames chosen
//     farthest-point first (each the frame farthest along the graph from
//     those already chosen; the first drawn with `seed`), classical MDS of
//     the landmarks, and every frame placed by distance-based triangulation,
//     y = -1/2 L# (delta - mean delta). Cost O(landmarks N k log N) and a
//     landmarks x N matrix instead of O(N^2 k log N) and N x N. With
//     N <= landmarks (or landmarks = 0) it is exact Isomap. Measured on a CMU
//     clip (562 frames, seeds 1 and 2): Procrustes disparity from exact
//     Isomap 0.016 to 0.031 with 100 or 200 farthest-point landmarks, 0.008
//     to 0.11 with as many random ones (a wrong axis is about 0.5).
//
// LLE: reconstruction weights per frame, min |x_i - sum_j w_j x_j|^2 with
// sum w = 1, regularised by adding `regularisation * trace(C)` to the local
// Gram matrix C (as scikit-learn); coordinates are the eigenvectors of the
// sparse M = (I - W)^T (I - W) for its 2nd and 3rd smallest eigenvalues
// (the smallest is the constant vector), unit length (as scikit-learn).
// [D] Solver. M + sigma I (sigma = 1e-10 mean diag M) is factorised once
//     (sparse LDL^T); block inverse iteration with Rayleigh-Ritz, the constant
//     vector projected out, runs until both residuals |M v - lambda v| fall
//     below `tolerance` times the largest diagonal entry. Exact up to that
//     tolerance; no landmarks are needed (M has about k^2 entries per row).
// [D] LLE on postures. The local coordinates are the quaternion components,
//     each neighbour's quaternion flipped into the hemisphere of the centre
//     frame's, each bone scaled by sqrt(weight); neighbours are found under
//     the posture distance.
//
// Errors: a neighbour graph with more than one connected component throws
// core::Error(kInvalidData) saying how many components (more neighbours,
// or fewer separate Actions, join them); invalid parameters kInvalidArgument
// naming the field; a cancelled progress callback kCancelled. No NaN is ever
// returned: a degenerate spectrum (fewer than two positive MDS eigenvalues)
// throws kInvalidData.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "midimotion/core/progress.h"
#include "midimotion/core/types.h"

namespace midimotion::posemap {

enum class Method : int { kIsomap = 0, kLle = 1 };
const char* method_name(Method m);              // "isomap", "lle"
Method method_from_name(const std::string& s);  // throws kInvalidArgument

struct EmbedParams {
  int method = static_cast<int>(Method::kIsomap);  // a Method value
  int neighbours = 10;           // k of the neighbour graph; 1 <= k < frames (LLE: k >= 3)
  int landmarks = 500;           // Isomap landmarks; 0 = exact; else >= 3
  double regularisation = 1e-3;  // LLE: added to C's diagonal times trace(C); > 0
  double tolerance = 1e-9;       // LLE eigen-solver residual (relative); in (0, 1e-2]
  int max_iterations = 500;      // LLE inverse iterations; >= 1
  std::uint64_t seed = 1;        // first landmark; LLE's starting vectors
  int threads = 0;               // worker threads; 0 = hardware threads

  template <class V>
  void visit(V&& v) {
    v("method", method);
    v("neighbours", neighbours);
    v("landmarks", landmarks);
    v("regularisation", regularisation);
    v("tolerance", tolerance);
    v("max_iterations", max_iterations);
    v("seed", seed);
    v("threads", threads);
  }
  void validate() const;
};

// The k nearest other frames of every frame: N x k, ascending distance.
struct Neighbours {
  Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> index;
  core::RowMatrix distance;
  Eigen::Index frames() const { return index.rows(); }
  int k() const { return static_cast<int>(index.cols()); }
};

// Exact k nearest neighbours of postures (N x 4B, prepared) or of points.
// `bone_weights`: B values >= 0, or empty for all 1.
Neighbours posture_neighbours(const core::RowMatrix& quats, const std::vector<double>& bone_weights,
                              int k, int threads);
Neighbours point_neighbours(const core::RowMatrix& points, int k, int threads);

// Number of connected components of the symmetrised neighbour graph.
int count_components(const Neighbours& nb);

// The embeddings: N x 2. `progress` gets (step, 1000, phase) with phase
// 0 = neighbours, 1 = geodesics or weights, 2 = eigenvectors, 3 = placing.
core::RowMatrix embed_points(const core::RowMatrix& points, const EmbedParams& params,
                             const core::ProgressFn& progress = {});
core::RowMatrix embed_postures(const core::RowMatrix& quats, const std::vector<double>& bone_weights,
                               const EmbedParams& params, const core::ProgressFn& progress = {});

}  // namespace midimotion::posemap
