#include "midimotion/core/file_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "midimotion/core/error.h"

namespace midimotion::core {

std::string read_file(const std::string& path) {
  Location where;
  where.path = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::kIo, "cannot read it: it is a folder, not a file", where);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr)
    throw Error(ErrorKind::kIo, std::string("cannot open the file for reading: ") + std::strerror(errno), where);
  std::string bytes;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw Error(ErrorKind::kIo, std::string("cannot read the file: ") + std::strerror(err), where);
  return bytes;
}

void write_file_atomically(const std::string& path, const void* data, std::size_t size) {
  Location where;
  where.path = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::kIo, "cannot write it: it is a folder, not a file", where);
  // A random suffix keeps two writers of the same path from sharing a temp file.
  std::random_device rd;
  const std::string tmp = path + ".tmp-" + std::to_string(rd() % 1000000000u);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f)
      throw Error(ErrorKind::kIo,
                  std::string("cannot create a temporary file beside it: ") + std::strerror(errno),
                  where);
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    f.flush();
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw Error(ErrorKind::kIo, "writing the file failed (disk full?)", where);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw Error(ErrorKind::kIo, std::string("cannot replace the file: ") + std::strerror(err), where);
  }
}

}  // namespace midimotion::core
