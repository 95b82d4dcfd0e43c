// Raw MIDI bytes to channel messages (see midi_input.h for the rules).
#include "midimotion/capture/midi_input.h"

namespace midimotion::capture {

namespace {

int data_bytes_of(std::uint8_t status) {
  const int kind = status & 0xF0;
  return (kind == 0xC0 || kind == 0xD0) ? 1 : 2;
}

// Data bytes that follow a system common status (F1..F6).
int system_common_length(std::uint8_t status) {
  switch (status) {
    case 0xF1: case 0xF3: return 1;  // MTC quarter frame, song select
    case 0xF2: return 2;             // song position pointer
    default: return 0;               // F4, F5 (undefined), F6 tune request
  }
}

void status_byte(MidiParserState& s, std::uint8_t b) {
  s.in_sysex = false;  // any status byte ends a sysex, terminated or not
  s.have = 0;
  s.skip = 0;
  if (b < 0xF0) {
    s.running = b;
    return;
  }
  s.running = 0;  // sysex and system common cancel running status
  if (b == 0xF0) {
    s.in_sysex = true;
    ++s.sysex_messages;
  } else if (b != 0xF7) {
    ++s.system_common;
    s.skip = system_common_length(b);
  }
}

void data_byte(MidiParserState& s, std::uint8_t b, double time_s, std::vector<MidiMessage>& out) {
  if (s.in_sysex) return;
  if (s.skip > 0) {
    --s.skip;
    return;
  }
  if (s.running == 0) {
    ++s.stray_bytes;
    return;
  }
  s.data[s.have++] = b;
  if (s.have < data_bytes_of(s.running)) return;
  MidiMessage m;
  m.time_s = time_s;
  m.status = s.running;
  m.data1 = s.data[0];
  m.data2 = s.have > 1 ? s.data[1] : 0;
  out.push_back(m);
  s.have = 0;
}

}  // namespace

void decode_midi_bytes(MidiParserState& state, const std::uint8_t* bytes, std::size_t n, double time_s,
                       std::vector<MidiMessage>& out) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = bytes[i];
    if (b >= 0xF8) {
      ++state.realtime;
    } else if (b & 0x80) {
      status_byte(state, b);
    } else {
      data_byte(state, b, time_s, out);
    }
  }
}

std::vector<std::uint8_t> encode_midi_message(const MidiMessage& m) {
  std::vector<std::uint8_t> bytes{m.status, static_cast<std::uint8_t>(m.data1 & 0x7F)};
  if (data_bytes_of(m.status) == 2) bytes.push_back(static_cast<std::uint8_t>(m.data2 & 0x7F));
  return bytes;
}

std::vector<MidiMessage> midi_messages_from_columns(const std::vector<double>& time_s, const std::vector<int>& status,
                                                    const std::vector<int>& data1, const std::vector<int>& data2) {
  auto refuse = [](const std::string& field, const char* rule) {
    core::Location where;
    where.field = field;
    throw core::Error(core::ErrorKind::kInvalidArgument, rule, where);
  };
  const std::size_t n = time_s.size();
  if (status.size() != n || data1.size() != n || data2.size() != n) refuse("messages", "arrays of different lengths");
  std::vector<MidiMessage> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int s = status[i], a = data1[i], b = data2[i];
    if (s < 0x80 || s > 0xEF || a < 0 || a > 127 || b < 0 || b > 127)
      refuse("messages[" + std::to_string(i) + "]", "status must be 0x80..0xEF and data bytes 0..127");
    out[i] = {time_s[i], static_cast<std::uint8_t>(s), static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
  }
  return out;
}

}  // namespace midimotion::capture
