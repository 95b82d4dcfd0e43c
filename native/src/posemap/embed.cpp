// Isomap (with landmarks) and LLE over a neighbour graph (embed.h).
#include "midimotion/posemap/embed.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"
#include "parallel.h"

namespace midimotion::posemap {

namespace {

[[noreturn]] void bad_data(const std::string& what) {
  throw core::Error(core::ErrorKind::kInvalidData, what);
}

void require_connected(const Neighbours& nb) {
  const int c = count_components(nb);
  if (c > 1)
    bad_data("the neighbour graph of " + std::to_string(nb.frames()) + " frames has " + std::to_string(c) +
             " separate components, so they cannot share one map; raise the neighbours (now " +
             std::to_string(nb.k()) + ") or leave out the postures that stand apart");
}

// Symmetrised neighbour graph in compressed rows (an edge when either end
// lists the other), each edge with its distance.
struct Graph {
  std::vector<long> start;  // N + 1
  std::vector<long> to;
  std::vector<double> length;
};

Graph symmetric_graph(const Neighbours& nb) {
  const long n = static_cast<long>(nb.frames());
  std::vector<std::vector<std::pair<long, double>>> adj(n);
  for (long i = 0; i < n; ++i)
    for (int j = 0; j < nb.k(); ++j) {
      adj[i].emplace_back(nb.index(i, j), nb.distance(i, j));
      adj[nb.index(i, j)].emplace_back(i, nb.distance(i, j));
    }
  Graph g;
  g.start.assign(1, 0);
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    for (std::size_t e = 0; e < a.size(); ++e) {
      if (e > 0 && a[e].first == a[e - 1].first) continue;  // the shorter copy came first
      g.to.push_back(a[e].first);
      g.length.push_back(a[e].second);
    }
    g.start.push_back(static_cast<long>(g.to.size()));
  }
  return g;
}

// Shortest path lengths from `source` to every frame (Dijkstra).
void geodesics_from(const Graph& g, long source, double* out) {
  const long n = static_cast<long>(g.start.size()) - 1;
  std::fill(out, out + n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  out[source] = 0.0;
  heap.emplace(0.0, source);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > out[v]) continue;
    for (long e = g.start[v]; e < g.start[v + 1]; ++e) {
      const double nd = d + g.length[e];
      if (nd < out[g.to[e]]) {
        out[g.to[e]] = nd;
        heap.emplace(nd, g.to[e]);
      }
    }
  }
}

// The two algebraically largest eigenpairs of a symmetric matrix.
// [D] MDS eigenvectors. Up to 600 rows: a dense decomposition. Above:
//     subspace iteration on 16 vectors with Rayleigh-Ritz, taking the two
//     largest Ritz values, until both residuals fall below 1e-10 |lambda_1|
//     (the large negative eigenvalues of non-Euclidean geodesics are kept in
//     the subspace, not mistaken for the top); a run that does not converge
//     in 500 iterations falls back to the dense decomposition.
struct TopTwo {
  Eigen::Vector2d values;
  Eigen::MatrixXd vectors;  // n x 2
};

TopTwo top_two_dense(const Eigen::MatrixXd& b) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b);
  if (eig.info() != Eigen::Success) bad_data("the MDS eigen-decomposition failed");
  const long m = b.rows();
  TopTwo t;
  t.values << eig.eigenvalues()(m - 1), eig.eigenvalues()(m - 2);
  t.vectors.resize(m, 2);
  t.vectors.col(0) = eig.eigenvectors().col(m - 1);
  t.vectors.col(1) = eig.eigenvectors().col(m - 2);
  return t;
}

TopTwo top_two_eigenpairs(const Eigen::MatrixXd& b, std::uint64_t seed) {
  const long n = b.rows();
  if (n <= 600) return top_two_dense(b);
  const int p = 16;
  core::Rng rng(seed);
  Eigen::MatrixXd v(n, p);
  for (long i = 0; i < n; ++i)
    for (int c = 0; c < p; ++c) v(i, c) = rng.normal();
  auto orthonormal = [&](Eigen::MatrixXd& x) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
    x = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  };
  orthonormal(v);
  for (int it = 0; it < 500; ++it) {
    const Eigen::MatrixXd w = b * v;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(v.transpose() * w);
    const Eigen::VectorXd& theta = ritz.eigenvalues();  // ascending: the top two are last
    TopTwo t;
    t.values << theta(p - 1), theta(p - 2);
    t.vectors = v * ritz.eigenvectors().rightCols(2).rowwise().reverse();
    const Eigen::MatrixXd bw = w * ritz.eigenvectors().rightCols(2).rowwise().reverse();
    const double r0 = (bw.col(0) - t.values(0) * t.vectors.col(0)).norm();
    const double r1 = (bw.col(1) - t.values(1) * t.vectors.col(1)).norm();
    if (std::max(r0, r1) <= 1e-10 * std::abs(t.values(0))) return t;
    v = w;
    orthonormal(v);
  }
  return top_two_dense(b);
}

core::RowMatrix isomap(const Neighbours& nb, const EmbedParams& p, detail::Progress& progress) {
  require_connected(nb);
  const long n = static_cast<long>(nb.frames());
  const Graph g = symmetric_graph(nb);
  // [D] Landmarks: all frames, or farthest-point landmarks (each next one the
  // frame farthest along the graph from those chosen, the first drawn with
  // the seed), which cover the map evenly where random ones may leave holes.
  const bool exact = p.landmarks == 0 || n <= p.landmarks;
  const long m = exact ? n : p.landmarks;
  std::vector<long> marks(m);
  core::RowMatrix geo(m, n);  // geodesics from each landmark
  if (exact) {
    for (long i = 0; i < n; ++i) marks[i] = i;
    std::atomic<long> done{0};
    detail::parallel_chunks(m, 8, detail::thread_count(p.threads), [&](long begin, long end) {
      for (long l = begin; l < end; ++l) geodesics_from(g, marks[l], geo.row(l).data());
      progress.report(1, static_cast<double>(done += end - begin) / static_cast<double>(m));
    });
  } else {
    core::Rng rng(p.seed);
    Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
    long next = static_cast<long>(rng.below(static_cast<std::uint64_t>(n)));
    for (long l = 0; l < m; ++l) {
      marks[l] = next;
      geodesics_from(g, next, geo.row(l).data());
      nearest = nearest.cwiseMin(geo.row(l).transpose());
      nearest.maxCoeff(&next);
      if (l % 16 == 0) progress.report(1, static_cast<double>(l + 1) / static_cast<double>(m));
    }
  }
  Eigen::MatrixXd sq(m, m);
  for (long a = 0; a < m; ++a)
    for (long b = 0; b < m; ++b) sq(a, b) = geo(a, marks[b]) * geo(a, marks[b]);
  sq = 0.5 * (sq + sq.transpose()).eval();
  const Eigen::VectorXd mean_sq = sq.rowwise().mean();
  Eigen::MatrixXd centred = sq;
  centred.colwise() -= mean_sq;
  centred.rowwise() -= mean_sq.transpose();
  centred.array() += mean_sq.mean();
  centred *= -0.5;
  const TopTwo top = top_two_eigenpairs(centred, p.seed);
  progress.report(2, 1.0);
  const double l1 = top.values(0), l2 = top.values(1);
  if (!(l1 > 0.0) || !(l2 > 1e-12 * l1))
    bad_data("the postures span fewer than two dimensions (MDS eigenvalues " + std::to_string(l1) + ", " +
             std::to_string(l2) + ")");
  Eigen::Matrix<double, 2, Eigen::Dynamic> pinv(2, m);  // L#: eigenvectors over sqrt(lambda)
  pinv.row(0) = top.vectors.col(0).transpose() / std::sqrt(l1);
  pinv.row(1) = top.vectors.col(1).transpose() / std::sqrt(l2);
  core::RowMatrix out(n, 2);
  for (long i = 0; i < n; ++i) {
    const Eigen::VectorXd delta = geo.col(i).array().square().matrix() - mean_sq;
    out.row(i) = (-0.5 * pinv * delta).transpose();
  }
  progress.report(3, 1.0);
  return out;
}

// LLE reconstruction weights: row i of the result holds the weights of
// nb.index.row(i). `local(i, Z)` fills Z (k x D) with neighbour minus centre.
template <class Local>
core::RowMatrix lle_weights(const Neighbours& nb, const EmbedParams& p, Local&& local,
                            detail::Progress& progress) {
  const long n = static_cast<long>(nb.frames());
  const int k = nb.k();
  core::RowMatrix w(n, k);
  std::atomic<long> done{0};
  detail::parallel_chunks(n, 256, detail::thread_count(p.threads), [&](long begin, long end) {
    Eigen::MatrixXd z;
    for (long i = begin; i < end; ++i) {
      local(i, z);
      Eigen::MatrixXd c = z * z.transpose();
      const double tr = c.trace();
      c.diagonal().array() += tr > 0.0 ? p.regularisation * tr : p.regularisation;
      Eigen::VectorXd x = c.ldlt().solve(Eigen::VectorXd::Ones(k));
      const double s = x.sum();
      if (!std::isfinite(s) || s == 0.0)
        bad_data("the reconstruction weights of frame " + std::to_string(i) + " are degenerate");
      w.row(i) = (x / s).transpose();
    }
    progress.report(1, static_cast<double>(done += end - begin) / static_cast<double>(n));
  });
  return w;
}

Eigen::SparseMatrix<double> lle_matrix(const Neighbours& nb, const core::RowMatrix& w) {
  const long n = static_cast<long>(nb.frames());
  const int k = nb.k();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(n) * (1 + 2 * k + k * k));
  for (long i = 0; i < n; ++i) {  // M = I - W - W^T + W^T W
    t.emplace_back(i, i, 1.0);
    for (int a = 0; a < k; ++a) {
      const long ia = nb.index(i, a);
      t.emplace_back(i, ia, -w(i, a));
      t.emplace_back(ia, i, -w(i, a));
      for (int b = 0; b < k; ++b) t.emplace_back(ia, nb.index(i, b), w(i, a) * w(i, b));
    }
  }
  Eigen::SparseMatrix<double> mat(n, n);
  mat.setFromTriplets(t.begin(), t.end());
  return mat;
}

// Eigenvectors of the 2nd and 3rd smallest eigenvalues of M ([D] Solver).
core::RowMatrix bottom_eigenvectors(const Eigen::SparseMatrix<double>& mat, const EmbedParams& p,
                                    detail::Progress& progress) {
  const long n = mat.rows();
  const int block = static_cast<int>(std::min<long>(8, n - 1));
  const double max_diag = mat.diagonal().maxCoeff();
  const double sigma = 1e-10 * mat.diagonal().mean();
  Eigen::SparseMatrix<double> shifted = mat;
  for (long i = 0; i < n; ++i) shifted.coeffRef(i, i) += sigma;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(shifted);
  if (ldlt.info() != Eigen::Success) bad_data("the LLE matrix could not be factorised");
  core::Rng rng(p.seed);
  Eigen::MatrixXd v(n, block);
  for (long i = 0; i < n; ++i)
    for (int c = 0; c < block; ++c) v(i, c) = rng.normal();
  auto orthonormal = [&](Eigen::MatrixXd& x) {
    x.rowwise() -= x.colwise().mean();  // the constant eigenvector, projected out
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
    x = qr.householderQ() * Eigen::MatrixXd::Identity(n, block);
  };
  orthonormal(v);
  for (int it = 0; it < p.max_iterations; ++it) {
    Eigen::MatrixXd x = ldlt.solve(v);
    orthonormal(x);
    const Eigen::MatrixXd mx = mat * x;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(x.transpose() * mx);
    v = x * ritz.eigenvectors();
    const Eigen::MatrixXd mv = mx * ritz.eigenvectors();
    double residual = 0.0;
    for (int c = 0; c < 2; ++c)
      residual = std::max(residual, (mv.col(c) - ritz.eigenvalues()(c) * v.col(c)).norm());
    progress.report(2, static_cast<double>(it + 1) / p.max_iterations);
    if (residual <= p.tolerance * max_diag) {
      core::RowMatrix out = v.leftCols(2);
      return out;
    }
  }
  bad_data("the LLE eigenvectors did not converge in " + std::to_string(p.max_iterations) +
           " iterations (raise EmbedParams.max_iterations or the tolerance)");
}

core::RowMatrix lle_from(const Neighbours& nb, const core::RowMatrix& w, const EmbedParams& p,
                         detail::Progress& progress) {
  core::RowMatrix out = bottom_eigenvectors(lle_matrix(nb, w), p, progress);
  if (!out.allFinite()) bad_data("the LLE eigenvectors are not finite");
  progress.report(3, 1.0);
  return out;
}

void check_frames(const core::RowMatrix& x, const EmbedParams& p) {
  p.validate();
  if (p.method == static_cast<int>(Method::kLle) && p.neighbours < 3)
    core::throw_invalid_argument("EmbedParams", "neighbours", "LLE needs at least 3 neighbours");
  if (x.rows() < 4) bad_data("a map needs at least 4 frames, got " + std::to_string(x.rows()));
}

}  // namespace

const char* method_name(Method m) { return m == Method::kLle ? "lle" : "isomap"; }

Method method_from_name(const std::string& s) {
  if (s == "isomap") return Method::kIsomap;
  if (s == "lle") return Method::kLle;
  core::throw_invalid_argument("EmbedParams", "method", "unknown method '" + s + "'; expected isomap or lle");
}

void EmbedParams::validate() const {
  if (method != 0 && method != 1)
    core::throw_invalid_argument("EmbedParams", "method", "must be 0 (Isomap) or 1 (LLE)");
  if (neighbours < 1) core::throw_invalid_argument("EmbedParams", "neighbours", "must be >= 1");
  if (landmarks != 0 && landmarks < 3)
    core::throw_invalid_argument("EmbedParams", "landmarks", "must be 0 (exact) or >= 3");
  if (!(regularisation > 0.0) || !std::isfinite(regularisation))
    core::throw_invalid_argument("EmbedParams", "regularisation", "must be > 0");
  if (!(tolerance > 0.0 && tolerance <= 1e-2))
    core::throw_invalid_argument("EmbedParams", "tolerance", "must be in (0, 1e-2]");
  if (max_iterations < 1) core::throw_invalid_argument("EmbedParams", "max_iterations", "must be >= 1");
  if (threads < 0) core::throw_invalid_argument("EmbedParams", "threads", "must be >= 0 (0 = hardware threads)");
}

core::RowMatrix embed_points(const core::RowMatrix& points, const EmbedParams& params,
                             const core::ProgressFn& progress_fn) {
  check_frames(points, params);
  detail::Progress progress(progress_fn);
  const Neighbours nb = point_neighbours(points, params.neighbours, params.threads);
  progress.report(0, 1.0);
  if (params.method == static_cast<int>(Method::kIsomap)) return isomap(nb, params, progress);
  require_connected(nb);
  const core::RowMatrix w = lle_weights(nb, params, [&](long i, Eigen::MatrixXd& z) {
    z.resize(nb.k(), points.cols());
    for (int j = 0; j < nb.k(); ++j) z.row(j) = points.row(nb.index(i, j)) - points.row(i);
  }, progress);
  return lle_from(nb, w, params, progress);
}

core::RowMatrix embed_postures(const core::RowMatrix& quats, const std::vector<double>& bone_weights,
                               const EmbedParams& params, const core::ProgressFn& progress_fn) {
  check_frames(quats, params);
  detail::Progress progress(progress_fn);
  const Neighbours nb = posture_neighbours(quats, bone_weights, params.neighbours, params.threads);
  progress.report(0, 1.0);
  if (params.method == static_cast<int>(Method::kIsomap)) return isomap(nb, params, progress);
  require_connected(nb);
  const long width = static_cast<long>(quats.cols());
  std::vector<double> scale(width / 4, 1.0);
  for (std::size_t b = 0; b < bone_weights.size() && b < scale.size(); ++b) scale[b] = std::sqrt(bone_weights[b]);
  const core::RowMatrix w = lle_weights(nb, params, [&](long i, Eigen::MatrixXd& z) {
    z.resize(nb.k(), width);
    const double* c = quats.row(i).data();
    for (int j = 0; j < nb.k(); ++j) {
      const double* q = quats.row(nb.index(i, j)).data();
      for (long b = 0; b < width; b += 4) {
        const double d = c[b] * q[b] + c[b + 1] * q[b + 1] + c[b + 2] * q[b + 2] + c[b + 3] * q[b + 3];
        const double s = d < 0.0 ? -1.0 : 1.0;
        for (int e = 0; e < 4; ++e) z(j, b + e) = scale[b / 4] * (s * q[b + e] - c[b + e]);
      }
    }
  }, progress);
  return lle_from(nb, w, params, progress);
}

}  // namespace midimotion::posemap
