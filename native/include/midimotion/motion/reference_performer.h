// The reference performer: a program that "dances" to a MIDI track by a
// small, documented rule set, so the project can ship SYNTHETIC example takes
// and test that learning recovers a performer's habits (issue 3 and 4).
//
// The rule, per take (everything random comes from one seeded core::Rng):
// 1. Onset groups: notes whose onsets lie within 20 ms of a group's first
//    onset form one group (as the music analysis does), with its top pitch
//    and its loudness lambda = sum of velocity / 127 of its notes.
// 2. Each group gets a score
//      loudness_accent_weight * [accent] + pitch_leap_weight * [leap]
//      + onset_weight + context_accent_weight * [context accent]
//      + leap_down_weight * [leap down] + phrase_end_weight * [phrase end]
//      + metric_weight * strength,
//    where [accent] = 1 when lambda rose by at least accent_threshold over
//    the previous group and is not below the next group's (a loudness
//    accent), and [leap] = 1 when the top pitch rose by at least
//    leap_semitones over the previous group's and is not below the next
//    group's (a melodic high point reached by a leap). [context accent] = 1
//    when lambda exceeds the mean lambda of the (up to) kContextGroups = 8
//    groups before it by at least accent_threshold and is not below the next
//    group's (an accent against its context, not only its neighbour);
//    [leap down] = 1 when the top pitch fell by at least leap_semitones from
//    the previous group's and is not above the next group's (a low point
//    reached by a leap); [phrase end] = 1 when the interval to the next
//    onset group is at least gap_factor times the mean inter-onset interval
//    of the (up to) 8 intervals before the group (the last note before a
//    breath; the last group of the music counts too); strength is the
//    metric strength of the group's onset on the notes' beat grid
//    (core::metric_position: 1 downbeat, 0.5 secondary, 0.25 other beats,
//    0.125 half beats, 0 elsewhere and without a grid), so strong beats
//    weigh more; with pedal_weight > 0 the score also adds pedal_weight *
//    [pedal], where [pedal] = 1 when the nearest sustain-pedal press
//    (notes.pedal, core/pedal.h) lies between 0.05 s before the onset and
//    0.3 s after it (a harmonic arrival that a pianist pedals; no pedal known:
//    0). A group with score >=
//    peak_threshold calls for a motion peak at its onset. Of two calls closer
//    than min_interval_s the higher score stays (the earlier on a tie).
// 3. Per hand, each call is skipped with skip_probability; the others move
//    by a normal timing error of sd timing_jitter_s (re-thinned to
//    min_interval_s / 2 after the move).
// 4. Placement, in the body frame (x to the performer's left, y up, z
//    forward; side s = +1 left, -1 right): the hand rests at
//    C = (s 0.25, -0.20, 0.30) m. A peak lies at
//      C + sigma d (s sin(theta), cos(theta), 0) + (0, 0, forward_m)
//    with reach d = reach_m + register_reach_m (pitch - 60) / 12
//                   + loudness_reach_m min(lambda, 1.5)
//                   + density_reach_m min(rho, 16) + N(0, spatial_jitter_m)
//    (rho: onset groups per second within +- 1 s of the peak's group)
//    (at least 0.05 m) and axis theta = direction_deg
//    + register_direction_deg (pitch - 60) / 12 from straight up towards the
//    hand's side, with sigma = +1, -1, +1, ... alternating over the hand's
//    peaks: the hand swings out-and-up, then in-and-down, through its rest
//    point C, so C stays close to the take's mean position and every peak
//    is a maximum of dist (SPEC 2) and nothing else is. Between consecutive
//    peaks the hand passes through C at the midpoint time; before the first
//    and after the last peak it rests at C.
//    Every point is pulled inside 0.95 arm_length_m of the shoulder
//    (s 0.18, 0, 0).
// 5. Each axis moves between consecutive points by a half-cosine ease,
//    (1 - cos(pi u)) / 2, so the velocity is 0 at every point and the motion
//    is smooth (C1).
// Takes of the same piece differ only by the seed (skips and jitter).
#pragma once

#include <cstdint>
#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::motion {

struct PerformerHabits {
  double loudness_accent_weight = 1.0;  // >= 0: score of a loudness accent
  double pitch_leap_weight = 1.0;       // >= 0: score of a melodic high point reached by a leap
  double onset_weight = 0.0;            // >= 0: score of every onset group (pulse following)
  double accent_threshold = 0.12;       // loudness units (velocity / 127 summed); > 0
  double leap_semitones = 3.0;          // semitones; > 0
  double peak_threshold = 0.5;          // score that calls for a peak; > 0
  double min_interval_s = 0.3;          // s; >= 0
  double timing_jitter_s = 0.03;        // s, sd per peak and take; >= 0
  double skip_probability = 0.1;        // [0, 1)
  double reach_m = 0.25;                // m, base peak distance from the rest point; > 0
  double register_reach_m = 0.04;       // m per octave above middle C (negative below)
  double loudness_reach_m = 0.12;       // m per loudness unit
  double spatial_jitter_m = 0.01;       // m, sd of the reach per peak; >= 0
  double direction_deg = 60.0;          // axis from straight up towards the hand's side
  double register_direction_deg = 10.0; // axis tilt per octave
  double forward_m = 0.05;              // z of a peak over the rest point
  double arm_length_m = 0.6;            // shoulder to wrist; > 0.3
  // Further habits (0 = not followed; the defaults reproduce the takes made
  // before they existed, random draws included).
  double context_accent_weight = 0.0;   // >= 0: score of an accent against the last 8 groups
  double leap_down_weight = 0.0;        // >= 0: score of a low point reached by a leap down
  double phrase_end_weight = 0.0;       // >= 0: score of the last group before a gap
  double gap_factor = 2.0;              // a gap is this times the recent mean IOI; > 1
  double density_reach_m = 0.0;         // m per onset group per second around the peak
  double metric_weight = 0.0;           // >= 0: score per unit of metric strength of the onset
  double pedal_weight = 0.0;            // >= 0: score of a group that a pedal press follows

  template <class V>
  void visit(V&& v) {
    v("loudness_accent_weight", loudness_accent_weight);
    v("pitch_leap_weight", pitch_leap_weight);
    v("onset_weight", onset_weight);
    v("accent_threshold", accent_threshold);
    v("leap_semitones", leap_semitones);
    v("peak_threshold", peak_threshold);
    v("min_interval_s", min_interval_s);
    v("timing_jitter_s", timing_jitter_s);
    v("skip_probability", skip_probability);
    v("reach_m", reach_m);
    v("register_reach_m", register_reach_m);
    v("loudness_reach_m", loudness_reach_m);
    v("spatial_jitter_m", spatial_jitter_m);
    v("direction_deg", direction_deg);
    v("register_direction_deg", register_direction_deg);
    v("forward_m", forward_m);
    v("arm_length_m", arm_length_m);
    v("context_accent_weight", context_accent_weight);
    v("leap_down_weight", leap_down_weight);
    v("phrase_end_weight", phrase_end_weight);
    v("gap_factor", gap_factor);
    v("density_reach_m", density_reach_m);
    v("metric_weight", metric_weight);
    v("pedal_weight", pedal_weight);
  }
  // Throws core::Error(kInvalidArgument) naming the field.
  void validate() const;
};

struct Performance {
  core::Take take;  // body frame, metres; take time = music time + offset_s
  std::vector<double> called_s;                 // the music's calls (step 2), music seconds
  std::vector<double> left_peaks_s, right_peaks_s;  // this take's peaks (step 3), music seconds
};

class ReferencePerformer {
 public:
  explicit ReferencePerformer(PerformerHabits habits = {});
  const PerformerHabits& habits() const { return habits_; }

  // The calls of step 2 (deterministic: no randomness).
  std::vector<double> calls(const core::NoteArrays& notes) const;

  // One take at fps with `frames` frames; frames = -1 covers the music plus
  // offset_s before it and one second after its last offset. offset_s >= 0 is
  // the take time at which the music starts. `program` is recorded in the
  // source text only (the rule does not depend on the instrument).
  Performance perform(const core::NoteArrays& notes, int program, std::uint64_t seed, double fps,
                      Eigen::Index frames, double offset_s = 0.0) const;

 private:
  PerformerHabits habits_;
};

}  // namespace midimotion::motion
