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

  bool empty() const { return on.empty(); }
  double last_offset() const;
};

// Throws kInvalidArgument naming notes[i] for a bad note.
Track make_track(const core::NoteArrays& notes);

// p(t) at sorted times (see features.h for the kernel).
std::vector<double> contour_at(const Track& tr, double smoothing_width_s, const double* t,
                               std::size_t n);
// L(t) at sorted times; kappa = 1 for non-decaying notes.
std::vector<double> loudness_at(const Track& tr, double kappa, const double* t, std::size_t n);

// A signal sampled at the midpoints of a fine grid, with prefix integrals
// of x - ref and (x - ref)^2 so window means and variances cost O(1).
struct FineSeries {
  double t0 = 0.0;        // time of the grid's start (sample k covers [t0 + k/R, t0 + (k+1)/R))
  double rate = 1000.0;   // R, samples per second
  double ref = 0.0;       // reference subtracted before summing (numerical accuracy)
  std::vector<double> x;  // samples at t0 + (k + 0.5) / R
  std::vector<double> s1, s2;  // prefix integrals, size x.size() + 1

  void build_prefix();
  double time_of(double position) const { return t0 + (position + 0.5) / rate; }
  // Mean and variance of x over [a, b], b > a, as time averages.
  void window(double a, double b, double& mean, double& var) const;

 private:
  void integrals(double tau, double& i1, double& i2) const;
};

}  // namespace midimotion::music::detail
