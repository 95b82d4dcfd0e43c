#include "midimotion/generate/quartic.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::generate {

double QuarticSegment::value(double u) const {
  const double u2 = u * u;
  return p0 + u2 * (0.5 * a + u * ((4.0 * d - a) + u * (0.5 * a - 3.0 * d)));
}

double QuarticSegment::d1(double u) const {
  // u (1 - u) (a (1 - u) + (12 d - a) u), expanded for accuracy near the ends.
  return u * (a + u * ((12.0 * d - 3.0 * a) + u * (2.0 * a - 12.0 * d)));
}

double QuarticSegment::d2(double u) const {
  return a + u * (2.0 * (12.0 * d - 3.0 * a) + u * 3.0 * (2.0 * a - 12.0 * d));
}

double clamp_start_accel(double a, double d, bool* clamped) {
  const double lo = std::min(0.0, 12.0 * d);
  const double hi = std::max(0.0, 12.0 * d);
  const double c = std::clamp(a, lo, hi);
  // Rounding of the carried value must not count as a clamp.
  const double tol = 1e-12 + 1e-9 * (std::abs(a) + 12.0 * std::abs(d));
  if (clamped) *clamped = std::abs(c - a) > tol;
  return c;
}

QuarticCurve::QuarticCurve(std::vector<double> times, std::vector<double> values,
                           double start_accel)
    : times_(std::move(times)), values_(std::move(values)) {
  if (times_.empty()) core::throw_invalid_argument("times", "a curve needs at least one control point");
  if (times_.size() != values_.size()) core::throw_invalid_argument("values", "must have as many entries as times");
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]) || !std::isfinite(values_[i]))
      core::throw_invalid_argument("times[" + std::to_string(i) + "]", "control points must be finite");
    if (i > 0 && !(times_[i] > times_[i - 1]))
      core::throw_invalid_argument("times[" + std::to_string(i) + "]", "control times must be strictly increasing");
  }
  if (!std::isfinite(start_accel)) core::throw_invalid_argument("start_accel", "must be finite");
  const std::size_t n = segments();
  accel_.resize(n);
  clamped_.assign(n, 0);
  // The carried acceleration, converted to the next segment's u units.
  double carry = n > 0 ? start_accel * (times_[1] - times_[0]) * (times_[1] - times_[0]) : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = values_[k + 1] - values_[k];
    bool was_clamped = false;
    const double a = clamp_start_accel(carry, d, &was_clamped);
    accel_[k] = a;
    if (was_clamped) {
      clamped_[k] = 1;
      ++clamps_;
    }
    if (k + 1 < n) {
      const double r = (times_[k + 2] - times_[k + 1]) / (times_[k + 1] - times_[k]);
      carry = (a - 12.0 * d) * r * r;
    }
  }
}

long QuarticCurve::find(double t) const {
  if (t < times_.front()) return -1;
  if (t >= times_.back()) return static_cast<long>(segments());
  auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return static_cast<long>(it - times_.begin()) - 1;
}

double QuarticCurve::value(double t) const {
  const long k = find(t);
  if (k < 0) return values_.front();
  if (k >= static_cast<long>(segments())) return values_.back();
  const double T = times_[k + 1] - times_[k];
  return QuarticSegment{values_[k], values_[k + 1] - values_[k], accel_[k]}.value((t - times_[k]) / T);
}

double QuarticCurve::velocity(double t) const {
  const long k = find(t);
  if (k < 0 || k >= static_cast<long>(segments())) return 0.0;
  const double T = times_[k + 1] - times_[k];
  return QuarticSegment{values_[k], values_[k + 1] - values_[k], accel_[k]}.d1((t - times_[k]) / T) / T;
}

double QuarticCurve::acceleration(double t) const {
  const long k = find(t);
  if (k < 0 || k >= static_cast<long>(segments())) return 0.0;
  const double T = times_[k + 1] - times_[k];
  return QuarticSegment{values_[k], values_[k + 1] - values_[k], accel_[k]}.d2((t - times_[k]) / T) /
         (T * T);
}

void QuarticCurve::sample(double fps, Eigen::Index frames, double* values, double* velocities,
                          Eigen::Index stride) const {
  // Frame times increase, so the segment index only moves forward.
  const long n = static_cast<long>(segments());
  long k = -1;
  for (Eigen::Index i = 0; i < frames; ++i) {
    const double t = static_cast<double>(i) / fps;
    while (k < n && t >= times_[k + 1]) ++k;
    double v = 0.0, dv = 0.0;
    if (k < 0) {
      v = values_.front();
    } else if (k >= n) {
      v = values_.back();
    } else {
      const double T = times_[k + 1] - times_[k];
      const QuarticSegment s{values_[k], values_[k + 1] - values_[k], accel_[k]};
      const double u = (t - times_[k]) / T;
      v = s.value(u);
      dv = s.d1(u) / T;
    }
    if (values) values[i * stride] = v;
    if (velocities) velocities[i * stride] = dv;
  }
}

}  // namespace midimotion::generate
