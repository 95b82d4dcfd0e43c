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

TEST(ReadFile, GivesEveryByteOfAFileLargerThanItsBuffer) {
  const fs::path dir = fs::path(::testing::TempDir()) / "midimotion_read_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes.push_back(static_cast<char>((i * 7919) % 256));  // NULs included
  const fs::path p = dir / "data.bin";
  {
    std::ofstream f(p, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_EQ(read_file(p.string()), slurp(p));
  EXPECT_EQ(read_file(p.string()), bytes);
  fs::remove_all(dir);
}

TEST(ReadFile, AFolderOrAMissingFileIsAnIoErrorNamingThePath) {
  const fs::path dir = fs::path(::testing::TempDir()) / "midimotion_read_folder";
  fs::create_directories(dir);
  for (const fs::path& p : {dir, dir / "missing.mid"}) {
    try {
      read_file(p.string());
      ADD_FAILURE() << p << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kIo) << e.what();
      EXPECT_EQ(e.where().path, p.string());
      EXPECT_NE(std::string(e.what()).find(p == dir ? "folder" : "No such file"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}
