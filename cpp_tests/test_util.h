// Helpers for the GoogleTest suites.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "midimotion/core/error.h"

namespace midimotion::testing {

// The project's source folder (compiled in).
inline std::filesystem::path source_dir() { return MIDIMOTION_SOURCE_DIR; }

// The shared data folder beside the checkout (../shared/data), or the one
// named by MIDIMOTION_SHARED_DATA; empty when neither exists.
inline std::filesystem::path shared_data_dir() {
  if (const char* env = std::getenv("MIDIMOTION_SHARED_DATA")) {
    if (std::filesystem::is_directory(env)) return env;
  }
  auto p = source_dir().parent_path() / "shared" / "data";
  if (std::filesystem::is_directory(p)) return p;
  return {};
}

inline std::vector<unsigned char> read_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(f), {});
}

// The core::Error that `f` throws, to check its kind and place; a test
// failure (and an error of kind kUnsupported saying so) when it throws none.
inline core::Error thrown_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no core::Error was thrown";
  return core::Error(core::ErrorKind::kUnsupported, "no error");
}

}  // namespace midimotion::testing

// Skips the current test with a clear message when ../shared/data is absent.
#define MIDIMOTION_REQUIRE_SHARED_DATA()                                              \
  do {                                                                                \
    if (::midimotion::testing::shared_data_dir().empty())                             \
      GTEST_SKIP() << "../shared/data is not beside this checkout (set "              \
                      "MIDIMOTION_SHARED_DATA to its path); skipping a real-file test"; \
  } while (0)
