// The SYNTHETIC reference performer: its calls follow its habits, takes are
// seeded, smooth and within reach, and motion analysis finds its peaks.
#include "midimotion/motion/reference_performer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/motion/analysis.h"

namespace mm = midimotion;
using mm::motion::PerformerHabits;
using mm::motion::ReferencePerformer;

namespace {

// Soft quarter notes at 0.5 s on a stepwise line, with one loud accent at
// 2.0 s (no leap) and one leap up to a high point at 4.0 s (soft).
mm::core::NoteArrays accent_and_leap(double start = 0.0) {
  mm::core::NoteArrays n;
  const int pitch[] = {60, 62, 60, 62, 60, 62, 60, 62, 72, 62, 60, 62, 60, 62};
  for (int k = 0; k < 14; ++k) {
    const double t = 0.5 * k;
    const int vel = (t == 2.0) ? 120 : 50;
    n.push_back(start + t, start + t + 0.45, pitch[k], vel, 0);
  }
  return n;
}

}  // namespace

TEST(ReferencePerformer, CallsFollowHabits) {
  PerformerHabits loud;
  loud.pitch_leap_weight = 0.0;
  PerformerHabits leap;
  leap.loudness_accent_weight = 0.0;
  const auto n = accent_and_leap();
  // The first note rises from silence: an accent for the loudness performer.
  EXPECT_EQ(ReferencePerformer(loud).calls(n), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(ReferencePerformer(leap).calls(n), (std::vector<double>{4.0}));
  EXPECT_EQ(ReferencePerformer(PerformerHabits{}).calls(n), (std::vector<double>{0.0, 2.0, 4.0}));
  PerformerHabits pulse;
  pulse.onset_weight = 1.0;
  pulse.min_interval_s = 0.0;
  EXPECT_EQ(ReferencePerformer(pulse).calls(n).size(), 14u);
}

TEST(ReferencePerformer, FurtherHabitsCallTheirOwnEvents) {
  // Quarter notes at 0.5 s: soft (50) with a mezzo-forte run, a leap down
  // to a low point at 3.0 s and a gap after the note at 5.0 s.
  mm::core::NoteArrays n;
  const int pitch[] = {64, 65, 64, 65, 64, 65, 55, 57, 59, 60, 62};
  const int vel[] = {50, 50, 50, 50, 80, 50, 50, 50, 50, 50, 50};
  for (int k = 0; k < 11; ++k) {
    const double t = k < 10 ? 0.5 * k : 6.5;
    n.push_back(t, t + 0.45, pitch[k], vel[k], 0);
  }
  PerformerHabits none;
  none.loudness_accent_weight = 0.0;
  none.pitch_leap_weight = 0.0;
  PerformerHabits context = none, down = none, phrase = none;
  context.context_accent_weight = 1.0;
  context.accent_threshold = 0.15;  // 80/127 - 50/127 = 0.236 over the context; 0.39 from silence
  down.leap_down_weight = 1.0;
  phrase.phrase_end_weight = 1.0;
  EXPECT_EQ(ReferencePerformer(context).calls(n), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(ReferencePerformer(down).calls(n), (std::vector<double>{3.0}));
  // The note at 4.5 s is followed by 2.0 s (4 x the 0.5 s IOI); the last note ends the music.
  EXPECT_EQ(ReferencePerformer(phrase).calls(n), (std::vector<double>{4.5, 6.5}));
  EXPECT_TRUE(ReferencePerformer(none).calls(n).empty());
  PerformerHabits bad_gap;
  bad_gap.gap_factor = 1.0;
  EXPECT_THROW(bad_gap.validate(), mm::core::Error);
}

TEST(ReferencePerformer, SeededSmoothAndWithinReach) {
  PerformerHabits h;
  h.onset_weight = 0.5;  // every onset: plenty of peaks
  const ReferencePerformer perf(h);
  const auto n = accent_and_leap();
  const auto a = perf.perform(n, 0, 7, 60.0, -1, 0.5);
  const auto b = perf.perform(n, 0, 7, 60.0, -1, 0.5);
  const auto c = perf.perform(n, 0, 8, 60.0, -1, 0.5);
  EXPECT_EQ(a.take.frames(), static_cast<Eigen::Index>(std::ceil((0.5 + n.offset_s.back() + 1.0) * 60)));
  EXPECT_TRUE(a.take.left == b.take.left && a.take.right == b.take.right);
  EXPECT_FALSE(a.take.left == c.take.left);
  EXPECT_DOUBLE_EQ(a.take.left_arm_length, 0.6);
  EXPECT_NE(a.take.source.find("SYNTHETIC"), std::string::npos);
  a.take.validate();
  // Smooth: no frame-to-frame jump above 5 cm; within 0.95 arm of the shoulder.
  for (int side = 0; side < 2; ++side) {
    const auto& p = side == 0 ? a.take.left : a.take.right;
    const mm::core::Vec3 shoulder(side == 0 ? 0.18 : -0.18, 0.0, 0.0);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      EXPECT_LE((p.row(i).transpose() - shoulder).norm(), 0.95 * 0.6 + 1e-9);
      if (i > 0) {
        EXPECT_LT((p.row(i) - p.row(i - 1)).norm(), 0.05);
      }
    }
    // Mirror image: the left hand is on the left (x > 0 on average), the right on the right.
    EXPECT_GT(side == 0 ? p.col(0).mean() : -p.col(0).mean(), 0.1);
  }
}

TEST(ReferencePerformer, AnalysisFindsItsPeaks) {
  // Without jitter and skips, the take's motion peaks are the calls.
  PerformerHabits h;
  h.onset_weight = 0.5;
  h.timing_jitter_s = 0.0;
  h.skip_probability = 0.0;
  h.spatial_jitter_m = 0.0;
  const auto n = accent_and_leap(1.0);  // the first call away from the piece's first frame
  const auto perf = ReferencePerformer(h).perform(n, 0, 1, 60.0, -1, 1.0);
  ASSERT_EQ(perf.left_peaks_s, perf.called_s);
  mm::motion::PieceTakes p;
  p.takes = {perf.take};
  p.offset_s = {1.0};
  p.frames = static_cast<Eigen::Index>(8.0 * 60) + 1;
  const auto res = mm::motion::analyse({p}, {}, 60.0);
  const auto& found = res.pieces[0].left.peak_times_s[0];
  ASSERT_EQ(found.size(), perf.called_s.size());
  for (std::size_t k = 0; k < found.size(); ++k) EXPECT_NEAR(found[k], perf.called_s[k], 1.0 / 60 + 1e-9);
}

TEST(ReferencePerformer, TakesDifferByJitterAndSkips) {
  PerformerHabits h;
  h.onset_weight = 0.5;
  h.skip_probability = 0.3;
  h.timing_jitter_s = 0.02;
  const auto n = accent_and_leap();
  const ReferencePerformer perf(h);
  std::size_t total = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto p = perf.perform(n, 0, seed, 60.0, -1);
    total += p.left_peaks_s.size();
    for (double t : p.left_peaks_s) {
      double nearest = 1e9;
      for (double c : p.called_s) nearest = std::min(nearest, std::abs(t - c));
      EXPECT_LT(nearest, 0.1);  // 5 sd of the jitter
    }
  }
  // About 70% of 14 calls x 20 takes survive the skips.
  EXPECT_GT(total, 150u);
  EXPECT_LT(total, 240u);
}

TEST(ReferencePerformer, RejectsBadHabits) {
  PerformerHabits h;
  h.skip_probability = 1.0;
  EXPECT_THROW((void)ReferencePerformer(h), mm::core::Error);
  h = {};
  h.arm_length_m = 0.1;
  EXPECT_THROW((void)ReferencePerformer(h), mm::core::Error);
  EXPECT_THROW(ReferencePerformer().perform(accent_and_leap(), 0, 0, 0.0, 10), mm::core::Error);
}

namespace {

TEST(ReferencePerformer, MetricHabitCallsStrongBeats) {
  // Equal notes on every beat of two 4/4 bars (0.5 s a beat): with only the
  // metric habit, the downbeats (strength 1) and third beats (0.5) reach the
  // threshold of 0.5, the other beats (0.25) do not; without a grid, none.
  mm::core::NoteArrays n;
  for (int k = 0; k < 8; ++k) n.push_back(0.5 * k, 0.5 * k + 0.3, 60, 80, 0);
  for (int k = 0; k <= 8; ++k) n.meter.push_back(0.5 * k, k % 4, 4);
  PerformerHabits h;
  h.loudness_accent_weight = h.pitch_leap_weight = 0.0;
  h.metric_weight = 1.0;
  h.peak_threshold = 0.5;
  h.min_interval_s = 0.0;
  const std::vector<double> want{0.0, 1.0, 2.0, 3.0};
  const auto calls = ReferencePerformer(h).calls(n);
  ASSERT_EQ(calls.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_DOUBLE_EQ(calls[k], want[k]) << k;
  n.meter = {};
  EXPECT_TRUE(ReferencePerformer(h).calls(n).empty());
  h.metric_weight = -1.0;
  EXPECT_THROW(ReferencePerformer{h}, mm::core::Error);
}

TEST(ReferencePerformer, PedalHabitCallsTheGroupsAPressFollows) {
  // Equal notes every 0.5 s; presses 0.1 s after the group at 1.0, 0.35 s
  // after the one at 2.0 (too late: the window ends at 0.3), 0.04 s before
  // the one at 3.0 (inside the 0.05 s allowed before) and 0.2 s before 3.5
  // (too early). With only the pedal habit, the groups at 1.0 and 3.0 call.
  mm::core::NoteArrays n;
  for (int k = 0; k < 8; ++k) n.push_back(0.5 * k, 0.5 * k + 0.3, 60, 80, 0);
  for (const double press : {1.1, 2.35, 2.96}) n.pedal.push_back(press, press + 0.2);
  n.pedal.push_back(3.3, 3.4);
  PerformerHabits h;
  h.loudness_accent_weight = h.pitch_leap_weight = 0.0;
  h.pedal_weight = 1.0;
  h.min_interval_s = 0.0;
  EXPECT_EQ(ReferencePerformer(h).calls(n), (std::vector<double>{1.0, 3.0}));
  n.pedal = {};
  EXPECT_TRUE(ReferencePerformer(h).calls(n).empty());
  h.pedal_weight = -1.0;
  EXPECT_THROW(ReferencePerformer{h}, mm::core::Error);
}

}  // namespace
