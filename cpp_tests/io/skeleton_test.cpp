// Forward kinematics properties on a small hand-made BVH.
#include "midimotion/io/skeleton.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "midimotion/io/bvh.h"

namespace mm = midimotion;

namespace {

// A root with a 3-bone chain; mixed channel orders; root moves and turns.
const char* kArm = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 1 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  JOINT Upper
  {
    OFFSET 0.3 0.5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Lower
    {
      OFFSET 0.3 0 0
      CHANNELS 3 Xrotation Yrotation Zrotation
      End Site
      {
        OFFSET 0.25 0 0
      }
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.5
0 1 0 0 0 0 0 0 0 0 0 0
0.5 1.2 -0.3 30 10 -20 45 12 -70 5 80 15
2 0.9 1 -120 40 10 -10 90 33 -45 20 60
)";

}  // namespace

TEST(Skeleton, BoneLengthsArePreservedEveryFrame) {
  const auto clip = mm::io::parse_bvh(kArm, "arm.bvh");
  const auto pose = mm::io::forward_kinematics(clip);
  const auto& sk = clip.skeleton;
  for (Eigen::Index f = 0; f < pose.frames; ++f)
    for (std::size_t j = 1; j < sk.joints.size(); ++j) {
      const double len = (pose.position(f, static_cast<int>(j)) - pose.position(f, sk.joints[j].parent)).norm();
      EXPECT_NEAR(len, sk.joints[j].offset.norm(), 1e-12) << "frame " << f << " joint " << sk.joints[j].name;
    }
}

TEST(Skeleton, RestFrameEqualsOffsetsAndRotationsAreOrthonormal) {
  const auto clip = mm::io::parse_bvh(kArm, "arm.bvh");
  const auto pose = mm::io::forward_kinematics(clip);
  const auto rest = clip.skeleton.rest_positions();
  // Frame 0 has all channels at zero except the root's Yposition = offset.
  for (int j = 0; j < pose.joints; ++j)
    EXPECT_LT((pose.position(0, j) - rest.row(j).transpose()).norm(), 1e-12);
  for (Eigen::Index f = 0; f < pose.frames; ++f)
    for (int j = 0; j < pose.joints; ++j) {
      const auto r = pose.rotation(f, j);
      EXPECT_LT((r * r.transpose() - mm::core::Mat3::Identity()).norm(), 1e-12);
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    }
}

TEST(Skeleton, RootTranslationMovesEveryJointEqually) {
  auto clip = mm::io::parse_bvh(kArm, "arm.bvh");
  const auto before = mm::io::forward_kinematics(clip);
  const mm::core::Vec3 shift(0.7, -0.2, 3.0);
  for (int k = 0; k < 3; ++k) clip.values.col(k).array() += shift[k];
  const auto after = mm::io::forward_kinematics(clip);
  for (Eigen::Index f = 0; f < before.frames; ++f)
    for (int j = 0; j < before.joints; ++j)
      EXPECT_LT((after.position(f, j) - before.position(f, j) - shift).norm(), 1e-12);
}

TEST(Skeleton, RotationsComposeInChannelOrder) {
  // Upper has Z X Y: R = Rz Rx Ry; check the Lower joint's position directly.
  const auto clip = mm::io::parse_bvh(kArm, "arm.bvh");
  const auto pose = mm::io::forward_kinematics(clip, 1, 2);
  const double d = M_PI / 180.0;
  using mm::io::axis_rotation;
  const auto* v = clip.values.data() + clip.values.cols();
  const mm::core::Mat3 root = axis_rotation(1, v[3] * d) * axis_rotation(0, v[4] * d) * axis_rotation(2, v[5] * d);
  const mm::core::Mat3 upper = axis_rotation(2, v[6] * d) * axis_rotation(0, v[7] * d) * axis_rotation(1, v[8] * d);
  const mm::core::Vec3 p_root(v[0], v[1], v[2]);
  const mm::core::Vec3 p_upper = p_root + root * mm::core::Vec3(0.3, 0.5, 0);
  const mm::core::Vec3 p_lower = p_upper + root * upper * mm::core::Vec3(0.3, 0, 0);
  EXPECT_LT((pose.position(0, 1) - p_upper).norm(), 1e-12);
  EXPECT_LT((pose.position(0, 2) - p_lower).norm(), 1e-12);
  // Range selection returns just that frame.
  EXPECT_EQ(pose.frames, 1);
}
