// Standard MIDI File writer (type 1; type 2 songs stay type 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "midimotion/io/smf.h"
#include "midimotion/core/file_io.h"
#include "smf_timing.h"

namespace midimotion::io {

namespace {

using core::Error;
using core::ErrorKind;

// Order of events that share a tick, so that reading the file back pairs
// the same notes: notes ending here close before new ones start, and a note
// that starts and ends on this tick closes after it starts.
enum EventClass : std::uint8_t {
  kMeta = 0,
  kSysex = 1,
  kChannel = 2,
  kNoteOff = 3,
  kNoteOn = 4,
  kZeroLengthOff = 5,
};

struct Event {
  std::int64_t tick;
  std::uint8_t cls;
  std::uint32_t seq;
  std::string bytes;  // the event without its delta time
};

void put_vlq(std::vector<std::uint8_t>& out, std::uint64_t v) {
  std::uint8_t buf[5];
  int n = 0;
  buf[n++] = static_cast<std::uint8_t>(v & 0x7F);
  while (v >>= 7) buf[n++] = static_cast<std::uint8_t>(0x80 | (v & 0x7F));
  while (n) out.push_back(buf[--n]);
}

std::string vlq_string(std::uint64_t v) {
  std::vector<std::uint8_t> tmp;
  put_vlq(tmp, v);
  return std::string(tmp.begin(), tmp.end());
}

std::string meta(unsigned type, const std::string& data) {
  std::string s;
  s += static_cast<char>(0xFF);
  s += static_cast<char>(type);
  s += vlq_string(data.size());
  s += data;
  return s;
}

std::string channel_message(unsigned status, unsigned d1, int d2 = -1) {
  std::string s;
  s += static_cast<char>(status);
  s += static_cast<char>(d1 & 0x7F);
  if (d2 >= 0) s += static_cast<char>(d2 & 0x7F);
  return s;
}

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

// The ticks of an event array: its own when they match its times, else its
// seconds converted with the song's timing.
template <class Events>
std::vector<std::int64_t> ticks_of(const Events& ev, const detail::Timing& timing) {
  if (ev.tick.size() == ev.channel.size()) return ev.tick;
  std::vector<std::int64_t> t(ev.time_s.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = timing.tick(ev.time_s[i]);
  return t;
}

void check_channel_arrays(std::size_t channels, std::size_t a, std::size_t b, std::size_t times,
                          std::size_t ticks, const std::string& field) {
  if (a != channels || b != channels || (times != channels && ticks != channels))
    core::throw_invalid_argument(field, "arrays of different lengths");
}

// The events of one track being written, in the order they were added
// (`seq`), each checked to start at a tick >= 0.
struct TrackEvents {
  std::vector<Event>& events;
  const std::string& field;  // "tracks[3]", for errors
  std::uint32_t seq = 0;

  void add(std::int64_t tick, EventClass cls, std::string bytes, const std::string& what) {
    if (tick < 0) core::throw_invalid_argument(field + "." + what, "event before tick 0");
    events.push_back(Event{tick, static_cast<std::uint8_t>(cls), seq++, std::move(bytes)});
  }
};

void check_song(const Song& song) {
  const Division& d = song.division;
  if (d.smpte) {
    if (d.ticks_per_frame < 1 || d.ticks_per_frame > 255)
      core::throw_invalid_argument("division", "ticks per frame must be 1..255");
    if (d.smpte_format < 1 || d.smpte_format > 127)
      core::throw_invalid_argument("division", "SMPTE format must be 24, 25, 29 or 30");
  } else if (d.ticks_per_quarter < 1 || d.ticks_per_quarter > 32767) {
    core::throw_invalid_argument("division", "ticks per quarter note must be 1..32767");
  }
  for (std::size_t i = 0; i < song.tempo_map.size(); ++i) {
    const auto& t = song.tempo_map[i];
    if (t.us_per_quarter < 1 || t.us_per_quarter > 0xFFFFFF || t.tick < 0)
      core::throw_invalid_argument("tempo_map[" + std::to_string(i) + "]",
                                   "tempo must be 1..16777215 microseconds per quarter note at a tick >= 0");
  }
}

void put_header(std::vector<std::uint8_t>& out, int format, std::size_t track_count, const Division& d) {
  out.insert(out.end(), {'M', 'T', 'h', 'd', 0, 0, 0, 6, 0, static_cast<std::uint8_t>(format)});
  out.push_back(static_cast<std::uint8_t>(track_count >> 8));
  out.push_back(static_cast<std::uint8_t>(track_count & 0xFF));
  const std::uint16_t div = d.encode();
  out.push_back(static_cast<std::uint8_t>(div >> 8));
  out.push_back(static_cast<std::uint8_t>(div & 0xFF));
}

// Tempo, time and key signatures go to the track they came from (song-wide
// ones, and those of tracks that do not exist, to track 0). Returns the
// track's own tempo changes, which time a format 2 track.
std::vector<TempoChange> add_song_meta(const Song& song, std::size_t ti, int format, TrackEvents& ev) {
  const int own = static_cast<int>(ti);
  auto belongs = [&](int track) {
    return track == own || (ti == 0 && (track < 0 || track >= static_cast<int>(song.tracks.size())));
  };
  std::vector<TempoChange> own_tempos;
  for (const auto& t : song.tempo_map) {
    if (format == 2 && t.track == own) own_tempos.push_back(t);
    if (!belongs(t.track)) continue;
    const auto us = static_cast<std::uint32_t>(t.us_per_quarter);
    std::string data{static_cast<char>(us >> 16), static_cast<char>((us >> 8) & 0xFF), static_cast<char>(us & 0xFF)};
    ev.add(t.tick, kMeta, meta(0x51, data), "tempo");
  }
  for (const auto& t : song.time_signatures) {
    if (!belongs(t.track)) continue;
    int exp = 0;
    while ((1 << exp) < t.denominator && exp < 30) ++exp;
    std::string data{static_cast<char>(t.numerator & 0xFF), static_cast<char>(exp),
                     static_cast<char>(t.clocks_per_click & 0xFF),
                     static_cast<char>(t.thirty_seconds_per_quarter & 0xFF)};
    ev.add(t.tick, kMeta, meta(0x58, data), "time_signature");
  }
  for (const auto& k : song.key_signatures) {
    if (!belongs(k.track)) continue;
    std::string data{static_cast<char>(static_cast<std::int8_t>(k.sharps)), static_cast<char>(k.minor ? 1 : 0)};
    ev.add(k.tick, kMeta, meta(0x59, data), "key_signature");
  }
  return own_tempos;
}

// The track name, its other text events and its system exclusive events.
void add_texts_and_sysex(const Track& tr, const detail::Timing& timing, TrackEvents& ev) {
  bool name_written = false;
  if (!tr.name.empty()) {
    ev.add(0, kMeta, meta(0x03, tr.name), "name");
    name_written = true;
  }
  bool skipped_name = false;
  for (const auto& t : tr.texts) {
    if (t.type < 1 || t.type > 15) core::throw_invalid_argument(ev.field + ".texts", "text event type must be 1..15");
    if (t.type == 3 && name_written && !skipped_name) {  // the one the name came from
      skipped_name = true;
      continue;
    }
    ev.add(t.tick >= 0 ? t.tick : timing.tick(t.time_s), kMeta, meta(static_cast<unsigned>(t.type), t.text),
           "texts");
  }
  for (const auto& s : tr.sysex) {
    std::string bytes;
    bytes += static_cast<char>(s.escape ? 0xF7 : 0xF0);
    bytes += vlq_string(s.data.size());
    bytes += s.data;
    ev.add(s.tick >= 0 ? s.tick : timing.tick(s.time_s), kSysex, std::move(bytes), "sysex");
  }
}

// Channel messages other than notes, each array in its order.
void add_channel_messages(const Track& tr, const detail::Timing& timing, TrackEvents& ev) {
  const std::string& field = ev.field;
  const auto& pc = tr.program_changes;
  check_channel_arrays(pc.channel.size(), pc.key.size(), pc.value.size(), pc.time_s.size(), pc.tick.size(),
                       field + ".program_changes");
  {
    const auto ticks = ticks_of(pc, timing);
    for (std::size_t i = 0; i < ticks.size(); ++i)
      ev.add(ticks[i], kChannel, channel_message(0xC0u | (pc.channel[i] & 0x0Fu), pc.key[i]), "program_changes");
  }
  if (pc.size() == 0 && pc.time_s.empty() && !tr.programs.empty()) {
    // A song built from parts: its programs at the start, on its channels.
    const int ch = tr.channels.empty() ? (tr.notes.channel.empty() ? 0 : tr.notes.channel[0]) : tr.channels[0];
    ev.add(0, kChannel, channel_message(0xC0u | (ch & 0x0F), static_cast<unsigned>(tr.programs[0])), "programs");
  }
  const auto& cc = tr.controllers;
  check_channel_arrays(cc.channel.size(), cc.controller.size(), cc.value.size(), cc.time_s.size(), cc.tick.size(),
                       field + ".controllers");
  {
    std::vector<std::int64_t> ticks = cc.tick.size() == cc.channel.size() ? cc.tick : std::vector<std::int64_t>{};
    if (ticks.empty())
      for (double t : cc.time_s) ticks.push_back(timing.tick(t));
    for (std::size_t i = 0; i < ticks.size(); ++i)
      ev.add(ticks[i], kChannel,
             channel_message(0xB0u | (cc.channel[i] & 0x0Fu), cc.controller[i], cc.value[i] & 0x7F), "controllers");
  }
  const auto& pb = tr.pitch_bends;
  check_channel_arrays(pb.channel.size(), pb.key.size(), pb.value.size(), pb.time_s.size(), pb.tick.size(),
                       field + ".pitch_bends");
  {
    const auto ticks = ticks_of(pb, timing);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      const int v = std::clamp<int>(pb.value[i], -8192, 8191) + 8192;
      ev.add(ticks[i], kChannel, channel_message(0xE0u | (pb.channel[i] & 0x0Fu), v & 0x7F, (v >> 7) & 0x7F),
             "pitch_bends");
    }
  }
  const auto& cp = tr.channel_pressure;
  check_channel_arrays(cp.channel.size(), cp.key.size(), cp.value.size(), cp.time_s.size(), cp.tick.size(),
                       field + ".channel_pressure");
  {
    const auto ticks = ticks_of(cp, timing);
    for (std::size_t i = 0; i < ticks.size(); ++i)
      ev.add(ticks[i], kChannel, channel_message(0xD0u | (cp.channel[i] & 0x0Fu), cp.value[i] & 0x7F),
             "channel_pressure");
  }
  const auto& pa = tr.poly_aftertouch;
  check_channel_arrays(pa.channel.size(), pa.key.size(), pa.value.size(), pa.time_s.size(), pa.tick.size(),
                       field + ".poly_aftertouch");
  {
    const auto ticks = ticks_of(pa, timing);
    for (std::size_t i = 0; i < ticks.size(); ++i)
      ev.add(ticks[i], kChannel, channel_message(0xA0u | (pa.channel[i] & 0x0Fu), pa.key[i], pa.value[i] & 0x7F),
             "poly_aftertouch");
  }
}

// Each note as a note-on and a note-off.
void add_notes(const Track& tr, const detail::Timing& timing, TrackEvents& ev) {
  const core::NoteArrays& n = tr.notes;
  const std::size_t count = n.size();
  if (n.offset_s.size() != count || n.pitch.size() != count || n.velocity.size() != count ||
      n.channel.size() != count)
    core::throw_invalid_argument(ev.field + ".notes", "arrays of different lengths");
  const bool use_ticks = tr.note_on_tick.size() == count && tr.note_off_tick.size() == count;
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t on = use_ticks ? tr.note_on_tick[i] : timing.tick(n.onset_s[i]);
    std::int64_t off = use_ticks ? tr.note_off_tick[i] : timing.tick(n.offset_s[i]);
    if (n.pitch[i] > 127 || n.velocity[i] < 1 || n.velocity[i] > 127 || n.channel[i] > 15 || off < on)
      core::throw_invalid_argument(
          ev.field + ".notes[" + std::to_string(i) + "]",
          "pitch must be 0..127, velocity 1..127, channel 0..15 and the note must not end before it "
          "starts");
    const unsigned ch = n.channel[i];
    ev.add(on, kNoteOn, channel_message(0x90u | ch, n.pitch[i], n.velocity[i]), "notes");
    ev.add(off, off == on ? kZeroLengthOff : kNoteOff, channel_message(0x80u | ch, n.pitch[i], 0), "notes");
  }
}

// An MTrk chunk of the events (sorted by tick, then class) ending with End of
// Track at tick `end`.
void put_track(std::vector<std::uint8_t>& out, std::vector<Event>& events, std::int64_t end,
               const std::string& field) {
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    if (a.tick != b.tick) return a.tick < b.tick;
    return a.cls < b.cls;
  });
  if (!events.empty()) end = std::max(end, events.back().tick);
  const std::size_t len_at = out.size() + 4;
  out.insert(out.end(), {'M', 'T', 'r', 'k', 0, 0, 0, 0});
  std::int64_t now = 0;
  for (const auto& e : events) {
    const std::int64_t delta = e.tick - now;
    if (delta > 0x0FFFFFFF) core::throw_invalid_argument(field, "a gap between events longer than 268435455 ticks");
    put_vlq(out, static_cast<std::uint64_t>(delta));
    out.insert(out.end(), e.bytes.begin(), e.bytes.end());
    now = e.tick;
  }
  if (end - now > 0x0FFFFFFF) core::throw_invalid_argument(field, "a gap between events longer than 268435455 ticks");
  put_vlq(out, static_cast<std::uint64_t>(end - now));
  out.insert(out.end(), {0xFF, 0x2F, 0x00});
  const std::uint64_t len = out.size() - len_at - 4;
  if (len > 0xFFFFFFFFull) core::throw_invalid_argument(field, "track longer than 4 GiB");
  std::vector<std::uint8_t> be;
  put_be32(be, static_cast<std::uint32_t>(len));
  std::copy(be.begin(), be.end(), out.begin() + static_cast<std::ptrdiff_t>(len_at));
}

}  // namespace

std::vector<std::uint8_t> encode_smf(const Song& song) {
  check_song(song);
  const std::size_t track_count = std::max<std::size_t>(song.tracks.size(), 1);
  if (track_count > 65535) core::throw_invalid_argument("tracks", "at most 65535 tracks");
  const int format = song.format == 2 ? 2 : 1;

  std::vector<std::uint8_t> out;
  out.reserve(64 + song.note_count() * 10);
  put_header(out, format, track_count, song.division);

  std::vector<Event> events;
  for (std::size_t ti = 0; ti < track_count; ++ti) {
    events.clear();
    const std::string field = "tracks[" + std::to_string(ti) + "]";
    TrackEvents ev{events, field};
    const std::vector<TempoChange> own_tempos = add_song_meta(song, ti, format, ev);
    if (ti < song.tracks.size()) {  // an empty song still gets one (empty) track
      const Track& tr = song.tracks[ti];
      const detail::Timing timing = format == 2
          ? detail::Timing(song.division, own_tempos.data(), own_tempos.size())
          : detail::Timing(song.division, song.tempo_map.data(), song.tempo_map.size());
      add_texts_and_sysex(tr, timing, ev);
      add_channel_messages(tr, timing, ev);
      add_notes(tr, timing, ev);
    }
    put_track(out, events, ti < song.tracks.size() ? song.tracks[ti].end_tick : 0, field);
  }
  return out;
}

void write_smf(const Song& song, const std::string& path) {
  core::write_file_atomically(path, encode_smf(song));
}

}  // namespace midimotion::io
