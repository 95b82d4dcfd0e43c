// Music analysis (SPEC 3, thesis 3.3): the per-frame inputs of the spatial
// (41) and temporal (22) networks, computed from the notes of one track.
//
// Frame grid: frame i is at music time t_i = i / fps seconds (i = 0..frames-1).
//
// These features know the whole file in advance (windows look ahead: the
// centred smoothing, extrema, "time to next", phrases, the cues of the next
// group). MusicParams::causal = 1 computes the same columns from the music
// heard up to each frame only, for live mode: music/causal_features.h lists
// every window that changes.
//
// Every continuous quantity is evaluated at exact times, never by scanning
// the frames, so the features at a given time do not depend on the frame
// rate. The work is a few sweeps over the notes and the frames:
// O(notes + (frames + fine samples) * notes within +- smoothing / 2).
// Measured: about 14 ms of computation for a dense 3-minute track (3960
// notes, 16 a second plus chords) at 60 fps.
//
// Decisions [D] taken here (SPEC 3 leaves them open):
// - Simultaneous onsets: notes whose onsets lie within kChordTolerance_s
//   (20 ms, about the limit at which onsets are heard as one) of the first
//   onset of a group form one onset group (a chord, or a slightly rolled
//   one). The contour steps at the group's first onset to the group's highest
//   pitch. Inter-onset intervals (phrases) are taken between groups; density
//   counts every note.
// - Contour before the first onset holds the first group's pitch; with no
//   notes at all the contour is 0 and every feature is 0 or the cap.
// - Smoothing: the held contour r(t) (a step function) is convolved in
//   continuous time with a centred triangular kernel whose full base width is
//   contour_smoothing_s (half width h = width / 2). 0 leaves the steps.
// - Loudness: a note sounds on [onset, offset). Sustain::kAuto makes notes
//   non-decaying for GM programs (0-based) 16-23 organ, 40-44 bowed strings
//   and tremolo strings (45 pizzicato, 46 harp and 47 timpani are plucked or
//   struck, so they decay), 48-54 ensembles and voices (55 orchestra hit
//   decays), 56-63 brass, 64-71 reed, 72-79 pipe, 80-87 synth lead, 88-95
//   synth pad; every other program decays. The channel is not consulted.
// - Window statistics (inputs 24-35) are time averages over each window,
//   mean = (1/|W|) integral of x, variance = mean of (x - mean)^2, with x
//   sampled at kFineRate_hz (1 kHz, sample j at (j + 0.5) / 1000 s,
//   independent of fps) and held over its 1 ms cell; the integrals up to the
//   four window edges are running sums that only move forward with t (no
//   per-frame scans, no stored prefix arrays); a window edge inside a cell
//   takes the fraction of the cell it covers.
// - Windows: W1 = [t - T_W, t - T_2), W2 = [t - T_2, t - T_3),
//   W3 = [t - T_3, t] for counting onsets; a window reaching before time 0
//   keeps its full duration (the music there is silence, held contour).
// - Contour and loudness extrema (peaks) are found on the same 1 kHz samples
//   with core::find_extrema (prominence as in SciPy; plateaus give their
//   middle; runs touching the ends of the analysed span are not extrema).
//   The span is [min(0, first onset) - T_W - 1 s, max(last frame, last
//   offset) + 1 s]; outside the notes both series are constant, so the span
//   does not move any extremum.
// - Flags (36, 37): +1 when a maximum lies within [t - dt, t + dt], -1 when a
//   minimum does, and when both do the nearer one wins (a tie gives +1).
// - Inputs 38/39: the most recent maximum at or before t and the first
//   minimum after it (that minimum may lie after t); no such maximum or no
//   such minimum gives the cap.
// - Temporal inputs: maxima at or before t for "time since" (most recent
//   first), the first maximum strictly after t for "time to next". Missing
//   maxima give the cap, and every time is clamped to at most the cap so a
//   very old peak and a missing one look alike (bounded inputs).
// - Phrases: IOIs between consecutive onset groups; an IOI above
//   phrase_factor times their mean ends a phrase. The phrase end is the
//   latest offset among the notes of its last onset group, clamped to the
//   next phrase's first onset; the last phrase ends at its last group's
//   latest offset. Every phrase end (the last one too) sets the flag within
//   end +- dt. Phrase k owns [its first onset, next phrase's first onset)
//   (the gap belongs to it); times before the first onset belong to the
//   first phrase, times after the last onset to the last. With fewer than
//   two onset groups the whole track is one phrase.
//
// Note-level cues (MusicParams::note_cues = 1; beyond the thesis, issue 10).
// The thesis's inputs describe the music through smoothed curves and their
// extrema, so the onset a performer moves on, and whether it is an accent,
// a leap or the last note before a breath, is only implicit; and their
// absolute values (tempo, register, velocity range) differ from file to
// file. The cues describe the onset group nearest to t, in terms that carry
// over from one piece to another. The same 13 columns are appended to the
// spatial (after its 41) and the temporal (after its 22) inputs, in the
// order of namespace cues below. Decisions [D]:
// - The onset group (see above) nearest to t; at an exact midpoint the
//   earlier. Its signed offset t - onset (clamped to +-0.5 s) and a
//   proximity max(0, 1 - |t - onset| / 0.25 s), a triangle that lets a
//   small network say "on an onset" without computing |x|.
// - Loudness of a group: lambda = sum of velocity / 127 of its notes (as the
//   loudness L(t) counts them). Cues: lambda minus the previous group's
//   (silence before the first: 0), minus the mean of the up to 8 previous
//   groups (the context; 0 without any), and minus the next group's (0
//   after the last). Velocity differences, not velocities, so a file's
//   overall level does not read as style.
// - Intervals: the top pitch minus the previous group's and the next
//   group's top pitch minus this one, semitones, signed (up positive),
//   clamped to +-24; 0 at the ends.
// - Timing: the inter-onset interval before the group and the gap to the
//   next onset (the whole file is known in advance), seconds, clamped to 4 s
//   (the value at the ends); and log2 of the gap over the mean of the up to
//   8 previous inter-onset intervals, clamped to +-3 (0 without any): a
//   phrase boundary in the piece's own tempo.
// - Chord size: notes in the group, at most 8. Register: the top pitch
//   minus the mean top pitch of the track's groups, in octaves (per-piece
//   normalised). Density: onset groups within +-1 s of the group's onset,
//   per second.
// - The sustain pedal is described by its own cues (below).
// Cost: O(groups + frames log groups).
//
// Metric cues (MusicParams::metric_cues = 1; issue 10): 4 columns appended
// after the note-level cues (or after the thesis's inputs without them), in
// the order of namespace metric below, describing the same nearest onset
// group by its place on the notes' beat grid (core/meter.h: NoteArrays::
// meter, which the SMF reader fills from the tempo map and time
// signatures; its [D] decisions on beats, tempo changes, pickups and
// strength are there and in io/smf.h). Decisions [D]:
// - The group's first onset is placed on the grid: its signed distance to
//   the nearest beat in beats ([-0.5, 0.5)), the bar phase as cos and sin of
//   2 pi (fraction of the bar since the downbeat), so the downbeat has no
//   seam, and the metric strength (1 downbeat ... 0 off the grid).
// - No metre known (an empty grid: notes made in memory, an SMPTE file) or
//   a group before the first beat or after the last: all 4 columns are 0
//   (a bar phase of 0 would read cos 1, so the pair is 0 too).
// - A file with tempo changes keeps its beats exact (they come from the
//   tempo map); a performance recorded without a tempo map (the default
//   120 bpm, 4/4) gets a grid unrelated to the music, which the networks
//   must learn to ignore: the cues say where the notation puts an onset,
//   not where a listener hears the beat.
// - The cues are not standardised by piece_normalise (already relative).
//
// Sustain-pedal cues (MusicParams::pedal_cues = 1; issue 10): 2 columns
// appended to the temporal inputs only, after the metric cues (or after
// whichever cues come before), in the order of namespace pedal below,
// describing the same nearest onset group by the pedal around it
// (core/pedal.h: NoteArrays::pedal, which the SMF reader fills from
// controller 64). Decisions [D]:
// - Temporal inputs only: they say when a pianist-dancer moves. In the
//   spatial inputs too they cost the oscillation sizes of performers who
//   ignore the pedal (bench/fidelity: the accents performer's sqrt(mu_v) r
//   0.28 -> 0.09), because the pedal differs from piece to piece.
// - Held: 1 when the pedal is down at the group's first onset, else 0.
// - Press: seconds from the group's first onset to the nearest pedal press
//   (negative when the press came first), clamped to +-0.5 s; +0.5 with no
//   press at all. A pianist changing the pedal with the harmony presses just
//   after the new chord, so a small positive value marks a harmonic arrival.
// - Notes without a known pedal (made in memory, a file without controller
//   64) give 0 and +0.5 on every frame: columns the model learns to ignore.
// - Not for causal features (MusicParams::validate refuses the pair): live,
//   the press after an onset is not yet heard.
//
// Per-piece normalisation (MusicParams::piece_normalise = 1) [D]: each of
// the thesis's 41 spatial and 22 temporal columns is standardised over the
// piece's frames (population sd; a column constant to 1e-9 of its size is
// only centred, so it becomes 0); the cues, already relative, are not. The
// whole file is known in advance, in training and in generation alike.
// Contour and loudness (Features::contour, ::loudness) stay in their units.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/params.h"
#include "midimotion/core/types.h"

namespace midimotion::music {

inline constexpr int kSpatialInputs = 41;
inline constexpr int kTemporalInputs = 22;
inline constexpr int kWindowSamples = 10;           // p and L samples across W
inline constexpr int kPeakHistory = 10;             // maxima in the temporal inputs
inline constexpr double kChordTolerance_s = 0.02;   // onsets this close are one group
inline constexpr double kFineRate_hz = 1000.0;      // samples for window statistics and extrema

// Column indices into Features::spatial (0-based; SPEC numbers are 1-based).
namespace spatial {
inline constexpr int kPitch = 0;          // 10 samples of p, oldest first, the last at t
inline constexpr int kLoudness = 10;      // 10 samples of L
inline constexpr int kDensity = 20;       // W1, W2, W3; notes per second
inline constexpr int kPitchMean = 23;     // semitones
inline constexpr int kPitchVar = 26;      // semitones^2
inline constexpr int kLoudnessMean = 29;
inline constexpr int kLoudnessVar = 32;
inline constexpr int kPitchFlag = 35;     // -1, 0, +1
inline constexpr int kLoudnessFlag = 36;  // -1, 0, +1
inline constexpr int kPitchMaxToMin = 37;     // seconds
inline constexpr int kLoudnessMaxToMin = 38;  // seconds
inline constexpr int kPhraseEndFlag = 39;     // 0 or 1
inline constexpr int kPhraseDuration = 40;    // seconds
}  // namespace spatial

// Column indices into Features::temporal.
namespace temporal {
inline constexpr int kSincePitchMax = 0;      // 10 columns, most recent first, seconds
inline constexpr int kUntilPitchMax = 10;
inline constexpr int kSinceLoudnessMax = 11;  // 10 columns
inline constexpr int kUntilLoudnessMax = 21;
}  // namespace temporal

// Column indices of the note-level cues, counted from the first cue column
// (spatial column 41, temporal column 22, 0-based).
namespace cues {
inline constexpr int kOffset = 0;          // t - onset of the nearest group, s, [-0.5, 0.5]
inline constexpr int kProximity = 1;       // [0, 1]
inline constexpr int kLoudnessRise = 2;    // lambda - previous lambda
inline constexpr int kLoudnessContext = 3; // lambda - mean of up to 8 previous
inline constexpr int kLoudnessOverNext = 4;  // lambda - next lambda
inline constexpr int kIntervalFromPrev = 5;  // semitones, [-24, 24]
inline constexpr int kIntervalToNext = 6;    // semitones, [-24, 24]
inline constexpr int kIoiBefore = 7;       // s, [0, 4]
inline constexpr int kGapAfter = 8;        // s, [0, 4]
inline constexpr int kGapRatio = 9;        // log2, [-3, 3]
inline constexpr int kChordSize = 10;      // notes, [1, 8]
inline constexpr int kRegister = 11;       // octaves from the track's mean top pitch
inline constexpr int kDensity = 12;        // onset groups per second within +- 1 s
inline constexpr int kGroupColumns = 11;   // kLoudnessRise .. kDensity: per group
inline constexpr std::size_t kContextGroups = 8;
inline constexpr double kOffsetCap_s = 0.5, kProximityWidth_s = 0.25, kIntervalCap = 24.0;
inline constexpr double kIoiCap_s = 4.0, kRatioCap = 3.0, kChordCap = 8.0, kDensityHalf_s = 1.0;
}  // namespace cues

// Column indices of the metric cues, counted from the first metric column.
namespace metric {
inline constexpr int kBeatPhase = 0;  // beats from the nearest beat, [-0.5, 0.5)
inline constexpr int kBarCos = 1;     // cos(2 pi bar phase), [-1, 1]
inline constexpr int kBarSin = 2;     // sin(2 pi bar phase), [-1, 1]
inline constexpr int kStrength = 3;   // [0, 1]
}  // namespace metric

// Column indices of the sustain-pedal cues, counted from the first pedal column.
namespace pedal {
inline constexpr int kHeld = 0;          // 0 or 1
inline constexpr int kPressOffset = 1;   // s, [-0.5, 0.5]; +0.5 without a press
inline constexpr double kPressCap_s = 0.5;
}  // namespace pedal

struct Features {
  core::RowMatrix spatial;   // frames x 41, SPEC 3 order (+ 13 note_cues, + 4 metric_cues)
  core::RowMatrix temporal;  // frames x 22, SPEC 3 order (+ 13 note_cues, + 4 metric_cues, + 2 pedal_cues)
  double fps = 60.0;
  core::Vector contour;      // p(t_i), semitones (smoothed)
  core::Vector loudness;     // L(t_i)
  bool sustained = false;    // true when notes were treated as non-decaying
  std::vector<double> pitch_maxima_s, pitch_minima_s;        // contour extrema, seconds
  std::vector<double> loudness_maxima_s, loudness_minima_s;  // loudness extrema, seconds
  std::vector<double> phrase_end_s;                          // one per phrase
  std::vector<std::pair<double, double>> phrases;            // (first onset, end), seconds
  // The first onset of every onset group (see above) of the whole track,
  // seconds, ascending (also for causal features, which are computed from
  // the whole file in training): the rows of a peak model trained at onset
  // groups (LearnParams::peak_rows).
  std::vector<double> onset_groups_s;
  core::Warnings warnings;

  Eigen::Index frames() const { return spatial.rows(); }
  // Frame i's time, i / fps seconds, for every frame.
  std::vector<double> times() const;
};

// True when the General MIDI program (0-based) sustains its notes (see above).
bool program_sustains(int program);
// Whether the notes are treated as non-decaying under params.sustain.
bool is_sustained(int program, const core::MusicParams& params);

// The frames that cover `notes` at `fps`: ceil(last offset * fps) + 1 (0
// without notes), at most kMaxDurationS * kMaxFrameRate + 1, not checked
// against core::kMaxFrames. Throws kInvalidArgument naming "fps" for a rate
// outside the policy of core/limits.h and "notes.offset_s" when the notes
// end past core::kMaxDurationS. extract_features checks this whatever its
// `frames` (its fine series run to the last offset).
Eigen::Index covered_frames(const core::NoteArrays& notes, double fps);
// The frames extract_features and extract_causal_features give: `frames`
// when >= 0, -1 covered_frames; kInvalidArgument naming "frames" for a count
// below -1 or above core::kMaxFrames.
Eigen::Index feature_frames(const core::NoteArrays& notes, double fps, Eigen::Index frames);

// The features of `notes` on frames 0..frames-1 at `fps`. frames = -1 covers
// the notes: ceil(last offset * fps) + 1 frames (0 without notes). Throws
// core::Error(kInvalidArgument) naming the field for bad params, fps, frames
// or inconsistent note arrays.
Features extract_features(const core::NoteArrays& notes, int program,
                          const core::MusicParams& params, double fps, Eigen::Index frames);

// Continuous-time evaluation at sorted times (non-decreasing), for tests and
// displays: the smoothed pitch contour p(t) and the loudness L(t).
std::vector<double> pitch_contour_at(const core::NoteArrays& notes, const core::MusicParams& params,
                                     const std::vector<double>& times_s);
std::vector<double> loudness_at(const core::NoteArrays& notes, int program,
                                const core::MusicParams& params, const std::vector<double>& times_s);

const std::array<const char*, kSpatialInputs>& spatial_names();
const std::array<const char*, kTemporalInputs>& temporal_names();
const std::array<const char*, core::kNoteCueInputs>& cue_names();
const std::array<const char*, core::kMetricCueInputs>& metric_cue_names();
const std::array<const char*, core::kPedalCueInputs>& pedal_cue_names();

}  // namespace midimotion::music
