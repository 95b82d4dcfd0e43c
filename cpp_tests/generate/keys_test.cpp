// Key reduction (generate/keys.h): the rebuilt curves stay within the
// tolerance, measured independently here, and fewer keys are kept.
#include "midimotion/generate/keys.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/generate/ik.h"

namespace mg = midimotion::generate;
namespace core = midimotion::core;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Linear interpolation between kept keys, written independently of keys.cpp.
double lerp_at(const core::RowMatrix& v, int col, const std::vector<Eigen::Index>& kept, Eigen::Index i) {
  auto it = std::upper_bound(kept.begin(), kept.end(), i);
  if (it == kept.end()) return v(kept.back(), col);
  const Eigen::Index b = *it, a = *(it - 1);
  const double f = static_cast<double>(i - a) / static_cast<double>(b - a);
  return (1 - f) * v(a, col) + f * v(b, col);
}
}  // namespace

TEST(KeyReduction, EulerCurvesStayWithinTheRotationTolerance) {
  const int n = 1200;
  core::RowMatrix v(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    v(i, 0) = 0.9 * std::sin(1.3 * t) + 0.05 * std::sin(9 * t);
    v(i, 1) = 0.4 * std::cos(0.7 * t);
    v(i, 2) = 0.2 * t;  // a straight ramp needs only its ends
  }
  for (double tol : {0.1, 0.5, 2.0}) {
    const auto r = mg::reduce_keys(v, "ZXY", tol);
    ASSERT_EQ(r.kept.size(), 3u);
    EXPECT_EQ(r.kept[2].size(), 2u);
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      core::Vec3 e;
      for (int c = 0; c < 3; ++c) {
        e[c] = lerp_at(v, c, r.kept[static_cast<std::size_t>(c)], i);
        EXPECT_LE(std::abs(e[c] - v(i, c)), tol * kPi / 180.0 / 3.0 + 1e-12);
      }
      const core::Mat3 a = mg::euler_to_matrix(v.row(i).transpose(), mg::EulerOrder::kZXY);
      const core::Mat3 b = mg::euler_to_matrix(e, mg::EulerOrder::kZXY);
      worst = std::max(worst, Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / kPi);
    }
    EXPECT_LE(worst, tol);
    EXPECT_NEAR(r.max_error_deg, worst, 1e-9);
    EXPECT_LT(r.total_keys, 3 * n / 4);
    for (const auto& k : r.kept) {
      EXPECT_EQ(k.front(), 0);
      EXPECT_EQ(k.back(), n - 1);
    }
  }
  // A looser tolerance keeps fewer keys.
  EXPECT_LT(mg::reduce_keys(v, "XYZ", 2.0).total_keys, mg::reduce_keys(v, "XYZ", 0.1).total_keys);
}

TEST(KeyReduction, QuaternionCurvesStayWithinTheAngle) {
  const int n = 900;
  core::RowMatrix q(n, 4);
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    const Eigen::Quaterniond r(Eigen::AngleAxisd(1.2 * std::sin(t), core::Vec3(0.3, 1, 0.2).normalized()) *
                               Eigen::AngleAxisd(0.5 * t, core::Vec3::UnitX()));
    q.row(i) << r.w(), r.x(), r.y(), r.z();
    if (i > 0 && q.row(i).dot(q.row(i - 1)) < 0) q.row(i) *= -1.0;
  }
  const double tol = 0.5;
  const auto r = mg::reduce_keys(q, "QUATERNION", tol);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector4d e;
    for (int c = 0; c < 4; ++c) e[c] = lerp_at(q, c, r.kept[static_cast<std::size_t>(c)], i);
    const Eigen::Quaterniond a(q(i, 0), q(i, 1), q(i, 2), q(i, 3)), b(e[0], e[1], e[2], e[3]);
    worst = std::max(worst, a.angularDistance(b.normalized()) * 180.0 / kPi);
  }
  EXPECT_LE(worst, tol);
  EXPECT_NEAR(r.max_error_deg, worst, 1e-6);
  EXPECT_LT(r.total_keys, 4 * n / 3);
}

TEST(KeyReduction, RejectsBadInput) {
  core::RowMatrix v = core::RowMatrix::Zero(10, 3);
  EXPECT_THROW(mg::reduce_keys(v, "QUATERNION", 1.0), core::Error);
  EXPECT_THROW(mg::reduce_keys(v, "XYZ", 0.0), core::Error);
  EXPECT_THROW(mg::reduce_keys(v, "AXIS_ANGLE", 1.0), core::Error);
  const auto r = mg::reduce_keys(v, "SCALAR", 0.01);
  EXPECT_EQ(r.total_keys, 6);  // first and last of each constant channel
  const auto one = mg::reduce_keys(core::RowMatrix::Zero(1, 3), "XYZ", 1.0);
  EXPECT_EQ(one.total_keys, 3);
}

namespace {

// Blender's Bezier segment evaluated independently: solve x(t) = frame by
// bisection on the cubic in x, then y(t). Handles as bezier_handles gives them.
double blender_bezier_at(const mg::BezierHandles& h, double frame) {
  Eigen::Index k = 0;
  while (k + 2 < h.co.rows() && frame > h.co(k + 1, 0)) ++k;
  const double x0 = h.co(k, 0), x1 = h.right(k, 0), x2 = h.left(k + 1, 0), x3 = h.co(k + 1, 0);
  const double y0 = h.co(k, 1), y1 = h.right(k, 1), y2 = h.left(k + 1, 1), y3 = h.co(k + 1, 1);
  auto bez = [](double a, double b, double c, double d, double t) {
    const double s = 1 - t;
    return s * s * s * a + 3 * s * s * t * b + 3 * s * t * t * c + t * t * t * d;
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (bez(x0, x1, x2, x3, mid) < frame ? lo : hi) = mid;
  }
  return bez(y0, y1, y2, y3, 0.5 * (lo + hi));
}

}  // namespace

// Keys at the structure and where needed: every frame of the Bezier curves,
// evaluated as Blender does from the written handles, stays within the
// rotation tolerance; far fewer keys than linear reduction at the same
// tolerance.
TEST(SparseKeys, BezierCurvesStayWithinTheToleranceWithFewerKeysThanLinearReduction) {
  const int n = 1800;
  const double fps = 60.0;
  core::RowMatrix v(n, 3);
  std::vector<double> control_s;
  for (int q = 0; q <= 20; ++q) control_s.push_back(q * 1.5);  // extrema of the motion below
  for (int i = 0; i < n; ++i) {
    const double t = i / fps;
    const double phase = kPi * t / 1.5;  // turns at multiples of 1.5 s
    v(i, 0) = 0.8 * std::cos(phase) + 0.1 * std::cos(3 * phase);
    v(i, 1) = 0.3 * std::sin(0.5 * phase) + 0.2;
    v(i, 2) = -0.5 * std::cos(phase) * std::cos(0.1 * t);
  }
  for (double tol : {0.1, 0.5}) {
    const auto structure = mg::structure_frames(control_s, fps, n);
    const auto r = mg::fit_sparse_keys(v, "XZY", tol, structure);
    ASSERT_EQ(r.curves.size(), 3u);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const auto& curve = r.curves[static_cast<std::size_t>(c)];
      const auto h = mg::bezier_handles(curve, 1.0);
      for (int i = 0; i < n; ++i) {
        const double e = std::abs(blender_bezier_at(h, 1.0 + i) - v(i, c));
        EXPECT_LE(e, tol * kPi / 180.0 / 3.0 + 1e-9) << "channel " << c << " frame " << i;
        worst = std::max(worst, e);
      }
    }
    EXPECT_GT(worst, 0.0);
    EXPECT_LE(r.max_error_deg, tol + 1e-9);
    // The rebuilt curves are the keyed curves at every frame.
    ASSERT_EQ(r.rebuilt.rows(), n);
    for (int c = 0; c < 3; ++c)
      EXPECT_LT((r.rebuilt.col(c) - mg::evaluate_bezier(r.curves[static_cast<std::size_t>(c)], n)).cwiseAbs().maxCoeff(),
                1e-15);
    const auto linear = mg::reduce_keys(v, "XZY", tol);
    EXPECT_LT(3 * r.total_keys, linear.total_keys) << "tol " << tol;
  }
}

TEST(SparseKeys, StructureFramesAreRoundedClippedAndUnique) {
  const auto f = mg::structure_frames({-1.0, 0.01, 0.5, 0.5049, 2.0, 99.0}, 30.0, 61);
  EXPECT_EQ(f, (std::vector<Eigen::Index>{0, 15, 60}));
  try {
    mg::fit_sparse_keys(core::RowMatrix::Zero(10, 3), "XYZ", 0.5, {0, 5, 5});
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "structure");
  }
}

// The bound against the exact displacement of a straight arm turned by
// both errors about the elbow hinge (the worst case is when they add).
TEST(SparseKeys, WristErrorBoundHoldsAndIsTightForSmallAngles) {
  const double l1 = 0.3, l2 = 0.25, tu = 0.5, tf = 0.3;
  const double bound = mg::wrist_error_bound(tu, tf, l1, l2);
  const double a = tu * kPi / 180.0, b = tf * kPi / 180.0;
  // Shoulder at the origin, arm along x; the upper arm turns by a, the forearm by a further b.
  const Eigen::Vector2d elbow(l1 * std::cos(a), l1 * std::sin(a));
  const Eigen::Vector2d wrist = elbow + l2 * Eigen::Vector2d(std::cos(a + b), std::sin(a + b));
  const double exact = (wrist - Eigen::Vector2d(l1 + l2, 0)).norm();
  EXPECT_LE(exact, bound);
  EXPECT_GT(exact, 0.99 * bound);
  EXPECT_THROW(mg::wrist_error_bound(-1, 0, 1, 1), core::Error);
}

// A curve that is cubic between the structure frames (a C1 Hermite spline
// with knots there) needs exactly those keys: the keys sit on the turning
// points, and none is added.
TEST(SparseKeys, ACubicSplineThroughTheStructureIsKeyedExactlyThere) {
  const int n = 601;
  const std::vector<Eigen::Index> knots = {0, 70, 160, 230, 330, 420, 500, 600};
  const std::vector<double> y = {0.1, 0.9, -0.4, 0.5, 0.0, 0.8, -0.6, 0.2};
  const std::vector<double> m = {0.0, 0.004, -0.01, 0.0, 0.006, 0.0, 0.002, 0.0};
  core::RowMatrix v(n, 1);
  for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    for (Eigen::Index i = knots[k]; i <= knots[k + 1]; ++i) {
      const double h = static_cast<double>(knots[k + 1] - knots[k]), u = (i - knots[k]) / h;
      const double u2 = u * u, u3 = u2 * u;
      v(i, 0) = (2 * u3 - 3 * u2 + 1) * y[k] + (u3 - 2 * u2 + u) * h * m[k] + (-2 * u3 + 3 * u2) * y[k + 1] +
                (u3 - u2) * h * m[k + 1];
    }
  const auto r = mg::fit_sparse_keys(v, "SCALAR", 1e-6, knots);
  EXPECT_EQ(r.curves[0].frames, knots);
  EXPECT_LT(r.max_channel_error, 1e-6);
}
