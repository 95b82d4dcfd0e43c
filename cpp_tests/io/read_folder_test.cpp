// Every reader of a file refuses a folder, or a file that is not there, with
// a core::Error(kIo) naming the path: before core::read_file, the MIDI reader
// asked for a folder's "size" (std::bad_alloc) and the raw-recording reader
// let a stream exception out.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/io/asf_amc.h"
#include "midimotion/io/bvh.h"
#include "midimotion/io/raw_recording.h"
#include "midimotion/io/smf.h"
#include "midimotion/io/take_csv.h"

namespace midimotion::testing {
namespace {

TEST(ReadFolder, EveryReaderRefusesAFolderAndAMissingFileWithAnIoErrorNamingIt) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "midimotion_reader_folder";
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<const char*, std::function<void(const std::string&)>>> readers = {
      {"smf", [](const std::string& p) { io::read_smf(p); }},
      {"bvh", [](const std::string& p) { io::read_bvh(p); }},
      {"asf", [](const std::string& p) { io::read_asf(p); }},
      {"amc", [](const std::string& p) { io::read_amc(p, io::Asf{}); }},
      {"take csv", [](const std::string& p) { io::read_take_csv(p); }},
      {"raw recording", [](const std::string& p) { io::read_raw_recording(p); }},
  };
  for (const std::string path : {dir.string(), (dir / "missing").string()}) {
    for (const auto& [name, read] : readers) {
      try {
        read(path);
        ADD_FAILURE() << name << " read " << path;
      } catch (const core::Error& e) {
        EXPECT_EQ(e.kind(), core::ErrorKind::kIo) << name << ": " << e.what();
        EXPECT_EQ(e.where().path, path) << name;
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " let a " << typeid(e).name() << " out: " << e.what();
      }
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace midimotion::testing
