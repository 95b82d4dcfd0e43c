// Standard MIDI Files (SMF): reading types 0, 1 and 2 and writing type 1.
//
// The reader makes one pass over each track chunk, keeping every time as an
// integer tick; notes are paired while reading (note-on velocity 0 is a
// note-off; several notes of the same channel and pitch pair first in, first
// out; notes still on at the end of a track end there) and all ticks are
// converted to seconds once at the end with the tempo map of the whole file
// (types 0 and 1: tempo events of every track apply to all tracks; type 2:
// each track is an independent sequence timed by its own tempo events).
// With an SMPTE division, seconds = ticks / (frames per second * ticks per
// frame), with 29.97 frames per second for the "-29" (drop frame) code, and
// tempo events do not change the timing.
//
// Errors (core::Error) say what was expected and where (path, byte offset):
// kNotFormat when the bytes are not MIDI at all (empty, no 'MThd', a RIFF
// file that is not RMID), kCorrupt when they break the format. Corruption of
// a few known, recoverable kinds (a track without End of Track, a track
// chunk length that overruns the file, a truncated last event, trailing
// garbage after the last chunk, a header track count that differs from the
// chunks found, illegal system messages inside a track) is recorded as a
// warning on the result instead, unless ReadOptions::strict is set. Nothing
// is half-imported: an error leaves no result at all.
//
// RIFF RMID files (a RIFF wrapper whose 'data' chunk holds the SMF) are
// read transparently; byte offsets stay offsets into the whole file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/types.h"

namespace midimotion::io {

struct ReadOptions {
  // Refuse recoverable corruption (see above) with an Error instead of
  // loading it with a warning.
  bool strict = false;
};

// The header's time division: ticks per quarter note, or SMPTE frames.
struct Division {
  bool smpte = false;
  int ticks_per_quarter = 480;  // 1..32767 when !smpte
  int smpte_format = 0;         // 24, 25, 29 (29.97 drop frame) or 30 when smpte
  int ticks_per_frame = 0;      // 1..255 when smpte
  // Frames per second of an SMPTE division (29.97 for format 29).
  double frames_per_second() const;
  // The raw 16-bit header field.
  std::uint16_t encode() const;
};

// One tempo meta event (FF 51). time_s is on the timeline of the track it
// belongs to (the whole song for types 0 and 1).
struct TempoChange {
  std::int64_t tick = 0;
  double time_s = 0.0;
  std::int32_t us_per_quarter = 500000;  // microseconds per quarter note, 1..16777215
  int track = 0;                          // index of the track holding the event
  double bpm() const { return 60e6 / us_per_quarter; }
};

// One time signature meta event (FF 58): numerator / denominator.
struct TimeSignature {
  std::int64_t tick = 0;
  double time_s = 0.0;
  int numerator = 4;
  int denominator = 4;             // a power of two
  int clocks_per_click = 24;       // MIDI clocks per metronome click
  int thirty_seconds_per_quarter = 8;
  int track = 0;
};

// One key signature meta event (FF 59).
struct KeySignature {
  std::int64_t tick = 0;
  double time_s = 0.0;
  int sharps = 0;     // -7 (7 flats) .. 7 (7 sharps)
  bool minor = false;
  int track = 0;
};

// A text-like meta event (FF 01..0F): 1 text, 2 copyright, 3 track name,
// 4 instrument, 5 lyric, 6 marker, 7 cue point, ... Bytes as stored.
struct TextEvent {
  std::int64_t tick = 0;
  double time_s = 0.0;
  int type = 1;
  std::string text;
};

// A system exclusive event: F0 (escape = false, data without the leading F0)
// or an F7 escape (escape = true, data sent as is).
struct SysexEvent {
  std::int64_t tick = 0;
  double time_s = 0.0;
  bool escape = false;
  std::string data;
};

// Control changes of one track as parallel arrays, in file order (which is
// time order within a track).
struct ControllerArrays {
  std::vector<std::int64_t> tick;
  std::vector<double> time_s;
  std::vector<std::uint8_t> channel;     // 0..15
  std::vector<std::uint8_t> controller;  // 0..127 (64 = sustain pedal)
  std::vector<std::uint8_t> value;       // 0..127

  std::size_t size() const { return tick.size(); }
  void push_back(std::int64_t t, int ch, int number, int v);
};

// Other channel messages as parallel arrays, in file order. `key` is the
// pitch for polyphonic aftertouch and the program for program changes (0
// otherwise); `value` is the pressure (0..127), the program, or the pitch
// bend (-8192..8191, 0 = centre).
struct ChannelEventArrays {
  std::vector<std::int64_t> tick;
  std::vector<double> time_s;
  std::vector<std::uint8_t> channel;
  std::vector<std::uint8_t> key;
  std::vector<std::int16_t> value;

  std::size_t size() const { return tick.size(); }
  void push_back(std::int64_t t, int ch, int k, int v);
};

struct Track {
  std::string name;            // the first track name meta event (FF 03), or empty
  std::vector<int> programs;   // distinct programs 0..127 in order of first use
  std::vector<int> channels;   // distinct channels 0..15 of its channel messages, ascending
  core::NoteArrays notes;      // sorted by onset, then pitch, then channel
  std::vector<std::int64_t> note_on_tick;   // parallel to notes
  std::vector<std::int64_t> note_off_tick;  // parallel to notes
  ControllerArrays controllers;
  ChannelEventArrays program_changes;   // key = value = program
  ChannelEventArrays pitch_bends;       // value -8192..8191
  ChannelEventArrays channel_pressure;  // value 0..127
  ChannelEventArrays poly_aftertouch;   // key = pitch, value 0..127
  std::vector<TextEvent> texts;         // every text-like meta event, the name included
  std::vector<SysexEvent> sysex;
  std::int64_t end_tick = 0;  // End of Track (or the last event when it is missing)
  double end_s = 0.0;

  // The first program change of the track, or 0 (acoustic grand piano).
  int first_program() const { return programs.empty() ? 0 : programs.front(); }
};

struct Song {
  std::string path;        // where it was read from ("<memory>" names for parsed bytes)
  int format = 1;          // 0, 1 or 2 as in the header
  int header_tracks = 0;   // the track count the header declares
  bool rmid = false;       // read from a RIFF RMID wrapper
  Division division;
  std::vector<Track> tracks;  // every MTrk chunk in file order
  std::vector<TempoChange> tempo_map;          // every tempo event, by tick (stable by track)
  std::vector<TimeSignature> time_signatures;  // by tick
  std::vector<KeySignature> key_signatures;    // by tick
  core::Warnings warnings;
  double duration_s = 0.0;  // the latest track end

  std::size_t note_count() const;
  // Seconds of a tick on the song's timeline (types 0/1; for type 2 the
  // timeline of `track`). Exact: integer arithmetic, one final division.
  double seconds_at(std::int64_t tick, int track = 0) const;
  // The nearest tick of a time in seconds (inverse of seconds_at).
  std::int64_t tick_at(double seconds, int track = 0) const;
};

// The beat grid of track `track` (core/meter.h) from the time signatures
// and the tempo map, in seconds on that track's timeline. The reader stores
// it in the notes.meter of every track with notes, at most 4 kMaxMeterBeats
// beats for the whole file (the tracks beyond that get none, with a
// warning). Decisions [D]:
// - No time signature before the first one (or none at all): 4/4, the SMF
//   default. An SMPTE division has no beats: an empty grid.
// - Bars are counted from tick 0 as the file writes them; a signature event
//   starts a new bar at its tick (even inside a bar or a beat). A pickup bar
//   is right only when the file encodes it (a short bar with its own
//   signature, or rests); downbeats are never guessed from the notes.
// - Types 0 and 1: the signatures of every track apply to all; type 2: the
//   track's own. The grid runs from tick 0 to the first downbeat after the
//   latest track end (type 2: the track's end), at most kMaxMeterBeats beats,
//   and ends with the first beat at or past core::kMaxDurationS (the music
//   features refuse notes that end past it).
inline constexpr std::size_t kMaxMeterBeats = 1000000;
core::Meter meter_of(const Song& song, int track);

// The sustain pedal of track `track`'s notes (core/pedal.h), in seconds on
// that track's timeline. The reader stores it in the notes.pedal of every
// track with notes. Decisions [D]:
// - Types 0 and 1: the controller-64 events of every track on the channels
//   the track's notes use (a type 1 file often keeps the pedal on a track of
//   its own); type 2: the track's own. Events are taken in time order
//   (stable: by track, then file order); seconds, not ticks, so a track
//   recorded in seconds (capture/midi_recorder.h) has its pedal too.
// - With the notes on several channels, the pedal is held while any of
//   those channels holds it.
// - A pedal still held at the end is released at the latest track end
//   (type 2: the track's end); an interval of zero length is dropped.
// The reader computes it once per set of channels, reading at most
// kMaxPedalControls control changes for the whole file (a warning names the
// tracks left without).
inline constexpr std::size_t kMaxPedalControls = 64000000;
core::Pedal pedal_of(const Song& song, int track);

// Reads a file (SMF or RIFF RMID). Throws core::Error (kIo when it cannot be
// read, kNotFormat, kCorrupt).
Song read_smf(const std::string& path, const ReadOptions& options = {});

// Parses bytes in memory; `name` stands for the path in errors and warnings.
Song parse_smf(const std::uint8_t* data, std::size_t size, const std::string& name,
               const ReadOptions& options = {});

// The bytes of a type 1 SMF holding `song`: one MTrk per track (tempo, time
// and key signatures in the track they came from, or track 0), every event
// kept by the reader. Ticks are used where a track's tick arrays match its
// events; otherwise (a song built from seconds) the seconds are converted
// with the song's tempo map and division. Throws kInvalidArgument naming the
// field when a value is out of range.
std::vector<std::uint8_t> encode_smf(const Song& song);

// Writes encode_smf(song) to `path` through a temporary file renamed into
// place, so a failed write leaves no half-written file. Throws kIo.
void write_smf(const Song& song, const std::string& path);

}  // namespace midimotion::io
