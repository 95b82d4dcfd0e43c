// The metre of a track: its beats in seconds, with their place in the bar,
// and the metric position and strength of a time (issue 10).
//
// A Meter is a beat grid: beat k lies at beat_s[k] seconds on the track's
// timeline (the same timeline as its notes), is beat beat_in_bar[k] of its
// bar (0 = the downbeat) and its bar has beats_in_bar[k] beats. The SMF
// reader makes it from the tempo map and the time signatures
// (io::meter_of, for the tracks with notes); a track made in memory has an
// empty one (no metre known).
//
// Decisions [D]:
// - A beat is the time signature's denominator note (6/8: six eighths), so
//   the grid follows the file's notation; compound metres get their groups
//   of three from beat_strength.
// - Between two beats the position is linear in seconds (a tempo change
//   inside a beat bends it slightly; the beats themselves are exact).
// - Times before the first beat or at or after the last have no metric
//   position (known = false, every value 0).
// - Strength (beat_strength): 1 on the downbeat; 0.5 on the middle of an
//   even bar of 4 or more beats (4/4: beat 3) or on every third beat of a
//   compound bar (6/8, 9/8, 12/8: beats 4, 7, 10); 0.25 on the other beats.
//   metric_position gives a time within 1/8 beat of a beat that beat's
//   strength, within 1/8 beat of a half-beat 0.125, otherwise 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace midimotion::core {

struct Meter {
  std::vector<double> beat_s;               // seconds, finite, strictly increasing
  std::vector<std::uint8_t> beat_in_bar;    // 0 .. beats_in_bar - 1 (0 = downbeat)
  std::vector<std::uint8_t> beats_in_bar;   // 1..255: the bar's numerator

  std::size_t size() const { return beat_s.size(); }
  bool empty() const { return beat_s.empty(); }
  void push_back(double t_s, int beat, int beats);
  // The same grid moved by -start_s (for an excerpt starting at start_s).
  Meter shifted(double start_s) const;
  // Throws core::Error(kInvalidArgument) naming `field` and the broken rule.
  void validate(const char* field = "meter") const;
};

struct MetricPosition {
  bool known = false;
  double beat_phase = 0.0;  // beats from the nearest beat, [-0.5, 0.5); 0 = on it
  double bar_phase = 0.0;   // fraction of the bar since its downbeat, [0, 1)
  double strength = 0.0;    // [0, 1], see above
};

// Strength of beat `beat` (0-based) of a bar of `beats` beats.
double beat_strength(int beat, int beats);
// The metric position of time t_s (seconds) on the grid.
MetricPosition metric_position(const Meter& meter, double t_s);

}  // namespace midimotion::core
