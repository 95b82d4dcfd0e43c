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

QuarticChain::QuarticChain(double start_accel) : start_accel_(start_accel) {
  if (!std::isfinite(start_accel)) core::throw_invalid_argument("start_accel", "must be finite");
}

void QuarticChain::append(double t, double value) {
  if (!std::isfinite(t)) core::throw_invalid_argument("t", "control times must be finite");
  if (!std::isfinite(value)) core::throw_invalid_argument("value", "control points must be finite");
  if (!times_.empty() && !(t > times_.back()))
    core::throw_invalid_argument("t", "control times must be strictly increasing (" + std::to_string(t) +
                                          " after " + std::to_string(times_.back()) + ")");
  times_.push_back(t);
  values_.push_back(value);
  const std::size_t n = segments();
  if (n == 0) return;
  const std::size_t k = n - 1;  // the new segment
  // The carried acceleration, converted to the new segment's u units.
  double carry;
  if (k == 0) {
    carry = start_accel_ * (times_[1] - times_[0]) * (times_[1] - times_[0]);
  } else {
    const double r = (times_[k + 1] - times_[k]) / (times_[k] - times_[k - 1]);
    carry = (accel_[k - 1] - 12.0 * (values_[k] - values_[k - 1])) * r * r;
  }
  bool was_clamped = false;
  accel_.push_back(clamp_start_accel(carry, values_[k + 1] - values_[k], &was_clamped));
  clamped_.push_back(was_clamped ? 1 : 0);
  if (was_clamped) ++clamps_;
}

long QuarticChain::find(double t) const {
  if (t < times_.front()) return -1;
  if (t >= times_.back()) return static_cast<long>(segments());
  auto it = std::upper_bound(times_.begin(), times_.end(), t);
  return static_cast<long>(it - times_.begin()) - 1;
}

QuarticSegment QuarticChain::segment(long k) const {
  return QuarticSegment{values_[k], values_[k + 1] - values_[k], accel_[k]};
}

double QuarticChain::value(double t) const {
  if (times_.empty()) return 0.0;
  const long k = find(t);
  if (k < 0) return values_.front();
  if (k >= static_cast<long>(segments())) return values_.back();
  return segment(k).value((t - times_[k]) / duration(k));
}

double QuarticChain::velocity(double t) const {
  if (times_.empty()) return 0.0;
  const long k = find(t);
  if (k < 0 || k >= static_cast<long>(segments())) return 0.0;
  const double T = duration(k);
  return segment(k).d1((t - times_[k]) / T) / T;
}

double QuarticChain::acceleration(double t) const {
  if (times_.empty()) return 0.0;
  const long k = find(t);
  if (k < 0 || k >= static_cast<long>(segments())) return 0.0;
  const double T = duration(k);
  return segment(k).d2((t - times_[k]) / T) / (T * T);
}

void QuarticChain::sample(double fps, Eigen::Index frames, double* values, double* velocities,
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
      const double T = duration(k);
      const QuarticSegment s = segment(k);
      const double u = (t - times_[k]) / T;
      v = s.value(u);
      dv = s.d1(u) / T;
    }
    if (values) values[i * stride] = v;
    if (velocities) velocities[i * stride] = dv;
  }
}

QuarticCurve::QuarticCurve(std::vector<double> times, std::vector<double> values, double start_accel) {
  if (times.empty()) core::throw_invalid_argument("times", "a curve needs at least one control point");
  if (times.size() != values.size()) core::throw_invalid_argument("values", "must have as many entries as times");
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || !std::isfinite(values[i]))
      core::throw_invalid_argument("times[" + std::to_string(i) + "]", "control points must be finite");
    if (i > 0 && !(times[i] > times[i - 1]))
      core::throw_invalid_argument("times[" + std::to_string(i) + "]", "control times must be strictly increasing");
  }
  chain_ = QuarticChain(start_accel);
  for (std::size_t i = 0; i < times.size(); ++i) chain_.append(times[i], values[i]);
}

}  // namespace midimotion::generate
