// Edits of a song in memory: controller selection, program, notes, tempo and
// time signatures, each against a value worked out by hand.
#include "midimotion/io/song_edit.h"

#include <gtest/gtest.h>

#include "midimotion/core/error.h"

namespace mm = midimotion;
using mm::io::Song;
using mm::io::Track;

namespace {

TEST(SongEdit, ControllerEventsKeepOnlyThatNumberInOrder) {
  Track t;
  t.controllers.push_back(0, 0, 64, 127);
  t.controllers.time_s.push_back(0.0);
  t.controllers.push_back(10, 1, 7, 100);
  t.controllers.time_s.push_back(0.1);
  t.controllers.push_back(20, 2, 64, 0);
  t.controllers.time_s.push_back(0.2);
  const auto c = mm::io::controller_events(t, 64);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.tick[1], 20);
  EXPECT_EQ(c.channel[1], 2);
  EXPECT_EQ(c.value[0], 127);
  EXPECT_EQ(c.time_s[1], 0.2);
  EXPECT_EQ(mm::io::controller_events(t, 1).size(), 0u);
}

TEST(SongEdit, SetProgramReplacesProgramsAndRefusesOutOfRange) {
  Track t;
  t.programs = {3, 5};
  t.program_changes.tick.push_back(0);
  mm::io::set_program(t, 40);
  EXPECT_EQ(t.programs, std::vector<int>{40});
  EXPECT_EQ(t.program_changes.tick.size(), 0u);
  EXPECT_THROW(mm::io::set_program(t, 128), mm::core::Error);
  EXPECT_THROW(mm::io::set_program(t, -1), mm::core::Error);
  EXPECT_EQ(t.programs, std::vector<int>{40});
}

TEST(SongEdit, ReplaceNotesDropsTheirTicks) {
  Track t;
  t.note_on_tick = {0};
  t.note_off_tick = {10};
  mm::core::NoteArrays n;
  n.push_back(0.0, 1.0, 60, 64, 0);
  n.push_back(1.0, 2.0, 62, 64, 0);
  mm::io::replace_notes(t, n);
  EXPECT_EQ(t.notes.size(), 2u);
  EXPECT_TRUE(t.note_on_tick.empty());
  EXPECT_TRUE(t.note_off_tick.empty());
}

TEST(SongEdit, TempoChangesStaySortedWithTheirSeconds) {
  Song s;
  s.division.ticks_per_quarter = 480;
  mm::io::add_tempo(s, 60.0, 960);   // from tick 960: one quarter a second
  mm::io::add_tempo(s, 120.0, 0);    // before it: two quarters a second
  ASSERT_EQ(s.tempo_map.size(), 2u);
  EXPECT_EQ(s.tempo_map[0].tick, 0);
  EXPECT_EQ(s.tempo_map[0].us_per_quarter, 500000);
  EXPECT_EQ(s.tempo_map[1].us_per_quarter, 1000000);
  EXPECT_DOUBLE_EQ(s.tempo_map[1].time_s, 1.0);  // two quarters at 120 bpm
  EXPECT_THROW(mm::io::add_tempo(s, 3.5, 0), mm::core::Error);
  EXPECT_THROW(mm::io::add_tempo(s, 7e7, 0), mm::core::Error);
  mm::io::add_time_signature(s, 3, 4, 1440);  // one quarter past tick 960
  ASSERT_EQ(s.time_signatures.size(), 1u);
  EXPECT_EQ(s.time_signatures[0].numerator, 3);
  EXPECT_DOUBLE_EQ(s.time_signatures[0].time_s, 2.0);
}

}  // namespace
