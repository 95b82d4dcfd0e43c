// The sustain pedal the SMF reader gives every track with notes
// (io::pedal_of), against intervals worked out by hand from the control
// changes (96 ticks a quarter at the default 120 bpm: 96 ticks = 0.5 s).
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "midimotion/io/smf.h"
#include "smf_test_bytes.h"
#include "test_util.h"

namespace midimotion::testing {
namespace {

using Intervals = std::vector<std::pair<double, double>>;

Intervals intervals(const core::Pedal& p) {
  Intervals out;
  for (std::size_t k = 0; k < p.size(); ++k) out.emplace_back(p.down_s[k], p.up_s[k]);
  return out;
}

const Bytes kNoteOnChannel0{0x00, 0x90, 60, 100, 0x83, 0x60, 0x80, 60, 64};  // ticks 0..480 (2.5 s)

TEST(SmfPedal, PedalTrackOfTypeOneAppliesToTheNotesOfItsChannel) {
  const io::Song s = parse(smf_file(
      1, 96,
      {kNoteOnChannel0,
       {0x00, 0xB0, 64, 127,    // tick 0: down
        0x00, 0xB1, 64, 127,    // channel 1: not the notes' channel
        0x60, 0xB0, 64, 0,      // 96: up and down again at the same tick (a pedal change)
        0x00, 0xB0, 64, 127,
        0x30, 0xB0, 64, 100,    // 144: still down
        0x30, 0xB0, 64, 63,     // 192: 63 is up
        0x60, 0xB0, 64, 64}}));  // 288: 64 is down, held to the end (the note track's 2.5 s)
  const Intervals want{{0.0, 0.5}, {0.5, 1.0}, {1.5, 2.5}};
  EXPECT_EQ(intervals(s.tracks[0].notes.pedal), want);
  EXPECT_TRUE(s.tracks[1].notes.pedal.empty());  // no notes, none stored
  EXPECT_EQ(intervals(io::pedal_of(s, 0)), want);
  EXPECT_NO_THROW(s.tracks[0].notes.pedal.validate());
}

TEST(SmfPedal, NotesOnTwoChannelsAreHeldWhileEitherHolds) {
  const io::Song s = parse(smf_file(
      0, 96,
      {{0x00, 0x90, 60, 100, 0x00, 0x91, 64, 100,
        0x00, 0xB0, 64, 127,      // 0: channel 0 down
        0x60, 0xB1, 64, 127,      // 96: channel 1 down
        0x60, 0xB0, 64, 0,        // 192: channel 0 up, 1 still down
        0x60, 0xB1, 64, 0,        // 288: both up
        0x60, 0xB0, 64, 127,      // 384: down and up at one tick: no interval
        0x00, 0xB0, 64, 0,
        0x60, 0x80, 60, 64, 0x00, 0x81, 64, 64}}));
  EXPECT_EQ(intervals(s.tracks[0].notes.pedal), (Intervals{{0.0, 1.5}}));
}

TEST(SmfPedal, TypeTwoTracksKeepTheirOwnPedal) {
  const io::Song s = parse(smf_file(
      2, 96,
      {{0x00, 0xB0, 64, 127, 0x00, 0x90, 60, 100, 0x60, 0xB0, 64, 0, 0x60, 0x80, 60, 64},
       kNoteOnChannel0}));
  EXPECT_EQ(intervals(s.tracks[0].notes.pedal), (Intervals{{0.0, 0.5}}));
  EXPECT_TRUE(s.tracks[1].notes.pedal.empty());
}

TEST(SmfPedal, RealFileWithAPedalTrack) {
  MIDIMOTION_REQUIRE_SHARED_DATA();
  // The Mozart sonata keeps its pedal on a track without notes (track 3);
  // both hands' tracks get it, the same intervals.
  const io::Song s = io::read_smf((shared_data_dir() / "midi" / "pfa_Mozart_Sonata_Facile_1.mid").string());
  const core::Pedal& right = s.tracks[1].notes.pedal;
  ASSERT_GT(right.size(), 100u);
  EXPECT_EQ(intervals(right), intervals(s.tracks[2].notes.pedal));
  EXPECT_NO_THROW(right.validate());
  EXPECT_TRUE(s.tracks[3].notes.pedal.empty());  // the pedal track itself has no notes
}

}  // namespace
}  // namespace midimotion::testing
