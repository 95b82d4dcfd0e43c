// libFuzzer target: the model file. Every input loads or throws core::Error
// (nothing else); a loaded model writes back to text that loads to the same
// text.
#include "fuzz_check.h"
#include "midimotion/learn/model.h"

using namespace midimotion;
using fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  learn::Model m;
  try {
    m = learn::model_from_json(fuzz::as_text(data, size), "fuzz.json");
  } catch (const core::Error& e) {
    fuzz::check_text_error(e, "fuzz.json");
    return 0;
  }
  const std::string text = learn::model_to_json(m);
  const std::string again = learn::model_to_json(learn::model_from_json(text, "round-trip.json"));
  check(text == again);
  return 0;
}
