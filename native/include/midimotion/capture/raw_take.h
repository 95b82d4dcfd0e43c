// The take of a raw tracker recording made offline, with the music start and
// the take's span read from the recording's metadata when not given.
//
// Decisions [D]:
// - Each of music start, begin and end is the caller's value when given,
//   else the metadata's "music_start_s", "take_start_s", "take_end_s" (what
//   the capture panel stores), else: the first decoded sample's time, the
//   start and the end of the recording.
// - A metadata value that is not a number is an error (kCorrupt, field
//   "metadata.<key>"), not a silent default: the recording says something
//   it cannot mean.
// - The decoder's warnings come first in the take's warnings, then those of
//   building the take.
#pragma once

#include <optional>

#include "midimotion/capture/recorder.h"
#include "midimotion/io/raw_recording.h"

namespace midimotion::capture {

// The caller's choices for take_from_raw_recording (nullopt: [D] above).
struct RawTakeSpan {
  std::optional<double> music_start_s;  // capture clock, seconds
  std::optional<double> begin_s;        // capture clock, seconds
  std::optional<double> end_s;          // capture clock, seconds
};

// Decodes `rec` and builds its take at `fps` (frames per second, as
// build_take) in the body frame of the recording's calibration, named after
// its device. Throws as build_take, and kCorrupt for bad metadata ([D]).
CapturedTake take_from_raw_recording(const io::RawRecording& rec, double fps, const RawTakeSpan& span = {});

}  // namespace midimotion::capture
