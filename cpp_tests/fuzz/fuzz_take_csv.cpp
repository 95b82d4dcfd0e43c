// libFuzzer target: CSV takes (with the reader's resampling of irregular
// times), the writer's round trip, and linear resampling to another rate.
#include "fuzz_check.h"
#include "midimotion/core/limits.h"
#include "midimotion/io/take_csv.h"
#include "midimotion/io/take_extract.h"

using namespace midimotion;
using fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  io::TakeCsv csv;
  try {
    csv = io::parse_take_csv(fuzz::as_text(data, size), "fuzz.csv");
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.csv");
    return 0;
  }
  const core::Take& t = csv.take;
  t.validate();
  check(t.frames() <= core::kMaxFrames && t.fps > 0 && t.fps <= core::kMaxFrameRate);
  // The writer's text reads back as the same take.
  std::string text;
  try {
    text = io::format_take_csv(t, {});
  } catch (const core::Error&) {
    check(false);
  }
  const io::TakeCsv again = io::parse_take_csv(text, "round-trip.csv");
  check(again.take.frames() == t.frames() && again.take.left == t.left && again.take.right == t.right);
  check(again.take.fps == t.fps && again.take.left_arm_length == t.left_arm_length);
  // Resampling to 60 fps stays within the policy or says why not.
  try {
    const core::Positions r = io::resample_linear(t.left, t.fps, 60.0);
    check(r.rows() >= 1 || t.frames() == 0);
    check(r.rows() <= core::kMaxFrames && r.allFinite());
  } catch (const core::Error& e) {
    check(e.kind() == core::ErrorKind::kInvalidArgument);
  }
  return 0;
}
