// Prominent local extrema of a sampled series (shared by music and motion
// analysis, SPEC 2 and 3).
//
// A local maximum is a run of equal samples whose neighbouring runs on both
// sides are lower; a run touching either end of the series is never an
// extremum (the series is not known beyond its ends). Its prominence is its
// height minus the higher of its two bases, where a base is the lowest sample
// between the run and the nearest strictly higher sample on that side (or the
// end of the series), as in the usual topographic definition (and SciPy's
// peak_prominences). Minima are the maxima of the negated series.
//
// Work is O(n): the series is first reduced to its turning points, then the
// bases are found with one monotone stack per direction.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace midimotion::core {

struct Extremum {
  double position;    // sample index; the middle of a plateau may be a half index
  double value;       // the sample value
  double prominence;  // >= 0, in the series' units
};

struct ExtremaResult {
  std::vector<Extremum> maxima;  // in increasing position
  std::vector<Extremum> minima;  // in increasing position
};

// Extrema of x[0..n-1] whose prominence is at least min_prominence (>= 0).
ExtremaResult find_extrema(const double* x, Eigen::Index n, double min_prominence);

}  // namespace midimotion::core
