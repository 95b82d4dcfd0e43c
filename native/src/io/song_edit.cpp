#include "midimotion/io/song_edit.h"

#include <algorithm>

#include "midimotion/core/error.h"

namespace midimotion::io {

ControllerArrays controller_events(const Track& track, int number) {
  const ControllerArrays& all = track.controllers;
  ControllerArrays c;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.controller[i] != number) continue;
    c.push_back(all.tick[i], all.channel[i], number, all.value[i]);
    c.time_s.push_back(all.time_s[i]);
  }
  return c;
}

void set_program(Track& track, int program) {
  if (program < 0 || program > 127) core::throw_invalid_argument("program", "must be 0..127");
  track.programs = {program};
  track.program_changes = ChannelEventArrays{};
}

void replace_notes(Track& track, const core::NoteArrays& notes) {
  track.notes = notes;
  track.note_on_tick.clear();
  track.note_off_tick.clear();
}

void add_tempo(Song& song, double bpm, std::int64_t tick) {
  if (!(bpm > 3.58) || !(bpm <= 60e6)) core::throw_invalid_argument("bpm", "must be > 3.58 and <= 6e7");
  TempoChange t;
  t.tick = tick;
  t.us_per_quarter = static_cast<std::int32_t>(60e6 / bpm + 0.5);
  song.tempo_map.push_back(t);
  std::stable_sort(song.tempo_map.begin(), song.tempo_map.end(),
                   [](const TempoChange& a, const TempoChange& b) { return a.tick < b.tick; });
  for (auto& e : song.tempo_map) e.time_s = song.seconds_at(e.tick);
}

void add_time_signature(Song& song, int numerator, int denominator, std::int64_t tick) {
  TimeSignature t;
  t.tick = tick;
  t.numerator = numerator;
  t.denominator = denominator;
  t.time_s = song.seconds_at(tick);
  song.time_signatures.push_back(t);
}

}  // namespace midimotion::io
