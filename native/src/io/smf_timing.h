// Tick <-> seconds conversion for SMF (internal to the io module).
//
// A tempo map is a list of segments, each starting at a tick with a tempo in
// microseconds per quarter note. The time of a tick is accumulated exactly
// as an integer count of "tick-microseconds" (ticks * us per quarter) and
// divided once, so thousands of tempo changes add no rounding drift.
#pragma once

#include <cstdint>
#include <vector>

#include "midimotion/io/smf.h"

namespace midimotion::io::detail {

#if defined(__SIZEOF_INT128__)
using Wide = __int128;
#else
using Wide = long double;
#endif

class Timing {
 public:
  // Tempo events must be sorted by tick (stable); later events at the same
  // tick win. Ignored for SMPTE divisions.
  Timing(const Division& division, const TempoChange* tempos, std::size_t count);

  double seconds(std::int64_t tick) const;
  // Converts n ticks; fastest when they ascend (a cursor follows them).
  void seconds(const std::int64_t* ticks, double* out, std::size_t n) const;
  std::int64_t tick(double seconds) const;

 private:
  double from_segment(std::size_t k, std::int64_t tick) const;
  std::size_t find(std::int64_t tick) const;

  bool smpte_ = false;
  double ticks_per_second_ = 0.0;  // SMPTE only
  double denom_ = 1.0;             // ticks per quarter * 1e6
  std::vector<std::int64_t> start_tick_;
  std::vector<std::int64_t> us_;
  std::vector<Wide> base_;  // tick-microseconds at each segment start
};

}  // namespace midimotion::io::detail
