// Whole-file reads and atomic writes shared by every writer of the core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace midimotion::core {

// Writes `size` bytes to a temporary file beside `path`, then renames it over
// `path`, so that no reader (and no crash) ever sees a half-written file and
// an existing file is replaced whole or not at all. Throws Error(kIo) naming
// the path; the temporary file is removed on failure.
void write_file_atomically(const std::string& path, const void* data, std::size_t size);

inline void write_file_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, text.data(), text.size());
}
inline void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace midimotion::core
