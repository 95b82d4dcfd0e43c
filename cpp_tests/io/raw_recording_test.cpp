// The raw tracker recording file format (midimotion/io/raw_recording.h).
#include "midimotion/io/raw_recording.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace midimotion;

namespace {

io::RawRecording sample_recording() {
  io::RawRecording r;
  r.device_kind = "isotrak2";
  r.device_name = "Polhemus Isotrak II";
  r.nominal_rate_hz = 30;
  r.sensors = 2;
  r.metadata["note"] = "take 1";
  r.calibration.valid = true;
  r.calibration.rotation << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  r.calibration.origin = core::Vec3(0.1, 0.2, 0.3);
  r.calibration.left_arm_length = 0.61;
  r.calibration.right_arm_length = 0.625;
  r.calibration.left_sensor = 1;
  r.chunks.push_back({1.0, io::RawChunk::kBytes, {0x80, 0x01, 0x02}});
  r.chunks.push_back({1.0 + 1.0 / 3.0, io::RawChunk::kBytes, {}});
  r.chunks.push_back({2.5, io::RawChunk::kEvent, {'d', 'i', 's'}});
  return r;
}

std::filesystem::path temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("mm_raw_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST(RawRecording, LayoutStartsWithMagicVersionAndHeaderLength) {
  const auto bytes = io::serialise_raw_recording(sample_recording());
  ASSERT_GE(bytes.size(), 16u);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 8), "MMRAWREC");
  EXPECT_EQ(bytes[8], 1);
  EXPECT_EQ(bytes[9] | bytes[10] | bytes[11], 0);
  const std::uint32_t h = bytes[12] | bytes[13] << 8 | bytes[14] << 16 | bytes[15] << 24;
  EXPECT_EQ(bytes[16], '{');
  EXPECT_EQ(bytes[16 + h - 1], '}');
  // 3 chunks of 13 header bytes + 3 + 0 + 3 payload bytes.
  EXPECT_EQ(bytes.size(), 16 + h + 3 * 13 + 6);
  // First chunk: float64 1.0 = 0x3FF0000000000000 little-endian, kind 0, length 3.
  const std::size_t c = 16 + h;
  EXPECT_EQ(bytes[c + 7], 0x3F);
  EXPECT_EQ(bytes[c + 6], 0xF0);
  EXPECT_EQ(bytes[c + 8], 0);
  EXPECT_EQ(bytes[c + 9], 3);
}

TEST(RawRecording, RoundTripsThroughAFile) {
  const auto dir = temp_dir();
  const std::string path = (dir / "take.mmraw").string();
  const auto rec = sample_recording();
  io::write_raw_recording(rec, path);
  // Atomic write: nothing but the file itself is left in the folder.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  const auto back = io::read_raw_recording(path);
  EXPECT_EQ(back.device_kind, "isotrak2");
  EXPECT_EQ(back.device_name, rec.device_name);
  EXPECT_EQ(back.nominal_rate_hz, 30);
  EXPECT_EQ(back.metadata.at("note"), "take 1");
  ASSERT_TRUE(back.calibration.valid);
  EXPECT_EQ(back.calibration.rotation, rec.calibration.rotation);
  EXPECT_EQ(back.calibration.origin, rec.calibration.origin);
  EXPECT_EQ(back.calibration.left_arm_length, 0.61);
  EXPECT_EQ(back.calibration.left_sensor, 1);
  ASSERT_EQ(back.chunks.size(), 3u);
  EXPECT_EQ(back.chunks[1].time_s, 1.0 + 1.0 / 3.0);  // exact doubles
  EXPECT_EQ(back.chunks[0].bytes, rec.chunks[0].bytes);
  EXPECT_EQ(back.chunks[2].kind, io::RawChunk::kEvent);
  std::filesystem::remove_all(dir);
}

TEST(RawRecording, ErrorsSayWhatAndWhere) {
  auto bytes = io::serialise_raw_recording(sample_recording());
  auto kind_of = [](const std::vector<std::uint8_t>& b, core::Error* out) {
    try {
      io::parse_raw_recording(b.data(), b.size(), "x.mmraw");
    } catch (const core::Error& e) {
      *out = e;
      return true;
    }
    return false;
  };
  core::Error e(core::ErrorKind::kIo, "");
  auto bad = bytes;
  bad[0] = 'X';
  ASSERT_TRUE(kind_of(bad, &e));
  EXPECT_EQ(e.kind(), core::ErrorKind::kNotFormat);
  EXPECT_EQ(e.where().path, "x.mmraw");
  bad = bytes;
  bad[8] = 2;
  ASSERT_TRUE(kind_of(bad, &e));
  EXPECT_EQ(e.kind(), core::ErrorKind::kUnsupported);
  bad = bytes;
  bad.pop_back();  // the last chunk is cut short
  ASSERT_TRUE(kind_of(bad, &e));
  EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().byte_offset, static_cast<std::int64_t>(bytes.size() - 3 - 13 + 9));
  bad = bytes;
  bad.resize(bytes.size() - 3 - 5);  // inside a chunk header
  ASSERT_TRUE(kind_of(bad, &e));
  EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().field, "chunk");
  bad = bytes;
  bad[17] = '#';  // broken JSON header
  ASSERT_TRUE(kind_of(bad, &e));
  EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().byte_offset, 16);
  EXPECT_THROW(io::read_raw_recording("/nonexistent/file.mmraw"), core::Error);
}

TEST(RawRecording, ValidationRefusesTimeGoingBack) {
  auto rec = sample_recording();
  rec.chunks[1].time_s = 0.5;
  try {
    io::serialise_raw_recording(rec);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "chunks[1].time_s");
  }
  rec = sample_recording();
  rec.device_kind.clear();
  EXPECT_THROW(io::serialise_raw_recording(rec), core::Error);
}

// A header integer beyond int is an error naming the field (nlohmann's own
// conversion of 1e20 to int is undefined).
TEST(RawRecording, HeaderIntegersOutOfRangeAreCorrupt) {
  for (const char* sensors : {"1e20", "9", "0", "2.5", "\"2\"", "18446744073709551615"}) {
    io::RawRecording r = sample_recording();
    auto bytes = io::serialise_raw_recording(r);
    const std::uint32_t h = bytes[12] | bytes[13] << 8 | bytes[14] << 16 | bytes[15] << 24;
    std::string header(bytes.begin() + 16, bytes.begin() + 16 + h);
    const auto at = header.find("\"sensors\":2");
    ASSERT_NE(at, std::string::npos) << header;
    header.replace(at, 11, std::string("\"sensors\":") + sensors);
    std::vector<std::uint8_t> edited(bytes.begin(), bytes.begin() + 12);
    for (int i = 0; i < 4; ++i) edited.push_back(static_cast<std::uint8_t>(header.size() >> (8 * i)));
    edited.insert(edited.end(), header.begin(), header.end());
    edited.insert(edited.end(), bytes.begin() + 16 + h, bytes.end());
    try {
      io::parse_raw_recording(edited.data(), edited.size(), "s.mmraw");
      ADD_FAILURE() << "accepted sensors " << sensors;
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt) << e.what();
      EXPECT_EQ(e.where().field, "sensors") << e.what();
    }
  }
}
