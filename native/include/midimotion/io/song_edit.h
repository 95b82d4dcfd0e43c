// Edits of a Song or Track made in memory before writing (the reader never
// calls these), and the one query of a track's controllers by number.
//
// Decisions [D]:
// - A tempo is kept as whole microseconds per quarter (the SMF unit), the
//   nearest to 60e6 / bpm; bpm must be > 3.58 (what 24 bits of
//   microseconds can hold) and <= 6e7 (one microsecond a quarter).
// - Adding a tempo keeps the map sorted by tick (stable: a later change at
//   the same tick comes after) and recomputes every tempo event's seconds,
//   since one change moves all those after it. A time signature's seconds
//   are those of its tick under the tempo map at the time it is added.
// - Replacing a track's notes drops their ticks (the writer converts the new
//   notes' seconds); setting its program replaces every program change.
#pragma once

#include <cstdint>

#include "midimotion/core/types.h"
#include "midimotion/io/smf.h"

namespace midimotion::io {

// The control changes of controller `number` (0..127; 64 = sustain pedal),
// in file order, with their ticks, seconds, channels and values.
ControllerArrays controller_events(const Track& track, int number);

// Sets the track's one program (0..127; throws Error(kInvalidArgument),
// field "program", otherwise) and forgets its program change events.
void set_program(Track& track, int program);

// Replaces the track's notes; their ticks are dropped ([D] above).
void replace_notes(Track& track, const core::NoteArrays& notes);

// Adds a tempo change of `bpm` quarter notes a minute at `tick` ([D] above);
// throws Error(kInvalidArgument), field "bpm", for a tempo out of range.
void add_tempo(Song& song, double bpm, std::int64_t tick);

// Adds a time signature numerator/denominator at `tick`.
void add_time_signature(Song& song, int numerator, int denominator, std::int64_t tick);

}  // namespace midimotion::io
