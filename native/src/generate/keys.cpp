#include "midimotion/generate/keys.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/generate/ik.h"

namespace midimotion::generate {

namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void fail(const std::string& field, const std::string& msg) {
  core::Location where;
  where.field = field;
  throw core::Error(core::ErrorKind::kInvalidArgument, msg, where);
}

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

KeyReduction reduce_keys(const core::RowMatrix& values, const std::string& mode, double tolerance_deg) {
  if (!(tolerance_deg > 0.0) || !std::isfinite(tolerance_deg)) fail("tolerance_deg", "must be > 0");
  if (!values.allFinite()) fail("values", "must be finite");
  const Eigen::Index n = values.rows(), c = values.cols();
  const bool quat = mode == "QUATERNION", scalar = mode == "SCALAR";
  EulerOrder order = EulerOrder::kXYZ;
  if (!quat && !scalar) order = euler_order_from_name(mode);
  if (quat && c != 4) fail("values", "QUATERNION needs frames x 4 (w, x, y, z)");
  if (!quat && !scalar && c != 3) fail("values", "an Euler mode needs frames x 3 (x, y, z)");
  const double tol = tolerance_deg * kPi / 180.0;
  const double channel_tol = quat ? std::sin(0.5 * tol) / 2.0 : scalar ? tolerance_deg : tol / 3.0;

  KeyReduction r;
  r.kept.resize(static_cast<std::size_t>(c));
  core::RowMatrix rebuilt(n, c);
  for (Eigen::Index j = 0; j < c; ++j) {
    // A little below the bound so rounding in the check cannot exceed it.
    r.kept[j] = reduce_linear(values.data() + j, n, c, channel_tol * (1.0 - 1e-9));
    r.total_keys += static_cast<Eigen::Index>(r.kept[j].size());
    if (n > 0) rebuilt.col(j) = rebuild_linear(values.data() + j, n, c, r.kept[j]);
  }
  if (n == 0) return r;
  r.max_channel_error = (rebuilt - values).cwiseAbs().maxCoeff();
  if (scalar) {
    r.max_error_deg = r.max_channel_error;
    return r;
  }
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double angle;
    if (quat) {
      const Eigen::Vector4d a = values.row(i).transpose().normalized();
      const Eigen::Vector4d b = rebuilt.row(i).transpose().normalized();
      angle = 2.0 * std::acos(std::min(1.0, std::abs(a.dot(b))));
    } else {
      const core::Mat3 ra = euler_to_matrix(values.row(i).transpose(), order);
      const core::Mat3 rb = euler_to_matrix(rebuilt.row(i).transpose(), order);
      angle = Eigen::AngleAxisd(ra.transpose() * rb).angle();
    }
    worst = std::max(worst, angle);
  }
  r.max_error_deg = worst * 180.0 / kPi;
  return r;
}

}  // namespace midimotion::generate
