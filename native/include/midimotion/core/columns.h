// Checked construction of the core's struct-of-arrays types from parallel
// columns, as callers outside C++ hand them over (one array per field).
//
// Decisions [D]:
// - The columns arrive as plain ints and doubles, wider than the stored
//   bytes, so every value is range-checked before it is narrowed; the first
//   bad row is named ("meter[k]", "notes[i]") with every rule it must meet.
// - Columns of different lengths are one error naming the whole group
//   ("meter", "notes"), raised before any row is read.
#pragma once

#include <vector>

#include "midimotion/core/meter.h"
#include "midimotion/core/types.h"

namespace midimotion::core {

// A beat grid from its three columns: beat times (seconds), each beat's place
// in its bar (0..254) and its bar's beat count (1..255). Throws
// Error(kInvalidArgument): field "meter[k]" for a beat out of range, then
// whatever Meter::validate("meter") refuses (lengths, order, finiteness).
Meter meter_from_columns(const std::vector<double>& beat_s, const std::vector<int>& beat_in_bar,
                         const std::vector<int>& beats_in_bar);

// Notes from their five columns (seconds; pitch 0..127, velocity 1..127,
// channel 0..15; offset_s >= onset_s), kept in the given order. Throws
// Error(kInvalidArgument): field "notes" when the lengths differ, "notes[i]"
// for the first note that breaks a rule.
NoteArrays notes_from_columns(const std::vector<double>& onset_s, const std::vector<double>& offset_s,
                              const std::vector<int>& pitch, const std::vector<int>& velocity,
                              const std::vector<int>& channel);

}  // namespace midimotion::core
