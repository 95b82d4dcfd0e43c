#include "midimotion/core/error.h"

#include <gtest/gtest.h>

#include "midimotion/core/types.h"

using namespace midimotion::core;

TEST(Error, MessageCarriesPlace) {
  Location where;
  where.path = "song.mid";
  where.byte_offset = 14;
  where.field = "division";
  Error e(ErrorKind::kCorrupt, "expected a non-zero division", where);
  EXPECT_STREQ(e.what(), "song.mid, byte 14, field 'division': expected a non-zero division");
  EXPECT_EQ(e.kind(), ErrorKind::kCorrupt);
  EXPECT_EQ(e.where().byte_offset, 14);
  EXPECT_EQ(e.message(), "expected a non-zero division");
}

TEST(Error, NoPlaceMeansPlainMessage) {
  Error e(ErrorKind::kInvalidArgument, "fps must be > 0");
  EXPECT_STREQ(e.what(), "fps must be > 0");
  EXPECT_STREQ(error_kind_name(e.kind()), "invalid_argument");
}

TEST(Take, ValidateNamesTheField) {
  Take t;
  t.left = Positions::Zero(3, 3);
  t.right = Positions::Zero(2, 3);
  try {
    t.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().field, "right");
  }
  t.right = Positions::Zero(3, 3);
  t.fps = 0;
  try {
    t.validate();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().field, "fps");
  }
}
