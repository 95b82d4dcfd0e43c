#include "midimotion/generate/keys.h"

#include <Eigen/QR>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"
#include "midimotion/generate/ik.h"

namespace midimotion::generate {

namespace {

bool segment_ok(const double* v, Eigen::Index stride, Eigen::Index a, Eigen::Index b, double tol) {
  const double va = v[a * stride], vb = v[b * stride];
  const double inv = 1.0 / static_cast<double>(b - a);
  for (Eigen::Index j = a + 1; j < b; ++j) {
    const double f = static_cast<double>(j - a) * inv;
    if (std::abs(va + f * (vb - va) - v[j * stride]) > tol) return false;
  }
  return true;
}

}  // namespace

std::vector<Eigen::Index> reduce_linear(const double* v, Eigen::Index n, Eigen::Index stride,
                                        double tol) {
  std::vector<Eigen::Index> kept;
  if (n <= 0) return kept;
  kept.push_back(0);
  Eigen::Index a = 0;
  while (a < n - 1) {
    Eigen::Index b = a + 1;
    while (b + 1 < n && segment_ok(v, stride, a, b + 1, tol)) ++b;
    kept.push_back(b);
    a = b;
  }
  return kept;
}

core::Vector rebuild_linear(const double* v, Eigen::Index n, Eigen::Index stride,
                            const std::vector<Eigen::Index>& kept) {
  core::Vector out(n);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k) {
    const Eigen::Index a = kept[k], b = kept[k + 1];
    for (Eigen::Index j = a; j <= b; ++j) {
      const double f = static_cast<double>(j - a) / static_cast<double>(b - a);
      out[j] = v[a * stride] + f * (v[b * stride] - v[a * stride]);
    }
  }
  if (kept.size() == 1) out.setConstant(v[0]);
  return out;
}

namespace {

struct ModeInfo {
  bool quat = false, scalar = false;
  EulerOrder order = EulerOrder::kXYZ;
  double channel_tol = 0.0;  // per-channel bound giving the rotation tolerance
};

ModeInfo mode_info(const core::RowMatrix& values, const std::string& mode, double tolerance_deg) {
  if (!(tolerance_deg > 0.0) || !std::isfinite(tolerance_deg))
    core::throw_invalid_argument("tolerance_deg", "must be > 0");
  if (!values.allFinite()) core::throw_invalid_argument("values", "must be finite");
  ModeInfo m;
  m.quat = mode == "QUATERNION";
  m.scalar = mode == "SCALAR";
  if (!m.quat && !m.scalar) m.order = euler_order_from_name(mode);
  const Eigen::Index c = values.cols();
  if (c == 0) core::throw_invalid_argument("values", "needs at least one channel");
  if (m.quat && c != 4) core::throw_invalid_argument("values", "QUATERNION needs frames x 4 (w, x, y, z)");
  if (!m.quat && !m.scalar && c != 3)
    core::throw_invalid_argument("values", "an Euler mode needs frames x 3 (x, y, z)");
  const double tol = tolerance_deg * core::kPi / 180.0;
  m.channel_tol = m.quat ? std::sin(0.5 * tol) / 2.0 : m.scalar ? tolerance_deg : tol / 3.0;
  return m;
}

// Largest rotation error (degrees; SCALAR: channel units) between sampled
// and rebuilt rows.
double largest_error(const core::RowMatrix& values, const core::RowMatrix& rebuilt, const ModeInfo& m) {
  if (values.rows() == 0) return 0.0;
  if (m.scalar) return (rebuilt - values).cwiseAbs().maxCoeff();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    double angle;
    if (m.quat) {
      const Eigen::Vector4d a = values.row(i).transpose().normalized();
      const Eigen::Vector4d b = rebuilt.row(i).transpose().normalized();
      angle = 2.0 * std::acos(std::min(1.0, std::abs(a.dot(b))));
    } else {
      const core::Mat3 ra = euler_to_matrix(values.row(i).transpose(), m.order);
      const core::Mat3 rb = euler_to_matrix(rebuilt.row(i).transpose(), m.order);
      angle = Eigen::AngleAxisd(ra.transpose() * rb).angle();
    }
    worst = std::max(worst, angle);
  }
  return worst * 180.0 / core::kPi;
}

}  // namespace

KeyReduction reduce_keys(const core::RowMatrix& values, const std::string& mode, double tolerance_deg) {
  const ModeInfo m = mode_info(values, mode, tolerance_deg);
  const Eigen::Index n = values.rows(), c = values.cols();
  KeyReduction r;
  r.kept.resize(static_cast<std::size_t>(c));
  core::RowMatrix rebuilt(n, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    // A little below the bound so rounding in the check cannot exceed it.
    r.kept[j] = reduce_linear(values.data() + j, n, c, m.channel_tol * (1.0 - 1e-9));
    r.total_keys += static_cast<Eigen::Index>(r.kept[j].size());
    if (n > 0) rebuilt.col(j) = rebuild_linear(values.data() + j, n, c, r.kept[j]);
  }
  if (n == 0) return r;
  r.max_channel_error = (rebuilt - values).cwiseAbs().maxCoeff();
  r.max_error_deg = largest_error(values, rebuilt, m);
  return r;
}

// ---- sparse Bezier keys ----------------------------------------------------

std::vector<Eigen::Index> structure_frames(const std::vector<double>& times_s, double fps, Eigen::Index n) {
  if (!(fps > 0.0) || !std::isfinite(fps)) core::throw_invalid_argument("fps", "must be > 0");
  std::vector<Eigen::Index> out;
  if (n <= 0) return out;
  out.push_back(0);
  out.push_back(n - 1);
  for (double t : times_s) {
    if (!std::isfinite(t)) continue;
    const double f = std::round(t * fps);
    if (f > 0.0 && f < static_cast<double>(n - 1)) out.push_back(static_cast<Eigen::Index>(f));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

// Slope (per frame) of the dense curve at frame i: central difference,
// one-sided at the ends.
double dense_slope(const double* v, Eigen::Index n, Eigen::Index stride, Eigen::Index i) {
  if (n < 2) return 0.0;
  if (i == 0) return v[stride] - v[0];
  if (i == n - 1) return v[(n - 1) * stride] - v[(n - 2) * stride];
  return 0.5 * (v[(i + 1) * stride] - v[(i - 1) * stride]);
}

// The cubic Hermite segment between keys (a, ya, ma) and (b, yb, mb) at frame f.
double hermite(Eigen::Index a, double ya, double ma, Eigen::Index b, double yb, double mb, double f) {
  const double h = static_cast<double>(b - a), u = (f - static_cast<double>(a)) / h;
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * ya + (u3 - 2 * u2 + u) * h * ma + (-2 * u3 + 3 * u2) * yb + (u3 - u2) * h * mb;
}

// The end slopes (per frame) of the cubic Hermite segment a -> b through
// the dense values at a and b that fits the frames between best (least
// squares; both slopes enter the segment linearly; with one frame between,
// the least-norm pair that passes through it). With no frame between, the
// dense central differences.
Eigen::Vector2d fitted_slopes(const double* v, Eigen::Index n, Eigen::Index stride, Eigen::Index a,
                              Eigen::Index b) {
  if (b - a < 2) return {dense_slope(v, n, stride, a), dense_slope(v, n, stride, b)};
  const double ya = v[a * stride], yb = v[b * stride], h = static_cast<double>(b - a);
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (Eigen::Index j = a + 1; j < b; ++j) {
    const double u = static_cast<double>(j - a) / h, u2 = u * u, u3 = u2 * u;
    const Eigen::Vector2d basis((u3 - 2 * u2 + u) * h, (u3 - u2) * h);
    const double rest = (2 * u3 - 3 * u2 + 1) * ya + (-2 * u3 + 3 * u2) * yb;
    normal += basis * basis.transpose();
    rhs += basis * (v[j * stride] - rest);
  }
  return normal.completeOrthogonalDecomposition().solve(rhs);
}

// Whether the fitted segment a -> b is within `tol` at every frame; its
// slopes in `slopes`.
bool hermite_ok(const double* v, Eigen::Index n, Eigen::Index stride, Eigen::Index a, Eigen::Index b, double tol,
                Eigen::Vector2d* slopes = nullptr) {
  const Eigen::Vector2d m = fitted_slopes(v, n, stride, a, b);
  if (slopes) *slopes = m;
  if (!m.allFinite()) return false;
  const double ya = v[a * stride], yb = v[b * stride];
  for (Eigen::Index j = a + 1; j < b; ++j)
    if (std::abs(hermite(a, ya, m[0], b, yb, m[1], static_cast<double>(j)) - v[j * stride]) > tol) return false;
  return true;
}

// The farthest frame in (a, end] whose segment from a stays within `tol`:
// the step doubled while it fits, then bisected (every segment taken is
// checked at every frame). a + 1 always fits.
Eigen::Index farthest_fit(const double* v, Eigen::Index n, Eigen::Index stride, Eigen::Index a, Eigen::Index end,
                          double tol) {
  Eigen::Index good = a + 1, step = 1;
  while (good < end) {
    const Eigen::Index probe = std::min(end, a + 2 * step);
    if (!hermite_ok(v, n, stride, a, probe, tol)) break;
    good = probe;
    step *= 2;
  }
  Eigen::Index lo = good, hi = std::min(end, a + 2 * step);  // lo fits; hi did not (unless lo == end)
  while (lo < end && hi - lo > 1) {
    const Eigen::Index mid = lo + (hi - lo) / 2;
    (hermite_ok(v, n, stride, a, mid, tol) ? lo : hi) = mid;
  }
  return lo;
}

// A structure frame is taken as the next key instead of the farthest
// frame a segment reaches when it gets at least this fraction of the way.
constexpr double kStructureReach = 0.75;

// Keys of one channel [D]: from each key a, the farthest frame f that one
// fitted segment reaches within `tol`; the next key is the farthest
// structure frame (a peak or minimum of the hand) in (a, f] when it lies at
// least kStructureReach of the way to f, else f itself. So keys sit on the
// motion's turning points where that costs little, a turning point the
// channel passes smoothly gets none, and other keys go only where needed.
// The last frame is always a key.
std::vector<Eigen::Index> fit_channel(const double* v, Eigen::Index n, Eigen::Index stride, double tol,
                                      const std::vector<Eigen::Index>& structure) {
  std::vector<Eigen::Index> keys{structure.front()};
  const Eigen::Index last = structure.back();
  Eigen::Index a = structure.front();
  while (a < last) {
    const Eigen::Index far = farthest_fit(v, n, stride, a, last, tol);
    auto it = std::upper_bound(structure.begin(), structure.end(), far);
    Eigen::Index next = far;
    if (it != structure.begin()) {
      const Eigen::Index s = *(it - 1);
      if (s > a && static_cast<double>(s - a) >= kStructureReach * static_cast<double>(far - a)) next = s;
    }
    keys.push_back(next);
    a = next;
  }
  return keys;
}

}  // namespace

core::Vector evaluate_bezier(const BezierCurve& c, Eigen::Index n) {
  core::Vector out(std::max<Eigen::Index>(n, 0));
  if (n <= 0 || c.frames.empty()) return out.setZero();
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    while (k + 2 < c.frames.size() && i > c.frames[k + 1]) ++k;
    if (c.frames.size() == 1 || i <= c.frames.front()) {
      out[i] = c.values.front();
    } else if (i >= c.frames.back()) {
      out[i] = c.values.back();
    } else {
      out[i] = hermite(c.frames[k], c.values[k], c.slope_out[k], c.frames[k + 1], c.values[k + 1],
                       c.slope_in[k + 1], static_cast<double>(i));
    }
  }
  return out;
}

SparseKeys fit_sparse_keys(const core::RowMatrix& values, const std::string& mode, double tolerance_deg,
                           const std::vector<Eigen::Index>& structure) {
  const ModeInfo m = mode_info(values, mode, tolerance_deg);
  const Eigen::Index n = values.rows(), c = values.cols();
  for (std::size_t k = 0; k < structure.size(); ++k)
    if (structure[k] < 0 || structure[k] >= n || (k > 0 && structure[k] <= structure[k - 1]))
      core::throw_invalid_argument("structure", "must be increasing frame indices in [0, frames)");
  std::vector<Eigen::Index> base = structure;
  if (n > 0 && (base.empty() || base.front() != 0)) base.insert(base.begin(), 0);
  if (n > 1 && base.back() != n - 1) base.push_back(n - 1);
  SparseKeys r;
  r.curves.resize(static_cast<std::size_t>(c));
  if (n == 0) return r;
  core::RowMatrix rebuilt(n, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    const double* v = values.data() + j;
    BezierCurve& curve = r.curves[static_cast<std::size_t>(j)];
    curve.frames = n == 1 ? std::vector<Eigen::Index>{0} : fit_channel(v, n, c, m.channel_tol * (1.0 - 1e-9), base);
    const std::size_t k = curve.frames.size();
    curve.slope_in.assign(k, 0.0);
    curve.slope_out.assign(k, 0.0);
    for (std::size_t i = 0; i < k; ++i) curve.values.push_back(v[curve.frames[i] * c]);
    for (std::size_t i = 0; i + 1 < k; ++i) {
      const Eigen::Vector2d m = fitted_slopes(v, n, c, curve.frames[i], curve.frames[i + 1]);
      curve.slope_out[i] = m[0];
      curve.slope_in[i + 1] = m[1];
    }
    if (k > 0) {
      curve.slope_in.front() = curve.slope_out.front();
      curve.slope_out.back() = curve.slope_in.back();
    }
    r.total_keys += static_cast<Eigen::Index>(curve.frames.size());
    for (Eigen::Index f : curve.frames)
      r.structural_keys += std::binary_search(base.begin(), base.end(), f) ? 1 : 0;
    rebuilt.col(j) = evaluate_bezier(curve, n);
  }
  r.max_channel_error = (rebuilt - values).cwiseAbs().maxCoeff();
  r.max_error_deg = largest_error(values, rebuilt, m);
  r.rebuilt = std::move(rebuilt);
  return r;
}

double wrist_error_bound(double upper_deg, double forearm_deg, double upper_length, double forearm_length) {
  const double in[4] = {upper_deg, forearm_deg, upper_length, forearm_length};
  const char* names[4] = {"upper_deg", "forearm_deg", "upper_length", "forearm_length"};
  for (int k = 0; k < 4; ++k)
    if (!(in[k] >= 0.0) || !std::isfinite(in[k])) core::throw_invalid_argument(names[k], "must be >= 0");
  const double rad = core::kPi / 180.0;
  return upper_deg * rad * (upper_length + forearm_length) + forearm_deg * rad * forearm_length;
}

BezierHandles bezier_handles(const BezierCurve& c, double first_frame) {
  const auto k = static_cast<Eigen::Index>(c.frames.size());
  BezierHandles h;
  h.co.resize(k, 2);
  h.left.resize(k, 2);
  h.right.resize(k, 2);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double f = static_cast<double>(c.frames[i]), y = c.values[i];
    // A third of the way to each neighbour; the ends mirror their one gap.
    const double gap_l = i > 0 ? f - static_cast<double>(c.frames[i - 1])
                               : (k > 1 ? static_cast<double>(c.frames[1]) - f : 1.0);
    const double gap_r = i + 1 < k ? static_cast<double>(c.frames[i + 1]) - f : gap_l;
    h.co(i, 0) = first_frame + f;
    h.co(i, 1) = y;
    h.left(i, 0) = first_frame + f - gap_l / 3.0;
    h.left(i, 1) = y - c.slope_in[i] * gap_l / 3.0;
    h.right(i, 0) = first_frame + f + gap_r / 3.0;
    h.right(i, 1) = y + c.slope_out[i] * gap_r / 3.0;
  }
  return h;
}

}  // namespace midimotion::generate
