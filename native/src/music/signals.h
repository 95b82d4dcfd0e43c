// Internal to the music module: the checked track and the continuous
// signals of SPEC 3 (held and smoothed pitch contour, loudness), evaluated at
// sorted times by sweeps, plus time-integral prefix sums on a fine grid.
#pragma once

#include <vector>

#include "midimotion/core/params.h"
#include "midimotion/core/types.h"

namespace midimotion::music::detail {

// Notes sorted by onset, checked, with their onset groups (see features.h).
struct Track {
  std::vector<double> on, off, amp;  // amp = velocity / 127
  std::vector<int> pitch;
  // Onset groups: first onset, highest pitch, latest offset of the group.
  std::vector<double> group_on, group_last_off;
  std::vector<double> group_pitch;
  // Onsets and offsets in time order (an onset before an offset at the same
  // time): type 0 onset, 1 offset, of note `note`.
  struct Event { double time; int type; std::size_t note; };
  std::vector<Event> events;

  bool empty() const { return on.empty(); }
  double last_offset() const;
};

// Throws kInvalidArgument naming notes[i] for a bad note.
Track make_track(const core::NoteArrays& notes);

// Sorted times: either an array or the uniform grid first + i * step.
struct Times {
  const double* array = nullptr;
  double first = 0.0, step = 0.0;
  double operator[](std::size_t i) const {
    return array ? array[i] : first + static_cast<double>(i) * step;
  }
};

// p(t) at n sorted times into out[0..n-1] (see features.h for the kernel).
void contour_at(const Track& tr, double smoothing_width_s, Times t, std::size_t n, double* out);
// L(t) at n sorted times into out; kappa = 1 for non-decaying notes.
void loudness_at(const Track& tr, double kappa, Times t, std::size_t n, double* out);

// A signal sampled at the midpoints of a fine grid (sample k covers
// [t0 + k/R, t0 + (k+1)/R)), integrated piecewise constant.
struct FineSeries {
  double t0 = 0.0;        // time of the grid's start
  double rate = 1000.0;   // R, samples per second
  double ref = 0.0;       // subtracted before summing squares (numerical accuracy)
  std::vector<double> x;  // samples at t0 + (k + 0.5) / R

  void set_reference();   // ref = mean of x
  double time_of(double position) const { return t0 + (position + 0.5) / rate; }
};

// Running integrals of x - ref and (x - ref)^2 from the grid's start up to a
// time that only moves forward, so a sliding window edge costs O(1)
// amortised and no prefix arrays are stored.
class RunningIntegral {
 public:
  explicit RunningIntegral(const FineSeries& s) : s_(s) {}
  // Integrals up to tau (>= the previous tau).
  void at(double tau, double& i1, double& i2);

 private:
  const FineSeries& s_;
  std::size_t k_ = 0;      // cells [0, k_) are summed
  double a1_ = 0.0, a2_ = 0.0;
};

// Mean and variance of x over [a, b] from the integrals at its two ends.
inline void window_stats(const FineSeries& s, double len, double a1, double a2, double b1, double b2,
                         double& mean, double& var) {
  const double m = (b1 - a1) / len;
  mean = m + s.ref;
  var = (b2 - a2) / len - m * m;
  if (var < 0.0) var = 0.0;
}

}  // namespace midimotion::music::detail
