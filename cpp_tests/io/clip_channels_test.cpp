// Channels by name: both spellings in any case, labels in column order, one
// channel's values equal to its column.
#include "midimotion/io/clip_channels.h"

#include <gtest/gtest.h>

#include "midimotion/core/error.h"

namespace mm = midimotion;
using mm::io::Channel;

namespace {

mm::io::Clip two_joint_clip() {
  mm::io::Clip c;
  mm::io::Joint root;
  root.name = "Hips";
  root.channels = {Channel::kXpos, Channel::kZrot};
  mm::io::Joint arm;
  arm.name = "Arm";
  arm.parent = 0;
  arm.first_channel = 2;
  arm.channels = {Channel::kXrot};
  c.skeleton.joints = {root, arm};
  c.values = mm::core::RowMatrix(2, 3);
  c.values << 1, 2, 3, 4, 5, 6;
  return c;
}

TEST(ClipChannels, NamesParseInEitherSpellingAndAnyCase) {
  EXPECT_EQ(mm::io::channel_from_name("Xposition"), Channel::kXpos);
  EXPECT_EQ(mm::io::channel_from_name("zROTATION"), Channel::kZrot);
  EXPECT_EQ(mm::io::channel_from_name("ry"), Channel::kYrot);
  EXPECT_EQ(mm::io::channel_from_name("L"), Channel::kLength);
  EXPECT_THROW(mm::io::channel_from_name("wrot"), mm::core::Error);
}

TEST(ClipChannels, LabelsAndValuesFollowTheColumns) {
  const auto c = two_joint_clip();
  EXPECT_EQ(mm::io::channel_labels(c),
            (std::vector<std::string>{"Hips.Xposition", "Hips.Zrotation", "Arm.Xrotation"}));
  EXPECT_EQ(mm::io::channel_values(c, "Arm", "rx"), (std::vector<double>{3, 6}));
  EXPECT_EQ(mm::io::channel_values(c, "Hips", "zrotation"), (std::vector<double>{2, 5}));
  try {
    mm::io::channel_values(c, "Arm", "Yrotation");
    ADD_FAILURE() << "no error";
  } catch (const mm::core::Error& e) {
    EXPECT_EQ(e.where().field, "channel");
  }
}

}  // namespace
