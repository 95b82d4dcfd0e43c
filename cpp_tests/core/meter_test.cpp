// The beat grid's metric position and strength against values worked out by
// hand on a 4/4 grid of 0.5-s beats.
#include "midimotion/core/meter.h"

#include <gtest/gtest.h>

#include "midimotion/core/error.h"

namespace mm = midimotion;
using mm::core::Meter;

namespace {

Meter two_bars_of_four() {  // beats at 0, 0.5, ..., 4.0 s; the last is the third downbeat
  Meter m;
  for (int k = 0; k <= 8; ++k) m.push_back(0.5 * k, k % 4, 4);
  return m;
}

TEST(Meter, BeatStrengthFollowsTheBarHierarchy) {
  EXPECT_EQ(mm::core::beat_strength(0, 4), 1.0);
  EXPECT_EQ(mm::core::beat_strength(2, 4), 0.5);   // 4/4: beat 3
  EXPECT_EQ(mm::core::beat_strength(1, 4), 0.25);
  EXPECT_EQ(mm::core::beat_strength(3, 6), 0.5);   // 6/8: the second group of three
  EXPECT_EQ(mm::core::beat_strength(2, 6), 0.25);
  EXPECT_EQ(mm::core::beat_strength(6, 9), 0.5);   // 9/8
  EXPECT_EQ(mm::core::beat_strength(1, 3), 0.25);  // 3/4 has no secondary accent
  EXPECT_EQ(mm::core::beat_strength(1, 2), 0.25);
  EXPECT_EQ(mm::core::beat_strength(0, 1), 1.0);
}

TEST(Meter, MetricPositionByHand) {
  const Meter m = two_bars_of_four();
  auto at = [&](double t) { return mm::core::metric_position(m, t); };
  EXPECT_TRUE(at(0.0).known);
  EXPECT_EQ(at(0.0).strength, 1.0);
  EXPECT_EQ(at(0.0).bar_phase, 0.0);
  EXPECT_EQ(at(1.0).strength, 0.5);     // beat 3 of the first bar
  EXPECT_EQ(at(0.5).strength, 0.25);
  EXPECT_EQ(at(0.25).strength, 0.125);  // the half beat
  EXPECT_NEAR(at(0.25).beat_phase, -0.5, 1e-12);
  EXPECT_EQ(at(0.15).strength, 0.0);    // 0.3 beats: off the grid
  EXPECT_NEAR(at(0.15).beat_phase, 0.3, 1e-12);
  // 0.9 of a beat before the next downbeat: that downbeat's strength, early.
  EXPECT_EQ(at(1.95).strength, 1.0);
  EXPECT_NEAR(at(1.95).beat_phase, -0.1, 1e-12);
  EXPECT_NEAR(at(1.95).bar_phase, 3.9 / 4.0, 1e-12);
  EXPECT_NEAR(at(2.75).bar_phase, 1.5 / 4.0, 1e-12);
  // Outside the grid: nothing known.
  EXPECT_FALSE(at(-0.1).known);
  EXPECT_FALSE(at(4.0).known);
  EXPECT_EQ(at(4.2).strength, 0.0);
  EXPECT_FALSE(mm::core::metric_position(Meter{}, 1.0).known);
}

TEST(Meter, ValidateNamesTheBrokenBeat) {
  Meter m = two_bars_of_four();
  m.validate();
  m.beat_s[3] = m.beat_s[2];
  try {
    m.validate("notes.meter");
    FAIL() << "a repeated beat time was accepted";
  } catch (const mm::core::Error& e) {
    EXPECT_EQ(e.where().field, "notes.meter[3]");
  }
  Meter n = two_bars_of_four();
  n.beat_in_bar[1] = 4;
  EXPECT_THROW(n.validate(), mm::core::Error);
  Meter s = two_bars_of_four().shifted(1.0);
  EXPECT_EQ(s.beat_s.front(), -1.0);
  EXPECT_EQ(s.beat_in_bar, two_bars_of_four().beat_in_bar);
}

}  // namespace
