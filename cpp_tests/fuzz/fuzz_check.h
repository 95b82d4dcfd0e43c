// Shared by the libFuzzer harnesses (tools/fuzz.sh): a broken promise aborts
// so that libFuzzer keeps the input; every reader's error must be a
// core::Error of a kind a malformed file may give, located in the input.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::fuzz {

inline void check(bool ok) {
  if (!ok) std::abort();
}

// A text reader's error: a file's kind, the harness's name as its path.
inline void check_text_error(const core::Error& e, const std::string& name) {
  const auto k = e.kind();
  check(k == core::ErrorKind::kNotFormat || k == core::ErrorKind::kCorrupt || k == core::ErrorKind::kInvalidData ||
        k == core::ErrorKind::kUnsupported);
  check(e.where().path == name);
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace midimotion::fuzz
