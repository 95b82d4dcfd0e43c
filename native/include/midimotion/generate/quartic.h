// Quartic interpolation between extrema (SPEC 5 step 7, thesis 4.2.4).
//
// Every control point of a generated hand curve is an extremum (a motion
// peak or a minimum), so the velocity is zero at each one. Between control
// points P0 and P1 (one axis), with D = P1 - P0 and u in [0, 1]:
//
//   p(u) = P0 + (a/2) u^2 + (4D - a) u^3 + (a/2 - 3D) u^4
//
// meets p(0) = P0, p(1) = P1, p'(0) = p'(1) = 0, p''(0) = a and ends with
// p''(1) = a - 12 D (derivatives in u). Its velocity factors as
// p'(u) = u (1 - u) (a (1 - u) + (12 D - a) u), so the segment stays between
// P0 and P1 (no overshoot) iff a lies between 0 and 12 D. Inside that range
// the peak |p'| is at most 16/9 |D| (reached at a = 0 and a = 12 D: the
// "1.78" of SPEC 5 step 2) and the peak |p''| is 12 |D| (the "12").
//
// Segments are chained so that the acceleration is continuous in time: a
// segment of duration T ending with second derivative a - 12 D (per u^2)
// hands the next segment, of duration T', a_next = (a - 12 D) (T' / T)^2
// [D: the thesis carries a per segment without the time factor]. When a
// carried a falls outside [0, 12 D] (order-aware: [12 D, 0] for D < 0, {0}
// for D = 0) it is clamped into it and the clamp is counted: the curve is
// C1 everywhere and C2 except at the counted clamps.
#pragma once

#include <cstdint>
#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::generate {

// The factors of SPEC 5 step 2 for a segment whose acceleration lies in its
// no-overshoot range: peak |velocity| <= kQuarticSpeedFactor |D| / T and
// peak |acceleration| <= kQuarticAccelFactor |D| / T^2.
inline constexpr double kQuarticSpeedFactor = 16.0 / 9.0;  // 1.777...
inline constexpr double kQuarticAccelFactor = 12.0;

// One segment in its own parameter u in [0, 1] (derivatives in u).
struct QuarticSegment {
  double p0 = 0.0;  // value at u = 0
  double d = 0.0;   // P1 - P0
  double a = 0.0;   // p''(0), per u^2

  double value(double u) const;
  double d1(double u) const;  // dp/du
  double d2(double u) const;  // d2p/du2
  double end_accel() const { return a - 12.0 * d; }  // p''(1)
};

// Clamps a start acceleration into the no-overshoot range of a segment with
// rise d; sets *clamped when the value moved by more than rounding.
double clamp_start_accel(double a, double d, bool* clamped);

// A curve through control points (t_i, p_i) with zero velocity at each,
// built one control point at a time: append(t, p) adds the segment from the
// last point to (t, p), its start acceleration carried from the segment
// before (clamped and counted as above). Before the first control time the
// curve holds p_0; after the last it holds p_n.
//
// Appending never changes the curve at or before the last control time it
// had (a segment depends only on the points before it): only the hold after
// the old last point is replaced. QuarticCurve is this chain built at once.
class QuarticChain {
 public:
  // start_accel: the acceleration at the first point, units per s^2; finite.
  explicit QuarticChain(double start_accel = 0.0);

  // t in seconds, finite and after the last control time; value finite.
  // Throws InvalidArgument naming `t` or `value`.
  void append(double t, double value);

  double value(double t) const;
  double velocity(double t) const;      // per second
  double acceleration(double t) const;  // per second^2

  // Samples frames i = 0..frames-1 at t = i / fps: values and velocities
  // (either pointer may be null); stride is the distance between outputs.
  void sample(double fps, Eigen::Index frames, double* values, double* velocities,
              Eigen::Index stride = 1) const;

  bool empty() const { return times_.empty(); }
  double start_accel() const { return start_accel_; }
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& values() const { return values_; }
  // Start acceleration of each segment, per u^2, after clamping.
  const std::vector<double>& segment_accel() const { return accel_; }
  // 1 where the carried acceleration was clamped at a segment's start.
  const std::vector<std::uint8_t>& clamped() const { return clamped_; }
  int clamps() const { return clamps_; }
  std::size_t segments() const { return times_.empty() ? 0 : times_.size() - 1; }

 private:
  // Segment holding t (times_[k] <= t < times_[k+1]) or -1 / segments() outside.
  long find(double t) const;
  QuarticSegment segment(long k) const;
  double duration(long k) const { return times_[k + 1] - times_[k]; }

  double start_accel_ = 0.0;  // per s^2
  std::vector<double> times_, values_, accel_;
  std::vector<std::uint8_t> clamped_;
  int clamps_ = 0;
};

// A curve through control points (t_i, p_i) with zero velocity at each,
// built from chained quartic segments (a QuarticChain given every point at
// once). Before the first control time the curve holds p_0; after the last
// it holds p_n.
class QuarticCurve {
 public:
  QuarticCurve() = default;
  // times strictly increasing (seconds), values the same length (>= 1);
  // start_accel is the acceleration at the first point in units per s^2.
  // Throws InvalidArgument naming the field on bad input.
  QuarticCurve(std::vector<double> times, std::vector<double> values, double start_accel = 0.0);

  double value(double t) const { return chain_.value(t); }
  double velocity(double t) const { return chain_.velocity(t); }          // per second
  double acceleration(double t) const { return chain_.acceleration(t); }  // per second^2

  // Samples frames i = 0..frames-1 at t = i / fps: values and velocities
  // (either pointer may be null); stride is the distance between outputs.
  void sample(double fps, Eigen::Index frames, double* values, double* velocities,
              Eigen::Index stride = 1) const {
    chain_.sample(fps, frames, values, velocities, stride);
  }

  const std::vector<double>& times() const { return chain_.times(); }
  const std::vector<double>& values() const { return chain_.values(); }
  // Start acceleration of each segment, per u^2, after clamping.
  const std::vector<double>& segment_accel() const { return chain_.segment_accel(); }
  // 1 where the carried acceleration was clamped at a segment's start.
  const std::vector<std::uint8_t>& clamped() const { return chain_.clamped(); }
  int clamps() const { return chain_.clamps(); }
  std::size_t segments() const { return chain_.segments(); }
  const QuarticChain& chain() const { return chain_; }

 private:
  QuarticChain chain_;
};

}  // namespace midimotion::generate
