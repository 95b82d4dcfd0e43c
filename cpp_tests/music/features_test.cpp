// Music features (SPEC 3) against values worked out by hand on tiny made-up
// tracks, plus frame-rate independence and window statistics against a
// direct computation.
#include "midimotion/music/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "midimotion/core/error.h"
#include "music/made_up_tracks.h"
#include "test_util.h"

namespace mm = midimotion;
using mm::core::MusicParams;
using mm::core::NoteArrays;
namespace sp = mm::music::spatial;
namespace tp = mm::music::temporal;

namespace {

NoteArrays notes(std::initializer_list<std::array<double, 4>> list) {
  NoteArrays n;
  for (const auto& x : list) n.push_back(x[0], x[1], static_cast<int>(x[2]), static_cast<int>(x[3]), 0);
  return n;
}

MusicParams decaying() {
  MusicParams p;
  p.sustain = static_cast<int>(mm::core::Sustain::kDecaying);
  return p;
}

// Frame index of time t at fps (t must be on the grid).
Eigen::Index at(double t, double fps) { return static_cast<Eigen::Index>(std::lround(t * fps)); }

// The trill: 20 notes of 0.1 s alternating 60 and 62, starting at 0.
NoteArrays trill() {
  NoteArrays n;
  for (int k = 0; k < 20; ++k) n.push_back(0.1 * k, 0.1 * k + 0.1, 60 + 2 * (k % 2), 100, 0);
  return n;
}

using mm::test::random_track;

}  // namespace

TEST(MusicFeatures, NamesHaveTheSpecCounts) {
  EXPECT_EQ(mm::music::spatial_names().size(), 41u);
  EXPECT_EQ(mm::music::temporal_names().size(), 22u);
  EXPECT_STREQ(mm::music::spatial_names()[sp::kPhraseDuration], "phrase_duration_s");
  EXPECT_STREQ(mm::music::temporal_names()[tp::kUntilLoudnessMax], "until_loudness_max_s");
}

TEST(MusicFeatures, SingleDecayingNote) {
  // Pitch 60, velocity 127, held 1 s .. 3 s; kappa 0.5: L = 0.5^(t - 1).
  const auto n = notes({{1.0, 3.0, 60, 127}});
  const double fps = 10.0;
  const auto f = mm::music::extract_features(n, 0, decaying(), fps, -1);
  EXPECT_EQ(f.frames(), 31);  // ceil(3.0 * 10) + 1
  EXPECT_FALSE(f.sustained);
  for (Eigen::Index i = 0; i < f.frames(); ++i) EXPECT_DOUBLE_EQ(f.contour(i), 60.0);
  EXPECT_NEAR(f.loudness(at(2.0, fps)), 0.5, 1e-12);
  EXPECT_NEAR(f.loudness(at(1.0, fps)), 1.0, 1e-12);
  EXPECT_EQ(f.loudness(at(0.9, fps)), 0.0);
  EXPECT_EQ(f.loudness(at(3.0, fps)), 0.0);  // [onset, offset)
  // Samples across W = [t - 4, t]: at t = 3.0 the sample k = 5 is at 3 - 4*4/9.
  const Eigen::Index i3 = at(3.0, fps);
  const double tk = 3.0 - 4.0 * 4.0 / 9.0;
  EXPECT_NEAR(f.spatial(i3, sp::kLoudness + 5), std::pow(0.5, tk - 1.0), 1e-12);
  EXPECT_EQ(f.spatial(i3, sp::kLoudness + 0), 0.0);
  // Density: onset at 1.0.
  EXPECT_DOUBLE_EQ(f.spatial(at(1.2, fps), sp::kDensity + 2), 2.0);  // W3 = [0.7, 1.2]
  EXPECT_DOUBLE_EQ(f.spatial(at(1.2, fps), sp::kDensity + 1), 0.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(2.0, fps), sp::kDensity + 1), 1.0);  // W2 = [0.5, 1.5)
  EXPECT_DOUBLE_EQ(f.spatial(at(3.0, fps), sp::kDensity + 0), 0.4);  // W1 = [-1, 1.5)
  // Mean and variance of L over W3 = [1.5, 2.0] at t = 2: integrals of 0.5^u.
  const double ln = std::log(0.5);
  const double m = (std::pow(0.5, 1.0) - std::pow(0.5, 0.5)) / ln / 0.5;
  const double e2 = (std::pow(0.25, 1.0) - std::pow(0.25, 0.5)) / std::log(0.25) / 0.5;
  EXPECT_NEAR(f.spatial(at(2.0, fps), sp::kLoudnessMean + 2), m, 1e-6);
  EXPECT_NEAR(f.spatial(at(2.0, fps), sp::kLoudnessVar + 2), e2 - m * m, 1e-6);
  EXPECT_NEAR(f.spatial(at(2.0, fps), sp::kPitchMean + 0), 60.0, 1e-9);
  EXPECT_NEAR(f.spatial(at(2.0, fps), sp::kPitchVar + 0), 0.0, 1e-9);
  // One loudness maximum, at the first 1 kHz sample after the onset; no minimum
  // (the silence after the note reaches the end); no pitch extrema.
  ASSERT_EQ(f.loudness_maxima_s.size(), 1u);
  EXPECT_NEAR(f.loudness_maxima_s[0], 1.0005, 1e-9);
  EXPECT_TRUE(f.loudness_minima_s.empty());
  EXPECT_TRUE(f.pitch_maxima_s.empty());
  EXPECT_TRUE(f.pitch_minima_s.empty());
  EXPECT_EQ(f.spatial(at(1.0, fps), sp::kLoudnessFlag), 1.0);
  EXPECT_EQ(f.spatial(at(1.2, fps), sp::kLoudnessFlag), 0.0);
  EXPECT_EQ(f.spatial(at(2.0, fps), sp::kLoudnessMaxToMin), 8.0);  // no minimum: the cap
  EXPECT_NEAR(f.temporal(at(2.0, fps), tp::kSinceLoudnessMax), 0.9995, 1e-9);
  EXPECT_EQ(f.temporal(at(2.0, fps), tp::kSinceLoudnessMax + 1), 8.0);
  EXPECT_EQ(f.temporal(at(2.0, fps), tp::kUntilLoudnessMax), 8.0);
  EXPECT_NEAR(f.temporal(at(0.5, fps), tp::kUntilLoudnessMax), 0.5005, 1e-9);
  EXPECT_EQ(f.temporal(at(0.5, fps), tp::kSinceLoudnessMax), 8.0);
  // One phrase 1.0 .. 3.0.
  ASSERT_EQ(f.phrases.size(), 1u);
  EXPECT_DOUBLE_EQ(f.phrases[0].first, 1.0);
  EXPECT_DOUBLE_EQ(f.phrases[0].second, 3.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(0.0, fps), sp::kPhraseDuration), 2.0);
  EXPECT_EQ(f.spatial(at(3.0, fps), sp::kPhraseEndFlag), 1.0);
  EXPECT_EQ(f.spatial(at(2.8, fps), sp::kPhraseEndFlag), 0.0);
}

TEST(MusicFeatures, SustainFromProgramAndOption) {
  const auto n = notes({{1.0, 3.0, 60, 127}});
  MusicParams p;  // kAuto
  EXPECT_TRUE(mm::music::program_sustains(19));   // church organ
  EXPECT_TRUE(mm::music::program_sustains(40));   // violin
  EXPECT_FALSE(mm::music::program_sustains(45));  // pizzicato strings
  EXPECT_FALSE(mm::music::program_sustains(0));   // piano
  EXPECT_TRUE(mm::music::program_sustains(90));   // synth pad
  const auto organ = mm::music::extract_features(n, 19, p, 10.0, -1);
  EXPECT_TRUE(organ.sustained);
  EXPECT_DOUBLE_EQ(organ.loudness(25), 1.0);
  const auto piano = mm::music::extract_features(n, 0, p, 10.0, -1);
  EXPECT_NEAR(piano.loudness(25), std::pow(0.5, 1.5), 1e-12);
  p.sustain = static_cast<int>(mm::core::Sustain::kNonDecaying);
  EXPECT_DOUBLE_EQ(mm::music::extract_features(n, 0, p, 10.0, -1).loudness(25), 1.0);
}

TEST(MusicFeatures, ChordTakesHighestPitchAndSumsLoudness) {
  // C major triad at 0.5 s (and its top note rolled 10 ms late in the second).
  MusicParams p;
  p.sustain = static_cast<int>(mm::core::Sustain::kNonDecaying);
  p.contour_smoothing_s = 0.0;
  const auto chord = notes({{0.5, 1.5, 60, 64}, {0.5, 1.5, 64, 64}, {0.5, 1.5, 67, 64}});
  const auto f = mm::music::extract_features(chord, 0, p, 10.0, -1);
  EXPECT_DOUBLE_EQ(f.contour(at(1.0, 10.0)), 67.0);
  EXPECT_DOUBLE_EQ(f.contour(0), 67.0);  // held backwards from the first onset
  EXPECT_NEAR(f.loudness(at(1.0, 10.0)), 3.0 * 64.0 / 127.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.spatial(at(0.7, 10.0), sp::kDensity + 2), 6.0);  // 3 onsets / 0.5 s
  const auto rolled = notes({{0.5, 1.5, 60, 64}, {0.505, 1.5, 64, 64}, {0.51, 1.5, 67, 64}});
  const auto g = mm::music::extract_features(rolled, 0, p, 10.0, -1);
  EXPECT_DOUBLE_EQ(g.contour(at(0.5, 10.0)), 67.0);  // the group steps at its first onset
  EXPECT_EQ(g.phrases.size(), 1u);
}

TEST(MusicFeatures, OnsetGroupsAreTheFirstOnsetOfEachChordOfTheWholeTrack) {
  // A chord rolled within 20 ms is one group; 30 ms later is another. Causal
  // features, computed from the whole file in training, list the same.
  const auto n = notes({{0.5, 1.5, 60, 64}, {0.505, 1.5, 64, 64}, {0.515, 1.5, 67, 64},
                        {0.55, 1.5, 72, 64}, {2.0, 2.5, 62, 64}});
  MusicParams p;
  const std::vector<double> expected = {0.5, 0.55, 2.0};
  EXPECT_EQ(mm::music::extract_features(n, 0, p, 10.0, -1).onset_groups_s, expected);
  p.causal = 1;
  EXPECT_EQ(mm::music::extract_features(n, 0, p, 10.0, -1).onset_groups_s, expected);
  EXPECT_TRUE(mm::music::extract_features(NoteArrays{}, 0, MusicParams{}, 10.0, 5).onset_groups_s.empty());
}

TEST(MusicFeatures, TrillUnsmoothedHasPeaksSmoothedHasNone) {
  MusicParams p;
  p.contour_smoothing_s = 0.0;
  const double fps = 100.0;
  const auto f = mm::music::extract_features(trill(), 0, p, fps, -1);
  // 62-plateaus [0.1k, 0.1k+0.1) for odd k; the last (k = 19) holds to the end.
  ASSERT_EQ(f.pitch_maxima_s.size(), 9u);
  ASSERT_EQ(f.pitch_minima_s.size(), 9u);
  for (int q = 0; q < 9; ++q) {
    EXPECT_NEAR(f.pitch_maxima_s[q], 0.15 + 0.2 * q, 1e-9);
    EXPECT_NEAR(f.pitch_minima_s[q], 0.25 + 0.2 * q, 1e-9);
  }
  const Eigen::Index i = at(1.0, fps);
  EXPECT_NEAR(f.temporal(i, tp::kSincePitchMax + 0), 0.05, 1e-9);
  EXPECT_NEAR(f.temporal(i, tp::kSincePitchMax + 1), 0.25, 1e-9);
  EXPECT_NEAR(f.temporal(i, tp::kSincePitchMax + 4), 0.85, 1e-9);
  EXPECT_EQ(f.temporal(i, tp::kSincePitchMax + 5), 8.0);
  EXPECT_NEAR(f.temporal(i, tp::kUntilPitchMax), 0.15, 1e-9);
  EXPECT_NEAR(f.spatial(i, sp::kPitchMaxToMin), 0.1, 1e-9);
  // W3 = [0.5, 1.0]: 62 on three 0.1 s notes, 60 on two: mean 61.2, variance 0.96.
  EXPECT_NEAR(f.spatial(i, sp::kPitchMean + 2), 61.2, 1e-6);
  EXPECT_NEAR(f.spatial(i, sp::kPitchVar + 2), 0.96, 1e-6);
  // Flags with dt = 0.03: a maximum at 0.55, a minimum at 0.45.
  p.flag_dt_s = 0.03;
  const auto g = mm::music::extract_features(trill(), 0, p, fps, -1);
  EXPECT_EQ(g.spatial(at(0.53, fps), sp::kPitchFlag), 1.0);
  EXPECT_EQ(g.spatial(at(0.47, fps), sp::kPitchFlag), -1.0);
  EXPECT_EQ(g.spatial(at(0.50, fps), sp::kPitchFlag), 0.0);
  // Density at t = 1.05: W3 = [0.55, 1.05] holds 0.6..1.0, W2 = [-0.45, 0.55) 0..0.5,
  // W1 = [-2.95, -0.45) nothing.
  const auto d = mm::music::extract_features(trill(), 0, MusicParams{}, 20.0, -1);
  EXPECT_DOUBLE_EQ(d.spatial(21, sp::kDensity + 2), 10.0);
  EXPECT_DOUBLE_EQ(d.spatial(21, sp::kDensity + 1), 6.0);
  EXPECT_DOUBLE_EQ(d.spatial(21, sp::kDensity + 0), 0.0);
  EXPECT_DOUBLE_EQ(d.spatial(at(2.0, 20.0), sp::kDensity + 0), 2.0);  // [-2, 0.5): 0.0 .. 0.4
  // The default 0.3 s triangular average removes the 2-semitone trill.
  EXPECT_TRUE(d.pitch_maxima_s.empty());
  for (Eigen::Index k = at(0.5, 20.0); k < at(1.5, 20.0); ++k) {
    EXPECT_GT(d.contour(k), 60.5);
    EXPECT_LT(d.contour(k), 61.5);
  }
}

TEST(MusicFeatures, ContourSmoothingByHand) {
  // Steps 60 -> 62 at 0.5 (the next step is 0.5 s later): triangular kernel of
  // half width 0.15 gives the midpoint at the step and 60 + 2 * 0.875 at +0.075.
  const auto n = notes({{0.0, 0.5, 60, 100}, {0.5, 1.0, 62, 100}, {1.0, 1.5, 64, 100}});
  const MusicParams p;
  const auto v = mm::music::pitch_contour_at(n, p, {0.2, 0.5, 0.575, 0.65, 0.8});
  EXPECT_DOUBLE_EQ(v[0], 60.0);
  EXPECT_NEAR(v[1], 61.0, 1e-12);
  EXPECT_NEAR(v[2], 61.75, 1e-12);
  EXPECT_NEAR(v[3], 62.0, 1e-12);
  EXPECT_DOUBLE_EQ(v[4], 62.0);
}

TEST(MusicFeatures, RestAndPhraseGap) {
  // Two phrases: 0..1.9 (four notes), a rest, 4.0..5.4 (three notes).
  const auto n = notes({{0.0, 0.4, 60, 90}, {0.5, 0.9, 62, 90}, {1.0, 1.4, 64, 90}, {1.5, 1.9, 65, 90},
                        {4.0, 4.4, 67, 90}, {4.5, 4.9, 65, 90}, {5.0, 5.4, 64, 90}});
  const double fps = 20.0;
  const auto f = mm::music::extract_features(n, 0, MusicParams{}, fps, 120);
  ASSERT_EQ(f.phrases.size(), 2u);
  EXPECT_DOUBLE_EQ(f.phrases[0].first, 0.0);
  EXPECT_DOUBLE_EQ(f.phrases[0].second, 1.9);
  EXPECT_DOUBLE_EQ(f.phrases[1].first, 4.0);
  EXPECT_DOUBLE_EQ(f.phrases[1].second, 5.4);
  EXPECT_NEAR(f.spatial(at(1.0, fps), sp::kPhraseDuration), 1.9, 1e-12);
  EXPECT_NEAR(f.spatial(at(3.0, fps), sp::kPhraseDuration), 1.9, 1e-12);  // the gap belongs to it
  EXPECT_NEAR(f.spatial(at(4.2, fps), sp::kPhraseDuration), 1.4, 1e-12);
  EXPECT_EQ(f.spatial(at(1.85, fps), sp::kPhraseEndFlag), 1.0);
  EXPECT_EQ(f.spatial(at(2.05, fps), sp::kPhraseEndFlag), 0.0);
  EXPECT_EQ(f.spatial(at(5.45, fps), sp::kPhraseEndFlag), 1.0);
  // The contour holds 65 through the rest; silence there.
  EXPECT_DOUBLE_EQ(f.contour(at(3.0, fps)), 65.0);
  EXPECT_EQ(f.loudness(at(3.0, fps)), 0.0);
  EXPECT_NEAR(f.spatial(at(3.0, fps), sp::kLoudnessMean + 2), 0.0, 1e-12);
  // The smoothed plateau of 67 is [4.15, 4.35]: one maximum at its middle.
  ASSERT_EQ(f.pitch_maxima_s.size(), 1u);
  EXPECT_NEAR(f.pitch_maxima_s[0], 4.25, 1e-3);
}

TEST(MusicFeatures, TempoChangeChangesDensityNotPhrases) {
  // Eight notes 0.25 s apart (120 bpm eighths), then eight 0.5 s apart (60 bpm).
  NoteArrays n;
  for (int k = 0; k < 8; ++k) n.push_back(0.25 * k, 0.25 * k + 0.2, 60 + k, 80, 0);
  for (int k = 0; k < 8; ++k) n.push_back(2.0 + 0.5 * k, 2.0 + 0.5 * k + 0.4, 67 - k, 80, 0);
  const double fps = 10.0;
  const auto f = mm::music::extract_features(n, 0, MusicParams{}, fps, -1);
  EXPECT_DOUBLE_EQ(f.spatial(at(1.1, fps), sp::kDensity + 2), 4.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(1.1, fps), sp::kDensity + 1), 3.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(4.1, fps), sp::kDensity + 2), 2.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(4.1, fps), sp::kDensity + 1), 2.0);
  EXPECT_DOUBLE_EQ(f.spatial(at(4.1, fps), sp::kDensity + 0), 3.6);
  EXPECT_EQ(f.phrases.size(), 1u);  // largest IOI 0.5 < 2 x mean 0.367
  // The melody rises to 67 (held 1.75 .. 2.5) and falls: one pitch maximum.
  ASSERT_EQ(f.pitch_maxima_s.size(), 1u);
  EXPECT_NEAR(f.pitch_maxima_s[0], 2.125, 1e-3);  // the 67 plateau smoothed: [1.9, 2.35]
}

TEST(MusicFeatures, FrameRateIndependent) {
  // Every feature is evaluated at exact times (1 kHz for extrema and window
  // integrals, fixed in time), so 30/60/120 fps agree at shared times up to
  // rounding; 1e-9 would catch any per-frame discretisation (>= 1e-3 here).
  const auto n = random_track(7);
  const auto f30 = mm::music::extract_features(n, 0, MusicParams{}, 30.0, -1);
  const auto f60 = mm::music::extract_features(n, 0, MusicParams{}, 60.0, -1);
  const auto f120 = mm::music::extract_features(n, 0, MusicParams{}, 120.0, -1);
  ASSERT_GT(f30.pitch_maxima_s.size(), 5u);
  ASSERT_GT(f30.loudness_maxima_s.size(), 5u);
  ASSERT_GT(f30.phrases.size(), 1u);
  EXPECT_EQ(f30.pitch_maxima_s, f120.pitch_maxima_s);
  EXPECT_EQ(f30.loudness_maxima_s, f60.loudness_maxima_s);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < f30.frames(); ++i) {
    const auto r30 = f30.spatial.row(i);
    const auto r60 = f60.spatial.row(2 * i);
    const auto r120 = f120.spatial.row(4 * i);
    worst = std::max({worst, (r30 - r60).cwiseAbs().maxCoeff(), (r30 - r120).cwiseAbs().maxCoeff(),
                      (f30.temporal.row(i) - f120.temporal.row(4 * i)).cwiseAbs().maxCoeff()});
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(MusicFeatures, WindowStatisticsEqualDirectComputation) {
  // Direct: for each frame, average p and L at 10 kHz midpoints across each
  // window (O(frames x window), independent of the prefix sums). The 1 kHz
  // prefix sums differ from it by at most a loudness jump x 0.5 ms / window.
  const auto n = random_track(11);
  const double fps = 5.0;
  const MusicParams p;
  const auto f = mm::music::extract_features(n, 0, p, fps, -1);
  const double edges[4] = {p.window_s, p.split2_s, p.split3_s, 0.0};
  double worst_p = 0.0, worst_l = 0.0, worst_pv = 0.0;
  for (Eigen::Index i = 20; i < f.frames(); i += 7) {
    const double t = static_cast<double>(i) / fps;
    for (int w = 0; w < 3; ++w) {
      const double a = t - edges[w], b = t - edges[w + 1];
      const auto count = static_cast<int>(std::lround((b - a) * 10000.0));
      std::vector<double> ts(static_cast<std::size_t>(count));
      for (int k = 0; k < count; ++k) ts[static_cast<std::size_t>(k)] = a + (k + 0.5) / 10000.0;
      const auto pv = mm::music::pitch_contour_at(n, p, ts);
      const auto lv = mm::music::loudness_at(n, 0, p, ts);
      double sp1 = 0, sp2 = 0, sl1 = 0;
      for (int k = 0; k < count; ++k) {
        sp1 += pv[static_cast<std::size_t>(k)];
        sl1 += lv[static_cast<std::size_t>(k)];
      }
      sp1 /= count;
      sl1 /= count;
      for (int k = 0; k < count; ++k) sp2 += std::pow(pv[static_cast<std::size_t>(k)] - sp1, 2);
      sp2 /= count;
      worst_p = std::max(worst_p, std::abs(f.spatial(i, sp::kPitchMean + w) - sp1));
      worst_pv = std::max(worst_pv, std::abs(f.spatial(i, sp::kPitchVar + w) - sp2));
      worst_l = std::max(worst_l, std::abs(f.spatial(i, sp::kLoudnessMean + w) - sl1));
    }
  }
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_LT(worst_pv, 1e-3);
  EXPECT_LT(worst_l, 6e-3);
}

TEST(MusicFeatures, NoNotesAndBadArguments) {
  const auto f = mm::music::extract_features(NoteArrays{}, 0, MusicParams{}, 60.0, 30);
  EXPECT_EQ(f.frames(), 30);
  EXPECT_EQ(f.spatial(10, sp::kDensity), 0.0);
  EXPECT_EQ(f.temporal(10, tp::kSincePitchMax), 8.0);
  EXPECT_FALSE(f.warnings.empty());
  EXPECT_EQ(mm::music::extract_features(NoteArrays{}, 0, MusicParams{}, 60.0, -1).frames(), 0);
  EXPECT_THROW(mm::music::extract_features(NoteArrays{}, 0, MusicParams{}, 0.0, 10), mm::core::Error);
  EXPECT_THROW(mm::music::extract_features(NoteArrays{}, 0, MusicParams{}, 60.0, -2), mm::core::Error);
  MusicParams bad;
  bad.kappa = 2.0;
  EXPECT_THROW(mm::music::extract_features(NoteArrays{}, 0, bad, 60.0, 10), mm::core::Error);
  NoteArrays backwards;
  backwards.push_back(2.0, 1.0, 60, 100, 0);
  try {
    mm::music::extract_features(backwards, 0, MusicParams{}, 60.0, 10);
    FAIL() << "a note ending before it starts was accepted";
  } catch (const mm::core::Error& e) {
    EXPECT_EQ(e.where().field, "notes[0]");
  }
}

TEST(MusicFeatures, NoteCuesDescribeTheNearestOnsetGroupByHand) {
  // Groups at 0 (C4 v64), 0.5 (E4 v64 + C4 v64: a chord), 1.0 (G4 v127),
  // 3.0 (D4 v32): a gap of 2 s after 1.0.
  const NoteArrays n = notes({{0.0, 0.4, 60, 64}, {0.5, 0.9, 64, 64}, {0.5, 0.9, 60, 64},
                              {1.0, 1.4, 67, 127}, {3.0, 3.4, 62, 32}});
  MusicParams p = decaying();
  const auto thesis = mm::music::extract_features(n, 0, p, 100.0, 400);
  p.note_cues = 1;
  const auto f = mm::music::extract_features(n, 0, p, 100.0, 400);
  const int w = mm::core::kNoteCueInputs;
  ASSERT_EQ(f.spatial.cols(), 41 + w);
  ASSERT_EQ(f.temporal.cols(), 22 + w);
  // The thesis's columns are untouched; the same cues follow both.
  EXPECT_EQ(f.spatial.leftCols(41), thesis.spatial);
  EXPECT_EQ(f.temporal.leftCols(22), thesis.temporal);
  EXPECT_EQ(f.spatial.rightCols(w), f.temporal.rightCols(w));
  namespace cu = mm::music::cues;
  auto cue = [&](double t, int c) { return f.spatial(at(t, 100.0), 41 + c); };
  const double v = 64.0 / 127.0;
  // At 1.05 s the nearest group is G4 at 1.0.
  EXPECT_NEAR(cue(1.05, cu::kOffset), 0.05, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kProximity), 1.0 - 0.05 / 0.25, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kLoudnessRise), 1.0 - 2 * v, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kLoudnessContext), 1.0 - (v + 2 * v) / 2, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kLoudnessOverNext), 1.0 - 32.0 / 127.0, 1e-12);
  EXPECT_EQ(cue(1.05, cu::kIntervalFromPrev), 3.0);   // E4 -> G4
  EXPECT_EQ(cue(1.05, cu::kIntervalToNext), -5.0);    // G4 -> D4
  EXPECT_NEAR(cue(1.05, cu::kIoiBefore), 0.5, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kGapAfter), 2.0, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kGapRatio), std::log2(2.0 / 0.5), 1e-12);
  EXPECT_EQ(cue(1.05, cu::kChordSize), 1.0);
  EXPECT_NEAR(cue(1.05, cu::kRegister), (67.0 - (60 + 64 + 67 + 62) / 4.0) / 12.0, 1e-12);
  EXPECT_NEAR(cue(1.05, cu::kDensity), 3.0 / 2.0, 1e-12);  // groups at 0, 0.5, 1.0 within +-1 s
  // At 0.45 s the chord at 0.5 is nearer; at 2.9 s the last group, with the
  // caps of a missing next group.
  EXPECT_NEAR(cue(0.45, cu::kOffset), -0.05, 1e-12);
  EXPECT_EQ(cue(0.45, cu::kChordSize), 2.0);
  EXPECT_EQ(cue(0.45, cu::kIntervalFromPrev), 4.0);
  EXPECT_NEAR(cue(2.9, cu::kProximity), 1.0 - 0.1 / 0.25, 1e-12);
  EXPECT_EQ(cue(2.9, cu::kGapAfter), cu::kIoiCap_s);
  EXPECT_EQ(cue(2.9, cu::kIntervalToNext), 0.0);
  EXPECT_EQ(cue(2.0, cu::kOffset), 0.5);  // 1 s from both: the earlier group, the offset clamped
}

TEST(MusicFeatures, PieceNormaliseStandardisesTheThesisColumnsOnly) {
  const NoteArrays n = random_track(5);
  MusicParams p;
  p.piece_normalise = 1;
  p.note_cues = 1;
  const auto f = mm::music::extract_features(n, 0, p, 30.0, -1);
  p.piece_normalise = 0;
  const auto raw = mm::music::extract_features(n, 0, p, 30.0, -1);
  for (int c = 0; c < 41; ++c) {
    const auto col = f.spatial.col(c);
    EXPECT_NEAR(col.mean(), 0.0, 1e-9) << c;
    const double sd = std::sqrt(col.array().square().mean());
    EXPECT_TRUE(std::abs(sd - 1.0) < 1e-9 || sd == 0.0) << c;
  }
  EXPECT_EQ(f.spatial.rightCols(mm::core::kNoteCueInputs), raw.spatial.rightCols(mm::core::kNoteCueInputs));
  EXPECT_EQ(f.contour, raw.contour);  // the displayed curves keep their units
}

namespace {

TEST(MusicFeatures, MetricCuesPlaceTheNearestGroupOnTheBeatGrid) {
  // 4/4 at 0.5-s beats; groups on the downbeat (0), on beat 2 (0.5), on
  // the half beat after it (0.75) and on beat 3 (1.0).
  NoteArrays n = notes({{0.0, 0.2, 60, 80}, {0.5, 0.7, 62, 80}, {0.75, 0.9, 64, 80}, {1.0, 1.2, 65, 80}});
  for (int k = 0; k <= 8; ++k) n.meter.push_back(0.5 * k, k % 4, 4);
  MusicParams p;
  const auto thesis = mm::music::extract_features(n, 0, p, 100.0, 150);
  p.metric_cues = 1;
  const auto f = mm::music::extract_features(n, 0, p, 100.0, 150);
  const int w = mm::core::kMetricCueInputs;
  ASSERT_EQ(f.spatial.cols(), 41 + w);
  ASSERT_EQ(f.temporal.cols(), 22 + w);
  EXPECT_EQ(f.spatial.leftCols(41), thesis.spatial);
  EXPECT_EQ(f.spatial.rightCols(w), f.temporal.rightCols(w));
  namespace me = mm::music::metric;
  auto cue = [&](double t, int c) { return f.spatial(at(t, 100.0), 41 + c); };
  EXPECT_EQ(cue(0.05, me::kStrength), 1.0);
  EXPECT_NEAR(cue(0.05, me::kBarCos), 1.0, 1e-12);
  EXPECT_NEAR(cue(0.05, me::kBarSin), 0.0, 1e-12);
  EXPECT_EQ(cue(0.45, me::kStrength), 0.25);                   // nearest: beat 2 at 0.5
  EXPECT_NEAR(cue(0.45, me::kBarCos), std::cos(M_PI / 2), 1e-12);  // a quarter of the bar
  EXPECT_NEAR(cue(0.45, me::kBarSin), 1.0, 1e-12);
  EXPECT_EQ(cue(0.76, me::kStrength), 0.125);                  // the half beat
  EXPECT_NEAR(cue(0.76, me::kBeatPhase), -0.5, 1e-12);
  EXPECT_EQ(cue(1.4, me::kStrength), 0.5);                     // beat 3
  EXPECT_NEAR(cue(1.4, me::kBarCos), -1.0, 1e-12);
  // With the note cues too, the metric columns come last; without a metre
  // they are all 0.
  p.note_cues = 1;
  const auto both = mm::music::extract_features(n, 0, p, 100.0, 150);
  ASSERT_EQ(both.spatial.cols(), 41 + mm::core::kNoteCueInputs + w);
  EXPECT_EQ(both.spatial.rightCols(w), f.spatial.rightCols(w));
  n.meter = {};
  const auto none = mm::music::extract_features(n, 0, p, 100.0, 150);
  EXPECT_TRUE((none.spatial.rightCols(w).array() == 0.0).all());
  EXPECT_EQ(none.spatial.leftCols(41 + mm::core::kNoteCueInputs),
            both.spatial.leftCols(41 + mm::core::kNoteCueInputs));
}

TEST(MusicFeatures, InconsistentMeterIsRefusedNamingTheBeat) {
  NoteArrays n = notes({{0.0, 0.2, 60, 80}});
  n.meter.push_back(0.0, 0, 4);
  n.meter.push_back(0.0, 1, 4);
  MusicParams p;
  p.metric_cues = 1;
  try {
    mm::music::extract_features(n, 0, p, 100.0, 10);
    FAIL() << "a meter with a repeated beat was accepted";
  } catch (const mm::core::Error& e) {
    EXPECT_EQ(e.where().field, "notes.meter[1]");
  }
}

TEST(MusicFeatures, PedalCuesDescribeThePedalAroundTheNearestGroup) {
  // Groups at 0, 0.5, 1.0 and 2.0 s; the pedal held on [0.1, 0.9) and
  // [1.05, 3): pressed 0.1 s after the first group and 0.05 s after the third.
  NoteArrays n = notes({{0.0, 0.2, 60, 80}, {0.5, 0.7, 62, 80}, {1.0, 1.2, 64, 80}, {2.0, 2.2, 65, 80}});
  n.pedal.push_back(0.1, 0.9);
  n.pedal.push_back(1.05, 3.0);
  MusicParams p;
  p.note_cues = p.metric_cues = 1;
  const auto without = mm::music::extract_features(n, 0, p, 100.0, 250);
  p.pedal_cues = 1;
  const auto f = mm::music::extract_features(n, 0, p, 100.0, 250);
  const int w = mm::core::kPedalCueInputs, before = 22 + mm::core::kNoteCueInputs + mm::core::kMetricCueInputs;
  EXPECT_EQ(f.spatial, without.spatial);  // the temporal inputs only
  ASSERT_EQ(f.temporal.cols(), before + w);
  EXPECT_EQ(f.temporal.leftCols(before), without.temporal);  // appended last, nothing else moves
  namespace pe = mm::music::pedal;
  auto cue = [&](double t, int c) { return f.temporal(at(t, 100.0), before + c); };
  // Worked out by hand: (held at the group's onset, nearest press - onset).
  EXPECT_EQ(cue(0.1, pe::kHeld), 0.0);  // group 0 at 0.0: pressed only after it
  EXPECT_NEAR(cue(0.1, pe::kPressOffset), 0.1, 1e-12);
  EXPECT_EQ(cue(0.6, pe::kHeld), 1.0);  // group 0.5: held; the nearest press 0.1 (-0.4)
  EXPECT_NEAR(cue(0.6, pe::kPressOffset), -0.4, 1e-12);
  EXPECT_EQ(cue(0.9, pe::kHeld), 0.0);  // group 1.0: released at 0.9, pressed at 1.05
  EXPECT_NEAR(cue(0.9, pe::kPressOffset), 0.05, 1e-12);
  EXPECT_EQ(cue(2.4, pe::kHeld), 1.0);  // group 2.0: press 0.95 s before, clamped
  EXPECT_EQ(cue(2.4, pe::kPressOffset), -pe::kPressCap_s);
  // No pedal known: not held, no press (the cap) on every frame.
  n.pedal = {};
  const auto none = mm::music::extract_features(n, 0, p, 100.0, 250);
  EXPECT_TRUE((none.temporal.col(before + pe::kHeld).array() == 0.0).all());
  EXPECT_TRUE((none.temporal.col(before + pe::kPressOffset).array() == pe::kPressCap_s).all());
  // A track without notes gets the same.
  const auto silent = mm::music::extract_features(NoteArrays{}, 0, p, 100.0, 20);
  ASSERT_EQ(silent.temporal.cols(), before + w);
  EXPECT_TRUE((silent.temporal.col(before + pe::kHeld).array() == 0.0).all());
  EXPECT_TRUE((silent.temporal.col(before + pe::kPressOffset).array() == pe::kPressCap_s).all());
}

TEST(MusicFeatures, PedalCuesAreRefusedForCausalInputsAndABrokenPedalIsNamed) {
  MusicParams p;
  p.pedal_cues = p.causal = 1;
  EXPECT_EQ(mm::testing::thrown_error([&] { p.validate(); }).where().field, "MusicParams.pedal_cues");
  NoteArrays n = notes({{0.0, 0.2, 60, 80}});
  n.pedal.push_back(0.5, 0.4);
  p.causal = 0;
  EXPECT_EQ(mm::testing::thrown_error([&] { mm::music::extract_features(n, 0, p, 100.0, 10); }).where().field,
            "notes.pedal[0]");
}

}  // namespace

TEST(Features, TimesAreFrameIndexOverFps) {
  mm::music::Features f;
  f.fps = 30.0;
  f.spatial = mm::core::RowMatrix::Zero(4, 41);
  const auto t = f.times();
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[3], 0.1);
}
