// Acclaim ASF/AMC: parsing, the Acclaim forward kinematics, malformed files.
#include "midimotion/io/asf_amc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "midimotion/core/error.h"
#include "test_util.h"

namespace mm = midimotion;
using mm::core::Error;
using mm::core::ErrorKind;
using mm::core::Mat3;
using mm::core::Vec3;

namespace {

const char* kAsf = R"(# test skeleton
:version 1.10
:name tiny
:units
  mass 1.0
  length 1.0
  angle deg
:documentation
  two bones, an arm
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name upper
     direction 1 0 0
     length 2
     axis 0 0 -90 XYZ
    dof rx ry rz
    limits (-60.0 90.0)
           (-90.0 90.0)
           (-inf inf)
  end
  begin
     id 2
     name lower
     direction 0 1 0
     length 1.5
     axis 30 0 10 ZYX
    dof rz rx
    limits (-10 170) (0 20)
    bodymass 2.0
  end
:hierarchy
  begin
    root upper
    upper lower
  end
)";

const char* kAmc = R"(#!OML:ASF tiny.asf
:FULLY-SPECIFIED
:DEGREES
1
root 1 2 3 10 20 30
upper 15 -25 40
lower 50 -5
2
root 0 0 0 0 0 0
upper 0 0 0
lower 0 0
)";

Error amc_error(const std::string& amc) {
  const auto asf = mm::io::parse_asf(kAsf, "tiny.asf");
  try {
    mm::io::parse_amc(amc, "x.amc", asf);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorKind::kIo, "none");
}

Mat3 acclaim(double x, double y, double z, const char* order) {
  const double d = M_PI / 180.0;
  return mm::io::acclaim_rotation(Vec3(x * d, y * d, z * d), order);
}

}  // namespace

TEST(Asf, ParsesBonesUnitsAndHierarchy) {
  const auto asf = mm::io::parse_asf(kAsf, "tiny.asf");
  EXPECT_EQ(asf.name, "tiny");
  ASSERT_EQ(asf.bones.size(), 2u);
  EXPECT_EQ(asf.bones[1].axis_order, "ZYX");
  ASSERT_EQ(asf.bones[0].limits.size(), 3u);
  EXPECT_TRUE(std::isinf(asf.bones[0].limits[2].second));
  EXPECT_EQ(asf.bones[1].parent, "upper");
  const auto& sk = asf.skeleton;
  ASSERT_EQ(sk.joints.size(), 4u);  // root, upper, lower, lower_End
  EXPECT_EQ(sk.joints[3].name, "lower_End");
  EXPECT_EQ(sk.joints[2].offset, Vec3(2, 0, 0));
  EXPECT_EQ(sk.channel_count(), 6 + 3 + 2);
  // Length 1 and a figure 2 units across: metres by the size rule.
  EXPECT_EQ(sk.metres_per_unit, 1.0);
}

TEST(Asf, AcclaimForwardKinematics) {
  const auto asf = mm::io::parse_asf(kAsf, "tiny.asf");
  const auto clip = mm::io::parse_amc(kAmc, "x.amc", asf);
  ASSERT_EQ(clip.frames(), 2);
  const auto pose = mm::io::forward_kinematics(clip);
  // Expected by the Acclaim formulas: W = W_parent C M C^-1, M applied in dof order.
  const Mat3 c_up = acclaim(0, 0, -90, "XYZ"), c_lo = acclaim(30, 0, 10, "ZYX");
  const Mat3 root = acclaim(10, 20, 30, "XYZ");
  const Mat3 m_up = acclaim(15, -25, 40, "XYZ");
  const double d = M_PI / 180.0;
  const Mat3 m_lo = mm::io::axis_rotation(0, -5 * d) * mm::io::axis_rotation(2, 50 * d);  // rz then rx
  const Mat3 w_up = root * c_up * m_up * c_up.transpose();
  const Mat3 w_lo = w_up * c_lo * m_lo * c_lo.transpose();
  const Vec3 start(1, 2, 3);
  const Vec3 elbow = start + w_up * Vec3(2, 0, 0);
  const Vec3 tip = elbow + w_lo * Vec3(0, 1.5, 0);
  EXPECT_LT((pose.position(0, 1) - start).norm(), 1e-12);
  EXPECT_LT((pose.position(0, 2) - elbow).norm(), 1e-12);
  EXPECT_LT((pose.position(0, 3) - tip).norm(), 1e-12);
  EXPECT_LT((pose.rotation(0, 2) - w_lo).norm(), 1e-12);
  // Frame 2 is the rest pose.
  EXPECT_LT((pose.position(1, 3) - Vec3(2, 1.5, 0)).norm(), 1e-12);
}

TEST(Asf, RadiansHeader) {
  const auto asf = mm::io::parse_asf(kAsf, "tiny.asf");
  const auto clip = mm::io::parse_amc(":FULLY-SPECIFIED\n:RADIANS\n1\nroot 0 0 0 0 0 0\nupper 0 0 1.5707963267948966\nlower 0 0\n",
                                      "r.amc", asf);
  const auto pose = mm::io::forward_kinematics(clip);
  // rz of 90 degrees about the bone's axis C (a -90 degree z turn) = 90 about z.
  EXPECT_LT((pose.position(0, 2) - Vec3(0, 2, 0)).norm(), 1e-12);
}

TEST(Amc, MalformedFilesNameTheLine) {
  Error e = amc_error(":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nupper 0 0 0\nlower 0 0\n2\nroot 0 0 0 0 0 0\nupper 0 0 0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_NE(e.message().find("frame 2"), std::string::npos);
  EXPECT_NE(e.message().find("'lower'"), std::string::npos);
  e = amc_error(":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nhand 0 0 0\n");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_NE(e.message().find("unknown bone 'hand'"), std::string::npos);
  e = amc_error(":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nupper 0 0\n");
  EXPECT_EQ(e.where().line, 4);
  EXPECT_NE(e.message().find("3 values were expected, got 2"), std::string::npos);
  e = amc_error(":FULLY-SPECIFIED\n1\nroot 0 0 0 0 0 0\nupper 0 0 x\n");
  EXPECT_NE(e.message().find("'x'"), std::string::npos);
  e = amc_error("hello\n");
  EXPECT_EQ(e.kind(), ErrorKind::kNotFormat);
}

TEST(Asf, MalformedSkeletons) {
  auto err = [](const std::string& text) {
    try {
      mm::io::parse_asf(text, "b.asf");
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE();
    return Error(ErrorKind::kIo, "none");
  };
  std::string bad = kAsf;
  bad.replace(bad.find("upper lower"), 11, "upper wrist");
  Error e = err(bad);
  EXPECT_NE(e.message().find("unknown bone 'wrist'"), std::string::npos);
  EXPECT_EQ(e.where().line, 40);
  bad = kAsf;
  bad.replace(bad.find("length 1.5"), 10, "length xx");
  e = err(bad);
  EXPECT_NE(e.message().find("'xx'"), std::string::npos);
  EXPECT_EQ(err("just text\n").kind(), ErrorKind::kNotFormat);
}

TEST(Asf, CmuSkeletonAndClip) {
  MIDIMOTION_REQUIRE_SHARED_DATA();
  const auto dir = mm::testing::shared_data_dir() / "mocap";
  const auto asf = mm::io::read_asf((dir / "cmu_60.asf").string());
  EXPECT_EQ(asf.bones.size(), 30u);
  EXPECT_EQ(asf.length_unit, 0.45);
  EXPECT_NEAR(asf.skeleton.metres_per_unit, 0.0254 / 0.45, 1e-15);
  const auto clip = mm::io::read_amc((dir / "cmu_60_10.amc").string(), asf);
  EXPECT_EQ(clip.frames(), 1197);
  EXPECT_EQ(clip.values(0, clip.column("lhumerus", mm::io::Channel::kZrot)), 118.259);
  // Bone lengths hold in every frame.
  const auto pose = mm::io::forward_kinematics(clip);
  const auto& sk = clip.skeleton;
  double worst = 0;
  for (Eigen::Index f = 0; f < pose.frames; ++f)
    for (std::size_t j = 1; j < sk.joints.size(); ++j)
      worst = std::max(worst, std::abs((pose.position(f, static_cast<int>(j)) - pose.position(f, sk.joints[j].parent)).norm() -
                                       sk.joints[j].offset.norm()));
  EXPECT_LT(worst, 1e-9);
}

// Numbers that do not fit the integer they name are errors, not undefined
// conversions (frame -9223372036854775808 before).
TEST(Amc, FrameNumberBeyondTheLimitIsAnError) {
  const Error e = amc_error(":FULLY-SPECIFIED\n1e30\nroot 0 0 0 0 0 0\nupper 0 0 0\nlower 0 0\n");
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(e.message().find("frame number 1e+30"), std::string::npos) << e.what();
}

TEST(Asf, BoneIdBeyondIntIsAnError) {
  std::string bad = kAsf;
  bad.replace(bad.find("id 1"), 4, "id 1e20");
  try {
    mm::io::parse_asf(bad, "b.asf");
    ADD_FAILURE() << "accepted id 1e20";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
    EXPECT_EQ(e.where().field, "id");
    EXPECT_NE(e.message().find("bone id 1e+20"), std::string::npos) << e.what();
  }
}
