// The sustain pedal of a track (MIDI controller 64) as the intervals it is
// held, on the same timeline as its notes (issue 10: a cue musicians hear).
//
// Interval k is [down_s[k], up_s[k]) seconds. The SMF reader fills it
// (io::pedal_of) for every track with notes; notes made in memory have an
// empty one (no pedal, or none known).
//
// Decisions [D]:
// - Held means a controller-64 value of 64 or more (the MIDI 1.0 rule for
//   switch controllers: 0-63 off, 64-127 on); a half-pedal value of a
//   continuous recording counts by the same threshold.
// - Intervals are disjoint and sorted; a press and a release at the same
//   instant make no interval. A pedal still held at the end of the music
//   is released there (io::pedal_of: at the song's last track end).
// - A press is the start of an interval: the moment a pianist catches the
//   new harmony (legato pedalling re-presses just after the chord).
#pragma once

#include <cstddef>
#include <vector>

namespace midimotion::core {

struct Pedal {
  std::vector<double> down_s;  // seconds, finite, strictly increasing
  std::vector<double> up_s;    // seconds, down_s[k] < up_s[k] <= down_s[k + 1]

  std::size_t size() const { return down_s.size(); }
  bool empty() const { return down_s.empty(); }
  void push_back(double down, double up);
  // The same intervals moved by -start_s (for an excerpt starting at start_s).
  Pedal shifted(double start_s) const;
  // Whether the pedal is held at t_s (inside an interval, its press included).
  bool held_at(double t_s) const;
  // Seconds from t_s to the nearest press (negative: the press came before);
  // `none` when there is no press at all.
  double to_nearest_press(double t_s, double none) const;
  // Throws core::Error(kInvalidArgument) naming `field` and the broken rule.
  void validate(const char* field = "pedal") const;
};

}  // namespace midimotion::core
