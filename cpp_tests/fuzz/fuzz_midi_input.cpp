// libFuzzer target: the MIDI input decoder (capture::decode_midi_bytes),
// what turns ALSA's and a replayed recording's bytes into messages. The
// first byte splits the rest into pieces as a device might deliver them;
// the messages must be the same as from the bytes in one piece. Every
// message is a channel voice message with data bytes in range (one-data-
// byte kinds carry 0 in data2), and re-encoding it without running status
// decodes alone to the same message.
#include <algorithm>
#include <vector>

#include "fuzz_check.h"
#include "midimotion/capture/midi_input.h"

using namespace midimotion;
using fuzz::check;

namespace {

bool same(const capture::MidiMessage& a, const capture::MidiMessage& b) {
  return a.status == b.status && a.data1 == b.data1 && a.data2 == b.data2;
}

void check_message(const capture::MidiMessage& m) {
  check(m.status >= 0x80 && m.status <= 0xEF);
  check(m.data1 < 0x80 && m.data2 < 0x80);
  if (m.kind() == 0xC0 || m.kind() == 0xD0) check(m.data2 == 0);
  capture::MidiParserState alone;
  std::vector<capture::MidiMessage> again;
  const auto bytes = capture::encode_midi_message(m);
  capture::decode_midi_bytes(alone, bytes.data(), bytes.size(), 0.0, again);
  check(again.size() == 1 && same(again[0], m));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t piece = 1 + data[0] % 16;
  ++data;
  --size;
  capture::MidiParserState whole_state, pieces_state;
  std::vector<capture::MidiMessage> whole, pieces;
  capture::decode_midi_bytes(whole_state, data, size, 1.0, whole);
  for (std::size_t at = 0; at < size; at += piece)
    capture::decode_midi_bytes(pieces_state, data + at, std::min(piece, size - at), 1.0, pieces);
  check(whole.size() == pieces.size());
  check(whole.size() <= size);
  for (std::size_t i = 0; i < whole.size(); ++i) {
    check(same(whole[i], pieces[i]));
    check_message(whole[i]);
  }
  check(whole_state.running == pieces_state.running && whole_state.stray_bytes == pieces_state.stray_bytes &&
        whole_state.sysex_messages == pieces_state.sysex_messages && whole_state.realtime == pieces_state.realtime);
  return 0;
}
