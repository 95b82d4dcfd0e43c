// Causal music features (MusicParams::causal = 1; issue 15, live mode): the
// same columns as music/features.h, in the same order and units, computed
// from the music heard up to each frame's time and nothing after it, so a
// rig can dance to a keyboard as it is played.
//
// One code path: CausalMusic is a stream that takes note-ons and note-offs
// in time order and gives one frame's inputs at a time. extract_features
// with causal = 1 runs that same stream over a file's notes (note-ons before
// note-offs at equal times), so a frame computed live equals the offline
// frame on the same notes.
//
// Known at time t: every note-on at or before t (pitch, velocity) and every
// note-off at or before t; a note not yet released at t is held at t.
//
// What changes against the offline features (every window that looks ahead) [D]:
// - Onset groups: a group's top pitch, loudness sum and size count only its
//   notes begun at or before t (a rolled chord grows over its 20 ms).
// - Contour: the held contour r steps at each group's first onset to the
//   group's top pitch so far (a later note of the group raises that same
//   step: samples already taken keep the value known then, at most about 1%
//   of the step apart under the smoothing kernel's first 20 ms; a rolled
//   chord makes no dip); before the first onset it holds the first group's
//   pitch (known from that onset on; frames before any note are silent,
//   below). Smoothing: a trailing triangular kernel over
//   [t - contour_smoothing_s, t], i.e. the offline centred kernel delayed by
//   half its width.
// - Fine series: contour and loudness sampled at kFineRate_hz at the cell
//   midpoints (j + 0.5) / 1000 s at or before t; only the last
//   kCausalHistory_s seconds are kept.
// - Inputs 1-20: the latest fine sample at or before each sample time
//   t - d (the offline features evaluate p and L at exact times).
// - Inputs 24-35: means and variances over the same windows, on the fine
//   samples whose midpoints lie in each window.
// - Extrema: core::find_extrema over the kept history, which ends at t, so
//   a maximum is found once the series has fallen by the prominence after
//   it (and a run still rising at t is not one). A maximum's time is where
//   it lies (in the past); the flags use when it was first found.
// - Flags (36, 37): +1 within [found, found + 2 flag_dt_s] of the latest
//   found maximum, -1 of the latest found minimum, the more recently found
//   one winning (a tie gives +1): the width of the offline flag, starting
//   when the music has shown the extremum.
// - Inputs 38/39: from the latest found maximum that has a found minimum
//   after it to that minimum (the latest maximum to its minimum once both
//   are heard: offline, that minimum may lie in the future); the cap
//   without such a pair.
// - Temporal inputs: "time since" over the found maxima; "time to next"
//   is always the cap (the future is unknown).
// - Phrases: a phrase ends at onset group k when the time since its onset
//   exceeds phrase_factor times the mean inter-onset interval of the groups
//   so far (at least one interval); the phrase-end flag is 1 within
//   [that moment, + 2 flag_dt_s]. The mean is that of the intervals up to
//   group k, so the moment is fixed at group k's onset. The phrase duration
//   is the time from the first onset of the phrase that owns t to t (to the
//   moment it ended, once it has; the gap belongs to the ended phrase until
//   the next onset). Music times must be >= 0 (the history before 0 is
//   silence, as offline).
// - Note-level cues: the latest onset group at or before t (not the
//   nearest). Offset t - onset in [0, 0.5 s]; "over next" and "interval to
//   next" are 0; the gap after is the time since the onset so far (clamped
//   to 4 s) and its ratio is taken to the mean of the up to 8 previous
//   intervals; register against the mean top pitch of the groups so far;
//   density: groups within [onset - 2 s, onset], per second (the offline
//   cue's window width).
// - Metric cues: as offline (the meter is given in advance).
// - Piece normalisation: each of the thesis's columns standardised by the
//   running mean and sd of that column over the frames so far (this one
//   included; Welford), with the offline rule for a constant column.
// - Silent frames (before the first note): every spatial input 0, every
//   temporal input the cap, inputs 38/39 the cap, cues 0; they are left
//   out of the running normalisation (and are 0 and the cap, unscaled,
//   when it is on).
//
// Cost per frame: O(kCausalHistory_s * kFineRate_hz) for the extrema and
// window statistics plus the new fine samples; no work grows with the
// length of the piece.
#pragma once

#include <memory>
#include <vector>

#include "midimotion/core/meter.h"
#include "midimotion/core/params.h"
#include "midimotion/core/types.h"
#include "midimotion/music/features.h"

namespace midimotion::music {

// Seconds of fine history kept: the window, the cap of the peak times and
// a margin for the prominence of the oldest maxima.
inline constexpr double kCausalHistory_s = 14.0;

class CausalMusic {
 public:
  // Throws core::Error(kInvalidArgument) naming the field for bad params,
  // fps or meter. params.causal is not consulted (the stream is causal).
  CausalMusic(const core::MusicParams& params, int program, double fps, core::Meter meter = {});
  ~CausalMusic();
  CausalMusic(CausalMusic&&) noexcept;
  CausalMusic& operator=(CausalMusic&&) noexcept;

  // A note begins (velocity 1..127, pitch 0..127) or ends at music time t_s.
  // Times must be finite, non-decreasing over all calls, and after the
  // last computed frame's time (an event at a frame's time belongs to that
  // frame, so give it before computing the frame). A note-off ends the
  // earliest held note of that pitch; one without a held note is ignored
  // and counted. Throws kInvalidArgument naming the field.
  void note_on(double t_s, int pitch, int velocity);
  void note_off(double t_s, int pitch);

  // Computes frame next_frame() (time next_frame() / fps) into the rows
  // (spatial_width() and temporal_width() entries) and moves on.
  void next(double* spatial_row, double* temporal_row);

  Eigen::Index next_frame() const { return frame_; }
  double next_time() const;  // next_frame() / fps, seconds
  int spatial_width() const;
  int temporal_width() const;
  // Onset groups begun so far, and the number of phrases ended by the last
  // computed frame (a new phrase's material follows each end).
  std::size_t groups() const;
  int phrase() const;
  // Contour and loudness at the last computed frame (unnormalised).
  double contour() const;
  double loudness() const;
  // Note-offs that ended no held note.
  int stray_offs() const { return stray_offs_; }
  // Everything found so far: extrema (each the first time it was found),
  // phrases (start, end) as ended so far, the last one open until its end.
  void record(Features& out) const;

 private:
  struct Impl;  // see causal_features.cpp
  double fps_ = 60.0;
  Eigen::Index frame_ = 0;
  int stray_offs_ = 0;
  std::unique_ptr<Impl> impl_;
};

// A note's onset or offset, as the stream is fed a file's notes.
struct NoteEvent {
  double time;       // music seconds
  int type;          // 0 on, 1 off
  std::size_t note;  // index into the NoteArrays
};
// Every note's on and off in time order: at equal times onsets first, then
// by pitch, then by note index. Throws kInvalidArgument ("notes") when the
// arrays' lengths differ, ("notes[i]") unless 0 <= onset <= offset, both finite.
std::vector<NoteEvent> note_events(const core::NoteArrays& notes);

// The causal features of `notes` on frames 0..frames-1 (extract_features
// with params.causal = 1 calls this): the stream fed with every note in
// time order. frames = -1 covers the notes as extract_features does.
Features extract_causal_features(const core::NoteArrays& notes, int program, const core::MusicParams& params,
                                 double fps, Eigen::Index frames);

}  // namespace midimotion::music
