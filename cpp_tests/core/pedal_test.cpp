// The sustain pedal's intervals: held-at and nearest-press queries against
// answers worked out by hand, and the rules validate() enforces.
#include "midimotion/core/pedal.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "midimotion/core/error.h"

namespace mm = midimotion;
using mm::core::Pedal;

namespace {

Pedal three_presses() {  // held on [1, 2), [2, 3.5) and [5, 6)
  Pedal p;
  p.push_back(1.0, 2.0);
  p.push_back(2.0, 3.5);
  p.push_back(5.0, 6.0);
  return p;
}

// "field: message" of what validate() refuses; empty when it accepts.
std::string refusal(const Pedal& p) {
  try {
    p.validate("notes.pedal");
  } catch (const mm::core::Error& e) {
    return e.where().field + ": " + e.message();
  }
  return "";
}

TEST(Pedal, HeldAtIncludesThePressAndExcludesTheRelease) {
  const Pedal p = three_presses();
  EXPECT_FALSE(p.held_at(0.999));
  EXPECT_TRUE(p.held_at(1.0));
  EXPECT_TRUE(p.held_at(2.0));   // released and pressed again at 2: held
  EXPECT_TRUE(p.held_at(3.49));
  EXPECT_FALSE(p.held_at(3.5));
  EXPECT_FALSE(p.held_at(4.0));
  EXPECT_TRUE(p.held_at(5.5));
  EXPECT_FALSE(p.held_at(6.0));
  EXPECT_FALSE(Pedal{}.held_at(1.0));
}

TEST(Pedal, NearestPressIsSignedAndTiesGoToTheLaterPress) {
  const Pedal p = three_presses();
  EXPECT_DOUBLE_EQ(p.to_nearest_press(0.0, 9.0), 1.0);
  EXPECT_NEAR(p.to_nearest_press(1.1, 9.0), -0.1, 1e-12);
  EXPECT_NEAR(p.to_nearest_press(1.9, 9.0), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(p.to_nearest_press(3.5, 9.0), 1.5);   // 1.5 to both 2 and 5: the later
  EXPECT_NEAR(p.to_nearest_press(3.4, 9.0), -1.4, 1e-12);
  EXPECT_DOUBLE_EQ(p.to_nearest_press(7.0, 9.0), -2.0);
  EXPECT_DOUBLE_EQ(p.to_nearest_press(2.0, 9.0), 0.0);
  EXPECT_DOUBLE_EQ(Pedal{}.to_nearest_press(2.0, 9.0), 9.0);
}

TEST(Pedal, ShiftedMovesEveryEdge) {
  const Pedal p = three_presses().shifted(1.5);
  EXPECT_DOUBLE_EQ(p.down_s[0], -0.5);
  EXPECT_DOUBLE_EQ(p.up_s[2], 4.5);
  EXPECT_EQ(refusal(p), "");
}

TEST(Pedal, ValidateNamesTheBrokenInterval) {
  EXPECT_EQ(refusal(three_presses()), "");
  Pedal lengths = three_presses();
  lengths.up_s.pop_back();
  EXPECT_NE(refusal(lengths).find("notes.pedal: down_s and up_s must have the same length"), std::string::npos);
  Pedal empty_interval;
  empty_interval.push_back(1.0, 1.0);
  EXPECT_NE(refusal(empty_interval).find("notes.pedal[0]: up_s must be after down_s"), std::string::npos);
  Pedal overlap = three_presses();
  overlap.down_s[2] = 3.0;
  EXPECT_NE(refusal(overlap).find("notes.pedal[2]: intervals must be sorted and disjoint"), std::string::npos);
  Pedal nan = three_presses();
  nan.up_s[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(nan).find("notes.pedal[1]: down_s and up_s must be finite"), std::string::npos);
}

}  // namespace
