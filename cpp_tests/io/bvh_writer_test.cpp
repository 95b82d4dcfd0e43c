// BVH writing: what the writer produces reads back with the project's BVH
// reader into the same skeleton and channel values.
#include "midimotion/io/bvh_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "midimotion/core/error.h"
#include "midimotion/io/bvh.h"

namespace io = midimotion::io;
namespace core = midimotion::core;

namespace {
io::Clip small_clip() {
  io::Clip c;
  c.frame_time = 1.0 / 30.0;
  auto& j = c.skeleton.joints;
  io::Joint root;
  root.name = "Chest";
  root.channels = {io::Channel::kXpos, io::Channel::kYpos, io::Channel::kZpos,
                   io::Channel::kZrot, io::Channel::kXrot, io::Channel::kYrot};
  j.push_back(root);
  io::Joint arm;
  arm.name = "LeftUpperArm";
  arm.parent = 0;
  arm.offset = core::Vec3(0.18, 0.0, 0.0);
  arm.channels = {io::Channel::kZrot, io::Channel::kXrot, io::Channel::kYrot};
  arm.first_channel = 6;
  j.push_back(arm);
  io::Joint end;
  end.name = "LeftUpperArm_End";
  end.parent = 1;
  end.end_site = true;
  end.offset = core::Vec3(0.3, 0.0, 0.0);
  end.first_channel = 9;
  j.push_back(end);
  c.values = core::RowMatrix(4, 9);
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 9; ++k) c.values(f, k) = 0.25 * f - 0.1 * k + (k >= 3 ? 10.0 * k : 0.0);
  return c;
}
}  // namespace

TEST(BvhWriter, RoundTripsThroughTheReader) {
  const io::Clip c = small_clip();
  const auto dir = std::filesystem::temp_directory_path() / "midimotion_bvh_writer_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "arms.bvh").string();
  io::write_bvh(c, path);
  io::BvhOptions opt;
  opt.metres_per_unit = 1.0;
  const io::Clip back = io::read_bvh(path, opt);
  ASSERT_EQ(back.skeleton.joints.size(), 3u);
  EXPECT_EQ(back.skeleton.joints[1].name, "LeftUpperArm");
  EXPECT_TRUE(back.skeleton.joints[2].end_site);
  EXPECT_LT((back.skeleton.joints[2].offset - c.skeleton.joints[2].offset).norm(), 1e-12);
  EXPECT_NEAR(back.frame_time, c.frame_time, 1e-9);
  ASSERT_EQ(back.values.rows(), 4);
  ASSERT_EQ(back.values.cols(), 9);
  // Rotations are written in degrees; the reader keeps file units (degrees).
  EXPECT_LT((back.values - c.values).cwiseAbs().maxCoeff(), 1e-6);
  // Nothing but the file is left in the folder (atomic write).
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(BvhWriter, RefusesWhatBvhCannotHold) {
  io::Clip c = small_clip();
  c.skeleton.joints[1].name = "two words";
  EXPECT_THROW(io::format_bvh(c), core::Error);
  c = small_clip();
  c.values.resize(4, 5);
  EXPECT_THROW(io::format_bvh(c), core::Error);
  c = small_clip();
  try {
    io::write_bvh(c, "/nonexistent-folder/x.bvh");
    ADD_FAILURE();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kIo);
    EXPECT_EQ(e.where().path, "/nonexistent-folder/x.bvh");
  }
}

TEST(BvhWriter, NumbersReadBackWithinNineSignificantDigits) {
  // The worst case of 9 digits (a mantissa just above 1, and one of 1.111...
  // with many digits, as a fuzzer wrote it) and the tiny values written as 0.
  io::Clip c = small_clip();
  const double worst[] = {1.000000005e7, 1.111111111111111e119, -9.999999995e-3, 4.9e-13, 123.456789012345};
  for (int k = 0; k < 5; ++k) c.values(1, k) = worst[k];
  io::BvhOptions opt;
  opt.metres_per_unit = 1.0;
  const io::Clip back = io::parse_bvh(io::format_bvh(c), "round-trip.bvh", opt);
  for (Eigen::Index i = 0; i < c.values.size(); ++i) {
    const double a = c.values.data()[i], b = back.values.data()[i];
    EXPECT_LE(std::abs(a - b), 5e-9 * std::abs(a) + 5e-13) << i;
  }
  EXPECT_EQ(back.values(1, 3), 0.0);
  EXPECT_NE(back.values(1, 1), c.values(1, 1));  // 9 digits, not exact: the bound is what is promised
}
