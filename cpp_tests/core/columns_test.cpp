// Building a Meter and NoteArrays from columns: every rule refused with the
// row it breaks, valid columns kept as given.
#include "midimotion/core/columns.h"

#include <gtest/gtest.h>

#include <string>

#include "midimotion/core/error.h"
#include "test_util.h"

namespace mm = midimotion;
using mm::core::meter_from_columns;
using mm::core::notes_from_columns;

namespace {

std::string field_of_error(void (*build)()) {
  const mm::core::Error e = mm::testing::thrown_error(build);
  EXPECT_EQ(e.kind(), mm::core::ErrorKind::kInvalidArgument);
  return e.where().field;
}

TEST(Columns, MeterKeepsValidColumns) {
  const auto m = meter_from_columns({0.0, 0.5, 1.0}, {0, 1, 0}, {2, 2, 2});
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m.beat_s[1], 0.5);
  EXPECT_EQ(m.beat_in_bar[1], 1);
  EXPECT_EQ(m.beats_in_bar[2], 2);
}

TEST(Columns, MeterRefusesEachRuleNamingTheBeat) {
  EXPECT_EQ(field_of_error([] { meter_from_columns({0.0, 1.0}, {0, 255}, {4, 4}); }), "meter[1]");
  EXPECT_EQ(field_of_error([] { meter_from_columns({0.0}, {-1}, {4}); }), "meter[0]");
  EXPECT_EQ(field_of_error([] { meter_from_columns({0.0}, {0}, {0}); }), "meter[0]");
  EXPECT_EQ(field_of_error([] { meter_from_columns({0.0}, {0}, {256}); }), "meter[0]");
  EXPECT_EQ(field_of_error([] { meter_from_columns({1.0, 0.5}, {0, 1}, {4, 4}); }), "meter[1]");  // order
  EXPECT_EQ(field_of_error([] { meter_from_columns({0.0, 1.0}, {0}, {4, 4}); }), "meter");       // lengths
}

TEST(Columns, NotesKeepValidColumnsInOrder) {
  const auto n = notes_from_columns({1.0, 0.0}, {1.5, 0.0}, {60, 127}, {1, 127}, {15, 0});
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n.onset_s[0], 1.0);
  EXPECT_EQ(n.pitch[1], 127);
  EXPECT_EQ(n.velocity[0], 1);
  EXPECT_EQ(n.channel[0], 15);
}

TEST(Columns, NotesRefuseEachRuleNamingTheNote) {
  EXPECT_EQ(field_of_error([] { notes_from_columns({0.0}, {1.0}, {128}, {64}, {0}); }), "notes[0]");
  EXPECT_EQ(field_of_error([] { notes_from_columns({0.0}, {1.0}, {60}, {0}, {0}); }), "notes[0]");
  EXPECT_EQ(field_of_error([] { notes_from_columns({0.0, 0.0}, {1.0, 1.0}, {60, 60}, {64, 64}, {0, 16}); }),
            "notes[1]");
  EXPECT_EQ(field_of_error([] { notes_from_columns({1.0}, {0.5}, {60}, {64}, {0}); }), "notes[0]");
  EXPECT_EQ(field_of_error([] { notes_from_columns({0.0}, {1.0, 2.0}, {60}, {64}, {0}); }), "notes");
}

}  // namespace
