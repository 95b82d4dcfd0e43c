// Whole-file reads and atomic writes shared by every reader and writer of
// the core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace midimotion::core {

// The bytes of the file at `path`. Throws Error(kIo) naming the path, with
// the system's reason, when it cannot be opened, is a directory or a read
// fails; no stream exception escapes, and nothing is allocated for a size
// the file does not have (the bytes grow with what is read).
std::string read_file(const std::string& path);

// Writes `size` bytes to a temporary file beside `path`, then renames it over
// `path`, so that no reader (and no crash) ever sees a half-written file and
// an existing file is replaced whole or not at all. Throws Error(kIo) naming
// the path (a folder at `path` is refused before anything is written); the
// temporary file is removed on failure.
void write_file_atomically(const std::string& path, const void* data, std::size_t size);

inline void write_file_atomically(const std::string& path, const std::string& text) {
  write_file_atomically(path, text.data(), text.size());
}
inline void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace midimotion::core
