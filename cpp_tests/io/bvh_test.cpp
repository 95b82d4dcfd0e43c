// BVH reader: layout variants, malformed inputs with line numbers, known
// values of real files.
#include "midimotion/io/bvh.h"

#include <gtest/gtest.h>

#include "midimotion/core/error.h"
#include "test_util.h"

namespace mm = midimotion;
using mm::core::Error;
using mm::core::ErrorKind;

namespace {

std::string small(const std::string& motion, const std::string& channels = "CHANNELS 3 Zrotation Xrotation Yrotation") {
  return "HIERARCHY\r\nROOT my:Hips\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
         "Xrotation Yrotation\r\n\r\n\tJOINT my:Spine\r\n\t{\r\n\t\tOFFSET 0 10 0\r\n\t\t" +
         channels + "\r\n\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 5 0\r\n\t\t}\r\n\t}\r\n}\r\nMOTION\r\n" + motion;
}

Error error_of(const std::string& text) {
  try {
    mm::io::parse_bvh(text, "x.bvh");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorKind::kIo, "none");
}

}  // namespace

TEST(Bvh, ReadsCrlfTabsBlankLinesAndColonNames) {
  const auto c = mm::io::parse_bvh(small("Frames: 2\r\nFrame Time:\t0.5\r\n1 2 3 0 0 0 10 20 30\r\n\r\n4 5 6 1 2 3 4 5 6\r\n"), "x.bvh");
  ASSERT_EQ(c.skeleton.joints.size(), 3u);
  EXPECT_EQ(c.skeleton.joints[0].name, "my:Hips");
  EXPECT_EQ(c.skeleton.joints[1].name, "my:Spine");
  EXPECT_EQ(c.skeleton.joints[2].name, "my:Spine_End");
  EXPECT_TRUE(c.skeleton.joints[2].end_site);
  EXPECT_EQ(c.frames(), 2);
  EXPECT_EQ(c.frame_time, 0.5);
  EXPECT_EQ(c.values(1, 8), 6.0);
  EXPECT_EQ(c.column("my:Spine", mm::io::Channel::kYrot), 8);
  EXPECT_EQ(c.skeleton.joints[1].channels[0], mm::io::Channel::kZrot);
  // 15 units tall: CMU ASF units by the size rule.
  EXPECT_NEAR(c.skeleton.metres_per_unit, 0.0254 / 0.45, 1e-12);
  EXPECT_EQ(mm::io::parse_bvh(small("Frames: 0\nFrame Time: 0.1\n"), "x", {0.01}).skeleton.metres_per_unit, 0.01);
}

TEST(Bvh, WrongValueCountNamesTheLine) {
  const Error e = error_of(small("Frames: 2\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8\n"));
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().line, 21);
  EXPECT_NE(e.message().find("expected 9 values"), std::string::npos);
}

TEST(Bvh, TooFewFramesIsRefused) {
  const Error e = error_of(small("Frames: 3\nFrame Time: 0.1\n1 2 3 4 5 6 7 8 9\n"));
  EXPECT_NE(e.message().find("3 frames but the file has"), std::string::npos) << e.what();
}

TEST(Bvh, MalformedHierarchies) {
  EXPECT_EQ(error_of("MOTION\n").kind(), ErrorKind::kNotFormat);
  Error e = error_of(small("Frames: 1\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n", "CHANNELS 3 Zrotation Xrotation"));
  EXPECT_EQ(e.where().line, 10);
  EXPECT_NE(e.message().find("says 3 channels but names 2"), std::string::npos);
  e = error_of(small("Frames: 1\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n", "CHANNELS 3 Zrotation Xrotation Wrotation"));
  EXPECT_NE(e.message().find("Wrotation"), std::string::npos);
  e = error_of("HIERARCHY\nROOT a\nOFFSET 0 0 0\n");
  EXPECT_EQ(e.where().line, 3);
  e = error_of("HIERARCHY\nROOT a\n{\nOFFSET 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 1\n");
  EXPECT_EQ(e.where().line, 4);
  e = error_of("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nMOTION\n");
  EXPECT_NE(e.message().find("MOTION before"), std::string::npos);
  e = error_of(small("Frames: x\nFrame Time: 0.1\n"));
  EXPECT_EQ(e.where().line, 18);
  e = error_of(small("Frames: 1\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 zz\n"));
  EXPECT_NE(e.message().find("'zz'"), std::string::npos);
}

TEST(Bvh, MocapBankKnownValues) {
  MIDIMOTION_REQUIRE_SHARED_DATA();
  const auto c = mm::io::read_bvh((mm::testing::shared_data_dir() / "mocap" / "bvhpython_test_mocapbank.bvh").string());
  EXPECT_EQ(c.frames(), 455);
  EXPECT_DOUBLE_EQ(c.frame_time, 0.033333);
  const auto& sk = c.skeleton;
  const int elbow = sk.find("RightElbow");
  ASSERT_GE(elbow, 0);
  EXPECT_EQ(sk.joints[static_cast<std::size_t>(elbow)].offset, mm::core::Vec3(-2.6865, -25.0857, 1.2959));
  EXPECT_EQ(c.values(22, c.column("Hips", mm::io::Channel::kXrot)), -20.98);
  EXPECT_EQ(c.values(22, c.column("Chest", mm::io::Channel::kXrot)), 17.65);
  EXPECT_EQ(c.values(22, c.column("Neck", mm::io::Channel::kXrot)), -6.77);
  EXPECT_EQ(c.values(22, c.column("Head", mm::io::Channel::kYrot)), 8.47);
  EXPECT_NEAR(c.values.col(c.column("Hips", mm::io::Channel::kXpos)).sum(), -19735.9027, 1e-4);
  EXPECT_EQ(sk.joints[static_cast<std::size_t>(sk.find("LeftShoulder"))].parent, 3);
  EXPECT_EQ(sk.joints[static_cast<std::size_t>(sk.find("Chest"))].parent, 0);
}

// Declared sizes are checked against the limits and the bytes that follow
// before anything is allocated; rows grow with what is read.
TEST(Bvh, HugeDeclaredFrameCountIsRefusedAgainstTheBytesLeft) {
  // 100 M frames x 9 channels would be 7 GB; the file has a few bytes.
  Error e = error_of(small("Frames: 100000000\nFrame Time: 0.01\n1 2 3 0 0 0 10 20 30\n"));
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().field, "Frames");
  EXPECT_NE(e.message().find("16777216"), std::string::npos) << e.what();
  e = error_of(small("Frames: 1000000\nFrame Time: 0.01\n1 2 3 0 0 0 10 20 30\n"));
  EXPECT_NE(e.message().find("room for at most 2 ("), std::string::npos) << e.what();
  e = error_of(small("Frames: 1e300\nFrame Time: 0.01\n1 2 3 0 0 0 10 20 30\n"));
  EXPECT_EQ(e.where().field, "Frames");
}

TEST(Bvh, FrameTimeOutsideThePolicyIsRefused) {
  // 1e300 s per frame made a take of -9,223,372,036,854,775,807 frames.
  Error e = error_of(small("Frames: 1\nFrame Time: 1e300\n1 2 3 0 0 0 10 20 30\n"));
  EXPECT_EQ(e.where().field, "Frame Time");
  EXPECT_NE(e.message().find("21600"), std::string::npos) << e.what();
  // 1e-300 s per frame is 1e300 fps.
  e = error_of(small("Frames: 1\nFrame Time: 1e-300\n1 2 3 0 0 0 10 20 30\n"));
  EXPECT_EQ(e.where().field, "Frame Time");
  EXPECT_NE(e.message().find("1000 fps"), std::string::npos) << e.what();
}
