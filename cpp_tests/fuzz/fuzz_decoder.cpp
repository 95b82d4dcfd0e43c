// libFuzzer target: one tracker decoder (MIDIMOTION_FUZZ_DECODER names it).
// The first byte splits the rest into pieces as a serial port might deliver
// them (Hydra: whole HID reports); the samples must be the same as from the
// bytes in one piece (serial) and, for the Hydra, the same after the
// decoder's state is saved and restored midway. Every sample is finite with
// a valid sensor.
#include <cmath>
#include <vector>

#include "fuzz_check.h"
#include "midimotion/capture/decoders.h"

#ifndef MIDIMOTION_FUZZ_DECODER
#error "define MIDIMOTION_FUZZ_DECODER as the decoder's kind"
#endif

using namespace midimotion;
using fuzz::check;

namespace {

bool same(const capture::Sample& a, const capture::Sample& b) {
  return a.time_s == b.time_s && a.sensor == b.sensor && a.position == b.position && a.quat_wxyz == b.quat_wxyz &&
         a.sequence == b.sequence && a.status == b.status && a.buttons == b.buttons;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string kind = MIDIMOTION_FUZZ_DECODER;
  const bool hid = kind == "hydra";
  const std::size_t piece = hid ? capture::HydraDecoder::kReportSize : 1 + data[0] % 64;
  ++data;
  --size;
  auto whole = capture::make_decoder(kind);
  auto pieces = capture::make_decoder(kind);
  std::vector<capture::Sample> a, b;
  if (!hid) whole->feed(data, size, 1.0, a);
  for (std::size_t at = 0, k = 0; at < size; at += piece, ++k) {
    const std::size_t n = std::min(piece, size - at);
    if (hid) whole->feed(data + at, n, 1.0, a);
    if (hid && k == 1) {  // the state saved with a recording that starts here
      auto restored = capture::make_decoder(kind);
      restored->restore_state(pieces->save_state());
      pieces = std::move(restored);
    }
    pieces->feed(data + at, n, 1.0, b);
  }
  check(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    check(same(a[i], b[i]));
    check(a[i].position.allFinite() && a[i].quat_wxyz.allFinite());
    check(a[i].sensor >= 0 && a[i].sensor < 8);
  }
  check(whole->warnings().size() <= capture::Decoder::kMaxWarnings + 1);
  return 0;
}
