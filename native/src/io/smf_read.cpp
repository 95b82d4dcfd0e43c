// Standard MIDI File reader: one pass per track over the bytes, notes paired
// while reading, ticks converted to seconds once at the end (see smf.h).
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "midimotion/core/file_io.h"
#include "midimotion/io/smf.h"
#include "smf_timing.h"

namespace midimotion::io {

namespace {

using core::Error;
using core::ErrorKind;

constexpr int kKeys = 16 * 128;  // one FIFO queue per (channel, pitch)

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}
std::uint32_t le32(const std::uint8_t* p) {
  return (std::uint32_t(p[3]) << 24) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[1]) << 8) |
         std::uint32_t(p[0]);
}
std::uint16_t be16(const std::uint8_t* p) { return std::uint16_t((p[0] << 8) | p[1]); }

std::string hex_byte(unsigned b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", b & 0xFFu);
  return buf;
}

std::string chunk_id_text(const std::uint8_t* p, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    if (p[i] >= 0x20 && p[i] < 0x7F) {
      out += static_cast<char>(p[i]);
    } else {
      out += "\\x";
      char buf[4];
      std::snprintf(buf, sizeof buf, "%02X", p[i]);
      out += buf;
    }
  }
  return out;
}

bool printable_id(const std::uint8_t* p) {
  for (int i = 0; i < 4; ++i)
    if (p[i] < 0x20 || p[i] > 0x7E) return false;
  return true;
}

const char* channel_message_name(unsigned hi) {
  switch (hi) {
    case 0x80: return "note-off";
    case 0x90: return "note-on";
    case 0xA0: return "polyphonic aftertouch";
    case 0xB0: return "control change";
    case 0xC0: return "program change";
    case 0xD0: return "channel pressure";
    default: return "pitch bend";
  }
}

// Sorts a track's notes by onset, then pitch, then channel (stable: file
// order otherwise). Notes were appended in onset order, so only runs that
// share a tick may be out of order: each is sorted in place (short runs by
// insertion, long ones through a permutation), with no copy of the whole track.
void sort_notes(Track& tr) {
  std::vector<std::uint8_t>& pitch = tr.notes.pitch;
  std::vector<std::uint8_t>& velocity = tr.notes.velocity;
  std::vector<std::uint8_t>& channel = tr.notes.channel;
  const std::vector<std::int64_t>& on_tick = tr.note_on_tick;
  std::vector<std::int64_t>& off_tick = tr.note_off_tick;
  const std::size_t n = on_tick.size();
  auto key_of = [&](std::size_t i) { return (unsigned(pitch[i]) << 4) | channel[i]; };
  auto swap_notes = [&](std::size_t a, std::size_t b) {
    std::swap(pitch[a], pitch[b]);
    std::swap(velocity[a], velocity[b]);
    std::swap(channel[a], channel[b]);
    std::swap(off_tick[a], off_tick[b]);  // on_tick is equal within a run
  };
  std::vector<std::uint32_t> order;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    bool sorted = true;
    while (j < n && on_tick[j] == on_tick[i]) {
      if (key_of(j) < key_of(j - 1)) sorted = false;
      ++j;
    }
    if (!sorted) {
      if (j - i <= 32) {
        for (std::size_t a = i + 1; a < j; ++a)
          for (std::size_t b = a; b > i && key_of(b) < key_of(b - 1); --b) swap_notes(b, b - 1);
      } else {
        order.resize(j - i);
        std::iota(order.begin(), order.end(), static_cast<std::uint32_t>(i));
        std::stable_sort(order.begin(), order.end(),
                         [&](std::uint32_t x, std::uint32_t y) { return key_of(x) < key_of(y); });
        auto permute = [&](auto& v) {
          std::vector<std::remove_reference_t<decltype(v[0])>> run(j - i);
          for (std::size_t k = 0; k < run.size(); ++k) run[k] = v[order[k]];
          std::copy(run.begin(), run.end(), v.begin() + static_cast<std::ptrdiff_t>(i));
        };
        permute(pitch);
        permute(velocity);
        permute(channel);
        permute(off_tick);
      }
    }
    i = j;
  }
}

// What read_track keeps about one track besides the state every event
// touches (tick, running status, channels seen), which stays in its locals.
struct TrackScan {
  Track& tr;
  int index;          // 0-based track number
  std::string label;  // "track 3", the start of every message
  std::array<bool, 128> seen_program{};
  bool end_of_track = false;
  bool truncated = false;
  long orphan_offs = 0;  // note-offs without a sounding note
  long illegal = 0;      // system common/real-time messages skipped
  const std::uint8_t* first_illegal = nullptr;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size, const std::string& name, const ReadOptions& options)
      : base_(data), size_(size), options_(options) {
    song_.path = name;
  }

  Song run();

 private:
  [[noreturn]] void fail(ErrorKind kind, const std::string& message, std::int64_t offset) const {
    core::Location where;
    where.path = song_.path;
    where.byte_offset = offset;
    throw Error(kind, message, where);
  }
  void warn(const std::string& message, std::int64_t offset) {
    core::Location where;
    where.path = song_.path;
    where.byte_offset = offset;
    song_.warnings.push_back(core::Warning{message, where});
  }
  // Recoverable corruption: a warning, or an error in strict mode.
  void recoverable(const std::string& message, std::int64_t offset) {
    if (options_.strict) fail(ErrorKind::kCorrupt, message + " (strict mode)", offset);
    warn(message, offset);
  }
  std::int64_t at(const std::uint8_t* p) const { return static_cast<std::int64_t>(p - base_); }

  void read_smf(const std::uint8_t* begin, const std::uint8_t* end);
  void read_header(const std::uint8_t* begin, const std::uint8_t* end, const std::uint8_t** body);
  void read_track(const std::uint8_t* p, const std::uint8_t* e, const std::uint8_t* chunk);
  // The parts of read_track. Those returning bool return false when the track
  // ends there (a truncated event, or End of Track); they advance p past what
  // they read.
  void start_track(Track& tr, std::size_t bytes);
  void truncated_event(TrackScan& s, const std::uint8_t* ev, const char* what);
  bool read_delta(TrackScan& s, const std::uint8_t*& p, const std::uint8_t* e, const std::uint8_t* ev,
                  std::int64_t& tick);
  bool read_channel_event(TrackScan& s, Track& tr, const std::uint8_t*& p, const std::uint8_t* e,
                          const std::uint8_t* ev, unsigned& status, unsigned& channel_mask, std::int64_t tick);
  void note_on(Track& tr, unsigned key, unsigned ch, unsigned pitch, unsigned velocity, std::int64_t tick);
  void note_off(TrackScan& s, Track& tr, unsigned key, std::int64_t tick);
  bool read_meta_or_sysex(TrackScan& s, unsigned b, const std::uint8_t*& p, const std::uint8_t* e,
                          const std::uint8_t* ev, std::int64_t tick);
  void read_meta(TrackScan& s, unsigned type, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                 std::int64_t tick);
  void read_tempo(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                  std::int64_t tick);
  void read_time_signature(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                           std::int64_t tick);
  void read_key_signature(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                          std::int64_t tick);
  bool skip_system_message(TrackScan& s, unsigned b, const std::uint8_t*& p, const std::uint8_t* e,
                           const std::uint8_t* ev);
  void end_track(TrackScan& s, const std::uint8_t* e, const std::uint8_t* chunk, std::int64_t tick,
                 unsigned channel_mask);
  void finish();
  void store_pedals();

  const std::uint8_t* base_;
  std::size_t size_;
  ReadOptions options_;
  Song song_;
  // Per-track pairing state, reused: FIFO queues as linked lists threaded
  // through the note indices (head/tail per key, next per note).
  std::array<std::int32_t, kKeys> head_{};
  std::array<std::int32_t, kKeys> tail_{};
  std::vector<std::int32_t> next_;
};

Song Reader::run() {
  if (size_ == 0)
    fail(ErrorKind::kNotFormat, "empty file: expected a Standard MIDI File (starting with 'MThd')", 0);
  const std::uint8_t* begin = base_;
  const std::uint8_t* end = base_ + size_;
  if (size_ >= 4 && std::memcmp(base_, "RIFF", 4) == 0) {
    if (size_ < 12 || std::memcmp(base_ + 8, "RMID", 4) != 0)
      fail(ErrorKind::kNotFormat, "a RIFF file that is not RIFF MIDI: expected 'RMID' form type",
           static_cast<std::int64_t>(std::min<std::size_t>(size_, 8)));
    song_.rmid = true;
    const std::uint8_t* p = base_ + 12;
    const std::uint8_t* data = nullptr;
    while (end - p >= 8) {
      const std::uint32_t len = le32(p + 4);
      if (std::memcmp(p, "data", 4) == 0) {
        data = p + 8;
        if (len > static_cast<std::uint64_t>(end - data)) {
          recoverable("RIFF 'data' chunk length " + std::to_string(len) + " overruns the file", at(p + 4));
          end = base_ + size_;
        } else {
          end = data + len;
        }
        break;
      }
      if (len > static_cast<std::uint64_t>(end - p - 8)) break;
      p += 8 + len + (len & 1u);
    }
    if (!data) fail(ErrorKind::kCorrupt, "RIFF RMID file without a 'data' chunk holding the MIDI data", 12);
    begin = data;
  }
  read_smf(begin, end);
  return std::move(song_);
}

void Reader::read_header(const std::uint8_t* begin, const std::uint8_t* end, const std::uint8_t** body) {
  const std::size_t avail = static_cast<std::size_t>(end - begin);
  if (avail < 4 || std::memcmp(begin, "MThd", 4) != 0)
    fail(ErrorKind::kNotFormat, "not a MIDI file: expected 'MThd', found '" +
                                    chunk_id_text(begin, std::min<std::size_t>(avail, 4)) + "'",
         at(begin));
  if (avail < 14)
    fail(ErrorKind::kCorrupt, "header chunk truncated: expected 14 bytes, the file holds " +
                                  std::to_string(avail),
         at(begin + std::min<std::size_t>(avail, 4)));
  const std::uint32_t len = be32(begin + 4);
  if (len < 6)
    fail(ErrorKind::kCorrupt, "header chunk length " + std::to_string(len) + ": expected at least 6",
         at(begin + 4));
  if (len > avail - 8)
    fail(ErrorKind::kCorrupt, "header chunk length " + std::to_string(len) + " overruns the file",
         at(begin + 4));
  song_.format = be16(begin + 8);
  song_.header_tracks = be16(begin + 10);
  if (song_.format > 2)
    fail(ErrorKind::kCorrupt, "format " + std::to_string(song_.format) + ": expected 0, 1 or 2",
         at(begin + 8));
  const std::uint16_t division = be16(begin + 12);
  Division& d = song_.division;
  if (division & 0x8000) {
    d.smpte = true;
    d.smpte_format = -static_cast<int>(static_cast<std::int8_t>(division >> 8));
    d.ticks_per_frame = division & 0xFF;
    d.ticks_per_quarter = 0;
    if (d.ticks_per_frame == 0)
      fail(ErrorKind::kCorrupt, "SMPTE division with 0 ticks per frame: expected 1..255", at(begin + 13));
    if (d.smpte_format != 24 && d.smpte_format != 25 && d.smpte_format != 29 && d.smpte_format != 30)
      recoverable("SMPTE division of " + std::to_string(d.smpte_format) +
                      " frames per second: expected 24, 25, 29 (29.97) or 30; timed at " +
                      std::to_string(d.smpte_format) + " frames per second",
                  at(begin + 12));
  } else {
    d.ticks_per_quarter = division;
    if (division == 0)
      fail(ErrorKind::kCorrupt, "division of 0 ticks per quarter note: expected 1..32767", at(begin + 12));
  }
  *body = begin + 8 + len;
}

void Reader::read_smf(const std::uint8_t* begin, const std::uint8_t* end) {
  const std::uint8_t* p = nullptr;
  read_header(begin, end, &p);
  song_.tracks.reserve(std::min<int>(song_.header_tracks, 1024));
  while (p < end) {
    const std::size_t left = static_cast<std::size_t>(end - p);
    if (left < 8) {
      if (song_.tracks.empty())
        fail(ErrorKind::kCorrupt, "expected a track chunk ('MTrk'), found " + std::to_string(left) +
                                      " bytes",
             at(p));
      recoverable(std::to_string(left) + " bytes of trailing garbage after the last chunk", at(p));
      break;
    }
    const std::uint32_t len = be32(p + 4);
    if (std::memcmp(p, "MTrk", 4) == 0) {
      const std::uint8_t* data = p + 8;
      const std::uint8_t* stop = data + std::min<std::uint64_t>(len, static_cast<std::uint64_t>(end - data));
      if (len > static_cast<std::uint64_t>(end - data))
        recoverable("track " + std::to_string(song_.tracks.size()) + ": chunk length " + std::to_string(len) +
                        " overruns the file by " +
                        std::to_string(static_cast<std::uint64_t>(len) - static_cast<std::uint64_t>(end - data)) +
                        " bytes; read to the end of the file",
                    at(p + 4));
      read_track(data, stop, p);
      p = stop;
      continue;
    }
    if (!printable_id(p)) {
      if (song_.tracks.empty())
        fail(ErrorKind::kCorrupt, "expected a track chunk ('MTrk'), found '" + chunk_id_text(p, 4) + "'",
             at(p));
      recoverable(std::to_string(left) + " bytes of trailing garbage after the last chunk (found '" +
                      chunk_id_text(p, 4) + "' where a chunk id was expected)",
                  at(p));
      break;
    }
    // An unknown chunk: skipped, as the format asks.
    if (len > static_cast<std::uint64_t>(left - 8)) {
      recoverable("chunk '" + chunk_id_text(p, 4) + "' length " + std::to_string(len) + " overruns the file",
                  at(p + 4));
      break;
    }
    p += 8 + len;
  }
  if (song_.tracks.empty() && song_.header_tracks > 0)
    fail(ErrorKind::kCorrupt, "no track chunk ('MTrk') found; the header declares " +
                                  std::to_string(song_.header_tracks),
         at(end));
  if (static_cast<int>(song_.tracks.size()) != song_.header_tracks)
    recoverable("the header declares " + std::to_string(song_.header_tracks) + " tracks but the file holds " +
                    std::to_string(song_.tracks.size()) + "; all were read",
                at(begin + 10));
  if (song_.format == 0 && song_.tracks.size() > 1)
    recoverable("format 0 file with " + std::to_string(song_.tracks.size()) +
                    " tracks (expected 1); read as format 1",
                at(begin + 8));
  finish();
}

void Reader::start_track(Track& tr, std::size_t bytes) {
  // A note takes at least 6 bytes (two 3-byte events with running status).
  const std::size_t estimate = bytes / 6 + 4;
  tr.notes.pitch.reserve(estimate);
  tr.notes.velocity.reserve(estimate);
  tr.notes.channel.reserve(estimate);
  tr.note_on_tick.reserve(estimate);
  tr.note_off_tick.reserve(estimate);
  next_.clear();
  next_.reserve(estimate);
  head_.fill(-1);
  tail_.fill(-1);
}

void Reader::truncated_event(TrackScan& s, const std::uint8_t* ev, const char* what) {
  recoverable(s.label + ": last event truncated by the end of the track chunk (" + std::string(what) + "); dropped",
              at(ev));
  s.truncated = true;
}

bool Reader::read_delta(TrackScan& s, const std::uint8_t*& p, const std::uint8_t* e, const std::uint8_t* ev,
                        std::int64_t& tick) {
  // A variable-length quantity of at most 4 bytes.
  std::uint32_t delta = 0;
  int n = 0;
  std::uint8_t c;
  do {
    if (p >= e) break;
    if (n == 4) fail(ErrorKind::kCorrupt, s.label + ": delta time longer than 4 bytes", at(p));
    c = *p++;
    delta = (delta << 7) | (c & 0x7Fu);
    ++n;
  } while (c & 0x80u);
  if (p >= e) {
    truncated_event(s, ev, "delta time without an event");
    return false;
  }
  tick += delta;
  return true;
}

void Reader::note_on(Track& tr, unsigned key, unsigned ch, unsigned pitch, unsigned velocity, std::int64_t tick) {
  const auto idx = static_cast<std::int32_t>(tr.note_on_tick.size());
  tr.notes.pitch.push_back(static_cast<std::uint8_t>(pitch));
  tr.notes.velocity.push_back(static_cast<std::uint8_t>(velocity));
  tr.notes.channel.push_back(static_cast<std::uint8_t>(ch));
  tr.note_on_tick.push_back(tick);
  tr.note_off_tick.push_back(-1);
  next_.push_back(-1);
  if (tail_[key] >= 0) next_[tail_[key]] = idx; else head_[key] = idx;
  tail_[key] = idx;
}

void Reader::note_off(TrackScan& s, Track& tr, unsigned key, std::int64_t tick) {
  const std::int32_t idx = head_[key];
  if (idx >= 0) {
    tr.note_off_tick[idx] = tick;
    head_[key] = next_[idx];
    if (head_[key] < 0) tail_[key] = -1;
  } else {
    ++s.orphan_offs;
  }
}

bool Reader::read_channel_event(TrackScan& s, Track& tr, const std::uint8_t*& p, const std::uint8_t* e,
                                const std::uint8_t* ev, unsigned& status, unsigned& channel_mask,
                                std::int64_t tick) {
  // With its own status byte or running status.
  const unsigned b = *p;
  if (b & 0x80u) {
    status = b;
    ++p;
  } else if (status == 0) {
    fail(ErrorKind::kCorrupt, s.label + ": expected a status byte, found data byte " + hex_byte(b) +
                                  " with no running status",
         at(p));
  }
  const unsigned hi = status & 0xF0u;
  const unsigned ch = status & 0x0Fu;
  const bool one = hi == 0xC0u || hi == 0xD0u;
  if (e - p < (one ? 1 : 2)) {
    truncated_event(s, ev, channel_message_name(hi));
    return false;
  }
  const unsigned d1 = p[0];
  const unsigned d2 = one ? 0u : p[1];
  if ((d1 | d2) & 0x80u) {
    const std::uint8_t* bad = (d1 & 0x80u) ? p : p + 1;
    fail(ErrorKind::kCorrupt, s.label + ": expected a data byte (< 0x80) of a " + channel_message_name(hi) +
                                  " message, found " + hex_byte(*bad),
         at(bad));
  }
  p += one ? 1 : 2;
  channel_mask |= 1u << ch;
  const unsigned key = (ch << 7) | d1;
  if (hi == 0x90u && d2 != 0) {
    note_on(tr, key, ch, d1, d2, tick);
  } else if (hi <= 0x90u) {  // note-off, or note-on with velocity 0
    note_off(s, tr, key, tick);
  } else if (hi == 0xB0u) {
    tr.controllers.push_back(tick, ch, d1, d2);
  } else if (hi == 0xC0u) {
    tr.program_changes.push_back(tick, ch, d1, d1);
    if (!s.seen_program[d1]) {
      s.seen_program[d1] = true;
      tr.programs.push_back(static_cast<int>(d1));
    }
  } else if (hi == 0xE0u) {
    tr.pitch_bends.push_back(tick, ch, 0, static_cast<int>((d2 << 7) | d1) - 8192);
  } else if (hi == 0xD0u) {
    tr.channel_pressure.push_back(tick, ch, 0, d1);
  } else {  // 0xA0
    tr.poly_aftertouch.push_back(tick, ch, d1, d2);
  }
  return true;
}

bool Reader::read_meta_or_sysex(TrackScan& s, unsigned b, const std::uint8_t*& p, const std::uint8_t* e,
                                const std::uint8_t* ev, std::int64_t tick) {
  unsigned type = 0;
  if (b == 0xFF) {
    if (p >= e) {
      truncated_event(s, ev, "meta event without its type");
      return false;
    }
    type = *p++;
  }
  std::uint32_t len = 0;
  int n = 0;
  std::uint8_t c = 0x80;
  while (p < e && (c & 0x80u)) {
    if (n == 4) fail(ErrorKind::kCorrupt, s.label + ": event length longer than 4 bytes", at(p));
    c = *p++;
    len = (len << 7) | (c & 0x7Fu);
    ++n;
  }
  if ((c & 0x80u) || static_cast<std::uint64_t>(e - p) < len) {
    truncated_event(s, ev, b == 0xFF ? "meta event" : "system exclusive event");
    return false;
  }
  const std::uint8_t* d = p;
  p += len;
  if (b != 0xFF) {
    SysexEvent sx;
    sx.tick = tick;
    sx.escape = b == 0xF7;
    sx.data.assign(reinterpret_cast<const char*>(d), len);
    s.tr.sysex.push_back(std::move(sx));
    return true;
  }
  if (type == 0x2F) {
    s.end_of_track = true;
    if (p < e) warn(s.label + ": " + std::to_string(e - p) + " bytes after End of Track ignored", at(p));
    p = e;
    return false;
  }
  read_meta(s, type, d, len, ev, tick);
  return true;
}

void Reader::read_meta(TrackScan& s, unsigned type, const std::uint8_t* d, std::uint32_t len,
                       const std::uint8_t* ev, std::int64_t tick) {
  if (type >= 0x01 && type <= 0x0F) {
    TextEvent te;
    te.tick = tick;
    te.type = static_cast<int>(type);
    te.text.assign(reinterpret_cast<const char*>(d), len);
    if (type == 0x03 && s.tr.name.empty()) s.tr.name = te.text;
    s.tr.texts.push_back(std::move(te));
  } else if (type == 0x51) {
    read_tempo(s, d, len, ev, tick);
  } else if (type == 0x58) {
    read_time_signature(s, d, len, ev, tick);
  } else if (type == 0x59) {
    read_key_signature(s, d, len, ev, tick);
  }
  // Other meta events (sequence number, channel prefix, port, SMPTE
  // offset, sequencer specific, unknown) carry nothing we keep.
}

void Reader::read_tempo(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                        std::int64_t tick) {
  const std::uint32_t us = len >= 3 ? (std::uint32_t(d[0]) << 16) | (std::uint32_t(d[1]) << 8) | d[2] : 0;
  if (len < 3 || us == 0) {
    recoverable(s.label + ": tempo event " +
                    (len < 3 ? "with " + std::to_string(len) + " data bytes (expected 3)"
                             : std::string("of 0 microseconds per quarter note")) +
                    "; ignored",
                at(ev));
    return;
  }
  TempoChange t;
  t.tick = tick;
  t.us_per_quarter = static_cast<std::int32_t>(us);
  t.track = s.index;
  song_.tempo_map.push_back(t);
}

void Reader::read_time_signature(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                                 std::int64_t tick) {
  if (len < 4 || d[1] > 30) {
    recoverable(s.label + ": time signature event with bad data (expected 4 bytes, denominator "
                          "exponent <= 30); ignored",
                at(ev));
    return;
  }
  TimeSignature ts;
  ts.tick = tick;
  ts.numerator = d[0];
  ts.denominator = 1 << d[1];
  ts.clocks_per_click = d[2];
  ts.thirty_seconds_per_quarter = d[3];
  ts.track = s.index;
  song_.time_signatures.push_back(ts);
}

void Reader::read_key_signature(TrackScan& s, const std::uint8_t* d, std::uint32_t len, const std::uint8_t* ev,
                                std::int64_t tick) {
  if (len < 2) {
    recoverable(s.label + ": key signature event with " + std::to_string(len) + " data bytes (expected 2); ignored",
                at(ev));
    return;
  }
  KeySignature ks;
  ks.tick = tick;
  ks.sharps = static_cast<std::int8_t>(d[0]);
  ks.minor = d[1] != 0;
  ks.track = s.index;
  song_.key_signatures.push_back(ks);
}

bool Reader::skip_system_message(TrackScan& s, unsigned b, const std::uint8_t*& p, const std::uint8_t* e,
                                 const std::uint8_t* ev) {
  // System common / real-time status bytes (F1..F6, F8..FE) do not belong
  // in a file; skipped with the data bytes they take on the wire.
  const int data_bytes = (b == 0xF2) ? 2 : (b == 0xF1 || b == 0xF3) ? 1 : 0;
  if (e - p < data_bytes) {
    truncated_event(s, ev, "system message");
    return false;
  }
  p += data_bytes;
  if (s.illegal++ == 0) s.first_illegal = ev;
  return true;
}

void Reader::end_track(TrackScan& s, const std::uint8_t* e, const std::uint8_t* chunk, std::int64_t tick,
                       unsigned channel_mask) {
  if (s.illegal > 0)
    recoverable(s.label + ": " + std::to_string(s.illegal) +
                    " system common/real-time message(s) (status 0xF1..0xFE) that do not belong in a "
                    "file; skipped",
                at(s.first_illegal));
  s.tr.end_tick = tick;
  if (!s.end_of_track && !s.truncated)
    recoverable(s.label + ": no End of Track event; the track ends at the end of its chunk", at(e));

  // Notes still sounding end at the end of the track.
  long held = 0;
  for (int k = 0; k < kKeys; ++k) {
    for (std::int32_t idx = head_[k]; idx >= 0; idx = next_[idx]) {
      s.tr.note_off_tick[idx] = tick;
      ++held;
    }
  }
  if (held > 0)
    warn(s.label + ": " + std::to_string(held) + " note(s) still on at the end of the track; ended there", at(e));
  if (s.orphan_offs > 0)
    warn(s.label + ": " + std::to_string(s.orphan_offs) + " note-off(s) without a sounding note; ignored",
         at(chunk));
  for (unsigned ch = 0; ch < 16; ++ch)
    if (channel_mask & (1u << ch)) s.tr.channels.push_back(static_cast<int>(ch));
}

void Reader::read_track(const std::uint8_t* p, const std::uint8_t* e, const std::uint8_t* chunk) {
  const int index = static_cast<int>(song_.tracks.size());
  song_.tracks.emplace_back();
  TrackScan s{song_.tracks.back(), index, "track " + std::to_string(index)};
  start_track(s.tr, static_cast<std::size_t>(e - p));
  // The hot state stays in locals: the absolute tick, the running status (a
  // channel status byte, 0 = none) and the channels seen (bit c for channel c).
  Track& tr = s.tr;
  std::int64_t tick = 0;
  unsigned status = 0;
  unsigned channel_mask = 0;
  while (p < e) {
    const std::uint8_t* ev = p;
    if (!read_delta(s, p, e, ev, tick)) break;
    const unsigned b = *p;
    if (b < 0xF0) {  // a channel voice message
      if (!read_channel_event(s, tr, p, e, ev, status, channel_mask, tick)) break;
      continue;
    }
    ++p;  // the status byte of a meta, sysex or system event
    if (b == 0xFF || b == 0xF0 || b == 0xF7) {
      if (!read_meta_or_sysex(s, b, p, e, ev, tick)) break;
      continue;
    }
    if (!skip_system_message(s, b, p, e, ev)) break;
  }
  end_track(s, e, chunk, tick, channel_mask);
  sort_notes(tr);
}

template <class Events>
void convert_ticks(const detail::Timing& timing, Events& ev) {
  ev.time_s.resize(ev.tick.size());
  timing.seconds(ev.tick.data(), ev.time_s.data(), ev.tick.size());
}

void convert_track(const detail::Timing& timing, Track& tr) {
  const std::size_t n = tr.note_on_tick.size();
  tr.notes.onset_s.resize(n);
  tr.notes.offset_s.resize(n);
  timing.seconds(tr.note_on_tick.data(), tr.notes.onset_s.data(), n);
  timing.seconds(tr.note_off_tick.data(), tr.notes.offset_s.data(), n);
  convert_ticks(timing, tr.controllers);
  convert_ticks(timing, tr.program_changes);
  convert_ticks(timing, tr.pitch_bends);
  convert_ticks(timing, tr.channel_pressure);
  convert_ticks(timing, tr.poly_aftertouch);
  for (auto& t : tr.texts) t.time_s = timing.seconds(t.tick);
  for (auto& s : tr.sysex) s.time_s = timing.seconds(s.tick);
  tr.end_s = timing.seconds(tr.end_tick);
}

void Reader::finish() {
  auto by_tick = [](const auto& a, const auto& b) { return a.tick < b.tick; };
  std::stable_sort(song_.tempo_map.begin(), song_.tempo_map.end(), by_tick);
  std::stable_sort(song_.time_signatures.begin(), song_.time_signatures.end(), by_tick);
  std::stable_sort(song_.key_signatures.begin(), song_.key_signatures.end(), by_tick);
  if (song_.format != 2) {
    const detail::Timing timing(song_.division, song_.tempo_map.data(), song_.tempo_map.size());
    for (auto& tr : song_.tracks) convert_track(timing, tr);
    for (auto& t : song_.tempo_map) t.time_s = timing.seconds(t.tick);
    for (auto& t : song_.time_signatures) t.time_s = timing.seconds(t.tick);
    for (auto& t : song_.key_signatures) t.time_s = timing.seconds(t.tick);
  } else {
    // Format 2: every track is its own sequence with its own tempo events.
    std::vector<TempoChange> own;
    for (std::size_t i = 0; i < song_.tracks.size(); ++i) {
      own.clear();
      for (const auto& t : song_.tempo_map)
        if (t.track == static_cast<int>(i)) own.push_back(t);
      const detail::Timing timing(song_.division, own.data(), own.size());
      convert_track(timing, song_.tracks[i]);
      for (auto& t : song_.tempo_map)
        if (t.track == static_cast<int>(i)) t.time_s = timing.seconds(t.tick);
      for (auto& t : song_.time_signatures)
        if (t.track == static_cast<int>(i)) t.time_s = timing.seconds(t.tick);
      for (auto& t : song_.key_signatures)
        if (t.track == static_cast<int>(i)) t.time_s = timing.seconds(t.tick);
    }
  }
  song_.duration_s = 0.0;
  for (const auto& tr : song_.tracks) song_.duration_s = std::max(song_.duration_s, tr.end_s);
  // The beat grid of every track with notes (types 0/1: one grid for all),
  // within a budget of beats for the whole file.
  std::size_t budget = kMaxMeterBeats * 4;
  core::Meter shared;
  bool have_shared = false;
  for (std::size_t i = 0; i < song_.tracks.size(); ++i) {
    Track& tr = song_.tracks[i];
    if (tr.notes.empty()) continue;
    if (song_.format == 2 || !have_shared) {
      shared = meter_of(song_, static_cast<int>(i));
      have_shared = true;
    }
    if (shared.size() > budget) {
      core::Location where;
      where.path = song_.path;
      song_.warnings.push_back(core::Warning{
          "the beat grids of the tracks from " + std::to_string(i) + " on are left out (more than " +
              std::to_string(kMaxMeterBeats * 4) + " beats in all)",
          where});
      break;
    }
    budget -= shared.size();
    tr.notes.meter = shared;
  }
  store_pedals();
}

// The sustain pedal of every track with notes (io::pedal_of). Tracks whose
// notes use the same channels share one result (types 0/1); each other set
// of channels reads every control change of the file once more, within a
// budget for the whole file (the tracks beyond it get none, with a warning).
void Reader::store_pedals() {
  std::size_t controls = 0;
  for (const auto& tr : song_.tracks) controls += tr.controllers.size();
  std::size_t spent = 0;
  std::vector<std::pair<unsigned, core::Pedal>> done;  // by channel set
  for (std::size_t i = 0; i < song_.tracks.size(); ++i) {
    core::NoteArrays& notes = song_.tracks[i].notes;
    if (notes.empty()) continue;
    unsigned mask = 0;
    for (const std::uint8_t ch : notes.channel) mask |= 1u << ch;
    auto same = std::find_if(done.begin(), done.end(), [mask](const auto& d) { return d.first == mask; });
    if (song_.format != 2 && same != done.end()) {
      notes.pedal = same->second;
      continue;
    }
    if (spent > kMaxPedalControls) {
      core::Location where;
      where.path = song_.path;
      song_.warnings.push_back(core::Warning{
          "the sustain pedal of the tracks from " + std::to_string(i) + " on is left out (more than " +
              std::to_string(kMaxPedalControls) + " control changes read for it)",
          where});
      break;
    }
    spent += controls;
    notes.pedal = pedal_of(song_, static_cast<int>(i));
    done.emplace_back(mask, notes.pedal);
  }
}

}  // namespace

Song parse_smf(const std::uint8_t* data, std::size_t size, const std::string& name, const ReadOptions& options) {
  if (!data) size = 0;
  static const std::uint8_t kEmpty = 0;
  Reader reader(data ? data : &kEmpty, size, name, options);
  return reader.run();
}

Song read_smf(const std::string& path, const ReadOptions& options) {
  const std::string bytes = core::read_file(path);
  return parse_smf(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), path, options);
}

}  // namespace midimotion::io
