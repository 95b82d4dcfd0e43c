// Builds tiny Standard MIDI Files byte by byte for the SMF tests.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "midimotion/io/smf.h"

namespace midimotion::testing {

using Bytes = std::vector<std::uint8_t>;

inline void append(Bytes& out, const Bytes& more) { out.insert(out.end(), more.begin(), more.end()); }

inline void be32(Bytes& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

// "MThd", length 6, format, track count, division.
inline Bytes smf_header(int format, int tracks, std::uint16_t division) {
  Bytes b{'M', 'T', 'h', 'd', 0, 0, 0, 6};
  b.push_back(static_cast<std::uint8_t>(format >> 8));
  b.push_back(static_cast<std::uint8_t>(format));
  b.push_back(static_cast<std::uint8_t>(tracks >> 8));
  b.push_back(static_cast<std::uint8_t>(tracks));
  b.push_back(static_cast<std::uint8_t>(division >> 8));
  b.push_back(static_cast<std::uint8_t>(division));
  return b;
}

// "MTrk" + length + events (exactly as given: add 00 FF 2F 00 yourself).
inline Bytes smf_track(const Bytes& events) {
  Bytes b{'M', 'T', 'r', 'k'};
  be32(b, static_cast<std::uint32_t>(events.size()));
  append(b, events);
  return b;
}

inline const Bytes kEndOfTrack{0x00, 0xFF, 0x2F, 0x00};

inline Bytes with_eot(Bytes events) {
  append(events, kEndOfTrack);
  return events;
}

// A whole file from a header and track event lists (each gets End of Track).
inline Bytes smf_file(int format, std::uint16_t division, std::initializer_list<Bytes> tracks) {
  Bytes b = smf_header(format, static_cast<int>(tracks.size()), division);
  for (const auto& t : tracks) append(b, smf_track(with_eot(t)));
  return b;
}

inline io::Song parse(const Bytes& b, bool strict = false) {
  io::ReadOptions o;
  o.strict = strict;
  return io::parse_smf(b.data(), b.size(), "test.mid", o);
}

}  // namespace midimotion::testing
