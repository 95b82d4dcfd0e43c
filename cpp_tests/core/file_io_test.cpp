#include "midimotion/core/file_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "midimotion/core/error.h"

namespace fs = std::filesystem;
using namespace midimotion::core;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
long entries(const fs::path& dir) {
  return std::distance(fs::directory_iterator(dir), fs::directory_iterator());
}
}  // namespace

TEST(WriteFileAtomically, WritesAndReplacesLeavingNoTemporaryFile) {
  const fs::path dir = fs::path(::testing::TempDir()) / "midimotion_file_io_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  write_file_atomically(path, std::string("first"));
  EXPECT_EQ(slurp(path), "first");
  write_file_atomically(path, std::string("second, longer"));
  EXPECT_EQ(slurp(path), "second, longer");
  EXPECT_EQ(entries(dir), 1);
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, FailureKeepsTheOldFileAndNamesThePath) {
  const fs::path dir = fs::path(::testing::TempDir()) / "midimotion_file_io_fail";
  fs::remove_all(dir);
  fs::create_directories(dir / "target_is_a_folder");
  // Renaming a file over a non-empty folder fails after the data was written.
  std::ofstream(dir / "target_is_a_folder" / "keep.txt") << "x";
  const std::string path = (dir / "target_is_a_folder").string();
  try {
    write_file_atomically(path, std::string("data"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_EQ(e.where().path, path);
  }
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(slurp(dir / "target_is_a_folder" / "keep.txt"), "x");
  EXPECT_EQ(entries(dir), 1);  // the temporary file was removed
  try {
    write_file_atomically((dir / "missing" / "out.txt").string(), std::string("data"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
  }
  fs::remove_all(dir);
}
