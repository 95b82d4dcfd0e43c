// libFuzzer target: raw tracker recordings (.mmraw): parse, the writer's
// round trip, the offline decode and build_take at 60 fps.
#include "fuzz_check.h"
#include "midimotion/capture/recorder.h"
#include "midimotion/core/limits.h"
#include "midimotion/io/raw_recording.h"

using namespace midimotion;
using fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  io::RawRecording rec;
  try {
    rec = io::parse_raw_recording(data, size, "fuzz.mmraw");
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.mmraw");
    return 0;
  }
  const auto bytes = io::serialise_raw_recording(rec);
  const io::RawRecording again = io::parse_raw_recording(bytes.data(), bytes.size(), "round-trip.mmraw");
  check(again.chunks.size() == rec.chunks.size() && again.sensors == rec.sensors &&
        again.device_kind == rec.device_kind && again.metadata == rec.metadata);
  for (std::size_t i = 0; i < rec.chunks.size(); ++i)
    check(again.chunks[i].bytes == rec.chunks[i].bytes && again.chunks[i].time_s == rec.chunks[i].time_s);
  try {
    core::Warnings warnings;
    const auto samples = capture::decode_raw_recording(rec, &warnings);
    const auto take = capture::build_take(samples, rec.calibration, 60.0, 0.0);
    check(take.take.frames() >= 1 && take.take.frames() <= core::kMaxFrames);
  } catch (const core::Error& e) {
    // An unknown device kind, no samples of a hand, a span beyond the policy.
    check(e.kind() == core::ErrorKind::kInvalidData || e.kind() == core::ErrorKind::kInvalidArgument ||
          e.kind() == core::ErrorKind::kUnsupported);
  }
  return 0;
}
