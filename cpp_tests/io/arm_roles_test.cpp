// Every ArmJoints field reachable by its name, and no other name.
#include "midimotion/io/arm_roles.h"

#include <gtest/gtest.h>

namespace mm = midimotion;

namespace {

TEST(ArmRoles, EveryNameReachesItsOwnField) {
  mm::io::ArmJoints j;
  for (const auto& name : mm::io::arm_joint_fields()) *mm::io::arm_joint_field(j, name) = name + "!";
  EXPECT_EQ(j.convention, "convention!");
  EXPECT_EQ(j.left_upper_arm, "left_upper_arm!");
  EXPECT_EQ(j.left_forearm, "left_forearm!");
  EXPECT_EQ(j.left_hand, "left_hand!");
  EXPECT_EQ(j.right_upper_arm, "right_upper_arm!");
  EXPECT_EQ(j.right_forearm, "right_forearm!");
  EXPECT_EQ(j.right_hand, "right_hand!");
  EXPECT_EQ(j.chest, "chest!");
  EXPECT_EQ(mm::io::arm_joint_field(j, "left_shoulder"), nullptr);
}

}  // namespace
