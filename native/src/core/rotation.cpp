#include "midimotion/core/rotation.h"

#include <Eigen/Geometry>
#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"

namespace midimotion::core {

namespace {

struct OrderAxes {
  int i, j, k;  // first, second, third axis applied
  double parity; // +1 for cyclic orders (XYZ, YZX, ZXY), -1 otherwise
};

OrderAxes axes_of(EulerOrder o) {
  switch (o) {
    case EulerOrder::kXYZ: return {0, 1, 2, 1.0};
    case EulerOrder::kXZY: return {0, 2, 1, -1.0};
    case EulerOrder::kYXZ: return {1, 0, 2, -1.0};
    case EulerOrder::kYZX: return {1, 2, 0, 1.0};
    case EulerOrder::kZXY: return {2, 0, 1, 1.0};
    case EulerOrder::kZYX: return {2, 1, 0, -1.0};
  }
  return {0, 1, 2, 1.0};
}

Mat3 axis_rotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

double wrap_near(double x, double ref) {
  return x + 2.0 * kPi * std::round((ref - x) / (2.0 * kPi));
}

void check_width(const RowMatrix& m, int channels, const char* field) {
  if (m.cols() != channels)
    throw_invalid_argument(field, "expected " + std::to_string(channels) + " columns, got " + std::to_string(m.cols()));
}

Eigen::Quaterniond euler_quaternion(const Vec3& e, EulerOrder order) {
  const OrderAxes o = axes_of(order);
  return Eigen::Quaterniond(Eigen::AngleAxisd(e[o.k], Vec3::Unit(o.k))) *
         Eigen::Quaterniond(Eigen::AngleAxisd(e[o.j], Vec3::Unit(o.j))) *
         Eigen::Quaterniond(Eigen::AngleAxisd(e[o.i], Vec3::Unit(o.i)));
}

Eigen::Quaterniond axis_angle_quaternion(double angle, const Vec3& axis) {
  const double n = axis.norm();
  if (!(n > 0.0)) return Eigen::Quaterniond::Identity();
  // The angle wrapped into [-pi, pi] first, as mathutils does: w >= 0.
  return Eigen::Quaterniond(Eigen::AngleAxisd(std::remainder(angle, 2.0 * kPi), axis / n));
}

// (angle, x, y, z) of a unit quaternion, angle in [0, pi].
Eigen::Vector4d quaternion_axis_angle(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (!(s > 0.0)) return Eigen::Vector4d(0.0, 0.0, 1.0, 0.0);  // no rotation: angle 0 about +Y
  const Vec3 axis = q.vec() / s;
  return Eigen::Vector4d(2.0 * std::atan2(s, q.w()), axis.x(), axis.y(), axis.z());
}

}  // namespace

EulerOrder euler_order_from_name(const std::string& name) {
  static const char* names[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  for (int i = 0; i < 6; ++i)
    if (name == names[i]) return static_cast<EulerOrder>(i);
  throw_invalid_argument("euler_order", "must be one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, got '" + name + "'");
}

const char* euler_order_name(EulerOrder order) {
  static const char* names[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  return names[static_cast<int>(order)];
}

Mat3 euler_to_matrix(const Vec3& e, EulerOrder order) {
  const OrderAxes o = axes_of(order);
  return axis_rotation(o.k, e[o.k]) * axis_rotation(o.j, e[o.j]) * axis_rotation(o.i, e[o.i]);
}

Vec3 matrix_to_euler(const Mat3& R, EulerOrder order, const Vec3* previous) {
  // R = R_k(g) R_j(b) R_i(a): R[k][i] = -p sin b, R[k][j] = p cos b sin a,
  // R[k][k] = cos b cos a. The third angle is not read from R[j][i], R[i][i]
  // (= cos b times sin g, cos g): near gimbal lock those and the entries
  // giving a are tiny, so rounding (or a rest matrix that is rigid only to
  // float precision) makes a and g disagree and the angles describe another
  // rotation. Instead g is solved from R R_i(-a) = R_k(g) R_j(b), whose j-th
  // column is R_k(g) e_j = cos g e_j - p sin g e_i whatever a is; the result
  // then reproduces R to rounding for any cos b.
  const OrderAxes o = axes_of(order);
  const double p = o.parity;
  const double cb = std::hypot(R(o.k, o.j), R(o.k, o.k));
  // At gimbal lock only a combination of a and g is defined: a = 0, g takes it.
  const double a = cb > 1e-12 ? std::atan2(p * R(o.k, o.j), R(o.k, o.k)) : 0.0;
  const double b = std::atan2(-p * R(o.k, o.i), cb);
  const double sa = std::sin(a), ca = std::cos(a);
  const double g = std::atan2(sa * R(o.i, o.k) - p * ca * R(o.i, o.j), ca * R(o.j, o.j) - p * sa * R(o.j, o.k));
  Vec3 e1, e2;
  e1[o.i] = a;
  e1[o.j] = b;
  e1[o.k] = g;
  // The other solution: (a + pi, pi - b, g + pi), wrapped into (-pi, pi].
  e2[o.i] = a > 0.0 ? a - kPi : a + kPi;
  e2[o.j] = b > 0.0 ? kPi - b : -kPi - b;
  e2[o.k] = g > 0.0 ? g - kPi : g + kPi;
  if (!previous) return e1.cwiseAbs().sum() <= e2.cwiseAbs().sum() ? e1 : e2;
  for (int c = 0; c < 3; ++c) {
    e1[c] = wrap_near(e1[c], (*previous)[c]);
    e2[c] = wrap_near(e2[c], (*previous)[c]);
  }
  return (e1 - *previous).cwiseAbs().sum() <= (e2 - *previous).cwiseAbs().sum() ? e1 : e2;
}

bool is_euler_order(const std::string& name) {
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"})
    if (name == order) return true;
  return false;
}

int rotation_channels(const std::string& mode) {
  if (mode == "QUATERNION" || mode == "AXIS_ANGLE") return 4;
  if (is_euler_order(mode)) return 3;
  throw_invalid_argument("rotation_mode",
                         "expected QUATERNION, AXIS_ANGLE or an Euler order (XYZ ... ZYX), got '" + mode + "'");
}

RowMatrix rotations_to_quaternions(const RowMatrix& values, const std::string& mode) {
  check_width(values, rotation_channels(mode), "values");
  if (mode == "QUATERNION") return values;
  RowMatrix out(values.rows(), 4);
  const bool axis_angle = mode == "AXIS_ANGLE";
  const EulerOrder order = axis_angle ? EulerOrder::kXYZ : euler_order_from_name(mode);
  for (Eigen::Index i = 0; i < values.rows(); ++i) {
    const Eigen::Quaterniond q =
        axis_angle ? axis_angle_quaternion(values(i, 0), Vec3(values(i, 1), values(i, 2), values(i, 3)))
                   : euler_quaternion(Vec3(values(i, 0), values(i, 1), values(i, 2)), order);
    out.row(i) << q.w(), q.x(), q.y(), q.z();
  }
  return out;
}

RowMatrix quaternions_to_rotations(const RowMatrix& quats, const std::string& mode, const Vec3* previous) {
  check_width(quats, 4, "quaternions");
  const int channels = rotation_channels(mode);
  RowMatrix out(quats.rows(), channels);
  Vec3 prev = previous ? *previous : Vec3::Zero();
  for (Eigen::Index i = 0; i < quats.rows(); ++i) {
    Eigen::Quaterniond q(quats(i, 0), quats(i, 1), quats(i, 2), quats(i, 3));
    const double n = q.norm();
    if (!(n > 0.0) || !std::isfinite(n))
      throw_invalid_argument("quaternions", "row " + std::to_string(i) + " is not a rotation (zero or not finite)");
    q.coeffs() /= n;
    if (mode == "QUATERNION") {
      out.row(i) << q.w(), q.x(), q.y(), q.z();
    } else if (mode == "AXIS_ANGLE") {
      out.row(i) = quaternion_axis_angle(q).transpose();
    } else {
      prev = matrix_to_euler(q.toRotationMatrix(), euler_order_from_name(mode), (i > 0 || previous) ? &prev : nullptr);
      out.row(i) = prev.transpose();
    }
  }
  return out;
}

}  // namespace midimotion::core
