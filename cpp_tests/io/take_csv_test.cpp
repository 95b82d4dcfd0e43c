// CSV takes: exact round trip, metadata, and errors that name the line.
#include "midimotion/io/take_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "midimotion/core/error.h"

namespace mm = midimotion;
using mm::core::Error;
using mm::core::ErrorKind;

namespace {

mm::core::Take random_take(int n) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  mm::core::Take t;
  t.fps = 59.94;
  t.start_s = 0.1;
  t.left.resize(n, 3);
  t.right.resize(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      t.left(i, a) = u(g) / 3.0;  // full-precision values, not short decimals
      t.right(i, a) = u(g) * 1e-7;
    }
  t.left_arm_length = 0.6123456789012345;
  t.right_arm_length = 0.59;
  t.source = "test";
  return t;
}

Error parse_error(const std::string& text) {
  try {
    mm::io::parse_take_csv(text, "t.csv");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return Error(ErrorKind::kIo, "none");
}

const std::string kHeader = "time,left_x,left_y,left_z,right_x,right_y,right_z\n";

}  // namespace

TEST(TakeCsv, RoundTripIsExact) {
  const auto t = random_take(200);
  const auto dir = std::filesystem::temp_directory_path() / "midimotion_take_csv_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.csv").string();
  mm::io::write_take_csv(path, t, {{"piece", "one"}});
  const auto r = mm::io::read_take_csv(path);
  EXPECT_EQ(r.take.fps, t.fps);
  EXPECT_EQ(r.take.start_s, t.start_s);
  EXPECT_EQ(r.take.left_arm_length, t.left_arm_length);
  EXPECT_EQ(r.take.right_arm_length, t.right_arm_length);
  EXPECT_EQ(r.take.source, "test");
  ASSERT_EQ(r.take.frames(), 200);
  EXPECT_TRUE((r.take.left.array() == t.left.array()).all());
  EXPECT_TRUE((r.take.right.array() == t.right.array()).all());
  EXPECT_EQ(r.metadata.at("piece"), "one");
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(TakeCsv, FpsFromTimesWithoutMetadata) {
  std::string text = "# a plain comment\n" + kHeader;
  for (int i = 0; i < 5; ++i) text += std::to_string(i * 0.04) + ",0,0,0,0,0,0\r\n";
  const auto r = mm::io::parse_take_csv(text, "t.csv");
  EXPECT_NEAR(r.take.fps, 25.0, 1e-9);
  EXPECT_EQ(r.take.frames(), 5);
  EXPECT_EQ(r.metadata.count("resampled"), 0u);
}

TEST(TakeCsv, IrregularTimesAreResampledOntoTheGrid) {
  const std::string text = "# fps: 10\n" + kHeader + "0,0,0,0,0,0,0\n0.25,1,0,0,0,0,0\n0.5,2,0,0,0,0,0\n";
  const auto r = mm::io::parse_take_csv(text, "t.csv");
  ASSERT_EQ(r.take.frames(), 6);
  EXPECT_NEAR(r.take.left(1, 0), 0.4, 1e-12);
  EXPECT_NEAR(r.take.left(5, 0), 2.0, 1e-12);
  EXPECT_EQ(r.metadata.at("resampled"), "irregular times");
}

TEST(TakeCsv, BadHeaderNamesLineAndExpected) {
  const Error e = parse_error("# fps: 60\n\ntime,lx,ly,lz,rx,ry,rz\n");
  EXPECT_EQ(e.kind(), ErrorKind::kNotFormat);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_NE(e.message().find("time,left_x"), std::string::npos);
}

TEST(TakeCsv, BadLinesNameLineAndColumn) {
  Error e = parse_error(kHeader + "0,0,0,0,0,0,0\n0.1,0,0,x,0,0,0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().field, "left_z");
  e = parse_error(kHeader + "0,0,0,0,0,0\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(e.message().find("expected 7 columns"), std::string::npos);
  e = parse_error(kHeader + "0,0,0,0,0,0,0,0\n");
  EXPECT_NE(e.message().find("expected 7 columns"), std::string::npos);
  e = parse_error(kHeader + "0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().field, "time");
  e = parse_error(kHeader + "0,0,0,0,0,0,0\n0.1,nan,0,0,0,0,0\n");
  EXPECT_EQ(e.where().field, "left_x");
  EXPECT_NE(e.message().find("finite"), std::string::npos);
  e = parse_error("# fps: fast\n" + kHeader + "0,0,0,0,0,0,0\n");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().field, "fps");
}

TEST(TakeCsv, MissingFileIsAnIoError) {
  try {
    mm::io::read_take_csv("/nonexistent/dir/x.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_EQ(e.where().path, "/nonexistent/dir/x.csv");
  }
}

TEST(TakeCsv, WriterRefusesBadMetadataAndLeavesNoFile) {
  const auto t = random_take(3);
  const auto path = (std::filesystem::temp_directory_path() / "midimotion_bad_meta.csv").string();
  std::filesystem::remove(path);
  EXPECT_THROW(mm::io::write_take_csv(path, t, {{"bad key", "v"}}), Error);
  EXPECT_THROW(mm::io::write_take_csv(path, t, {{"k", "two\nlines"}}), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// The size policy (core/limits.h) is checked before the grid is allocated.
TEST(TakeCsv, TwoRowsAMillionSecondsApartAreRefusedBeforeAllocating) {
  // 90 bytes that would resample to 60 M frames (5.7 GB).
  const Error e = parse_error("# fps: 60\n" + kHeader + "0,0,0,0,0,0,0\n1e6,0,0,0,0,0,0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kInvalidData);
  EXPECT_NE(e.message().find("1e+06 s"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("21600"), std::string::npos) << e.what();
}

TEST(TakeCsv, ANegativeArmLengthNamesTheFileAndLineNotTheSourceLine) {
  // Found by the take_csv fuzzer: the take's checks named the '# source:'
  // text as the file.
  const Error e = parse_error("# fps: 60\n# source: dance.bvh\n# right_arm_length: -0.6\n" + kHeader +
                              "0,0,0,0,0,0,0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kInvalidData);
  EXPECT_EQ(e.where().path, "t.csv");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_EQ(e.where().field, "right_arm_length");
  EXPECT_NE(e.message().find("-0.6"), std::string::npos) << e.what();
  // A good file keeps its source.
  const auto ok = mm::io::parse_take_csv("# fps: 60\n# source: dance.bvh\n# right_arm_length: 0.6\n" + kHeader +
                                         "0,0,0,0,0,0,0\n", "t.csv");
  EXPECT_EQ(ok.take.source, "dance.bvh");
  EXPECT_EQ(ok.take.right_arm_length, 0.6);
}

TEST(TakeCsv, FrameRateAboveTheLimitNamesValueLimitAndLine) {
  const Error e = parse_error("# fps: 1e7\n" + kHeader + "0,0,0,0,0,0,0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().line, 1);
  EXPECT_EQ(e.where().field, "fps");
  EXPECT_NE(e.message().find("1e+07"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("1000 fps"), std::string::npos) << e.what();
  // Derived from the rows: 1 microsecond apart is 1e6 fps.
  const Error d = parse_error(kHeader + "0,0,0,0,0,0,0\n0.000001,0,0,0,0,0,0\n");
  EXPECT_NE(d.message().find("above the limit"), std::string::npos) << d.what();
}
