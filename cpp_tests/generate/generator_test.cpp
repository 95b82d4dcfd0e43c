// Generation of one hand (SPEC 5 steps 1-8) on synthetic predicted curves.
#include "midimotion/generate/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"
#include "midimotion/core/rng.h"

namespace mg = midimotion::generate;
namespace core = midimotion::core;

namespace {

// Gaussian humps of peak(t) (width 0.05 s) at random spacing 0.6..2.2 s
// with heights 0.3..0.9; constant spatial predictions.
struct Synthetic {
  mg::HandGenerationJob job;
  double expected_peaks = 0.0;  // sum of the hump heights
  int humps = 0;
};

Synthetic make_synthetic(double duration_s = 120.0) {
  Synthetic s;
  const double fps = 60.0;
  const auto n = static_cast<Eigen::Index>(duration_s * fps);
  auto& c = s.job.curves;
  c.fps = fps;
  c.peak = core::Vector::Zero(n);
  c.mu_m = core::Vector::Constant(n, 0.2);
  c.sigma_m = core::Vector::Constant(n, 0.03);
  c.mu_v = core::Vector::Constant(n, 0.0025);  // sqrt = 0.05 m, A = 0.1 m
  c.sigma_v = core::Vector::Constant(n, 0.0005);
  core::Rng rng(99);
  for (double t = 1.0; t < duration_s - 1.0; t += rng.uniform(0.6, 2.2)) {
    const double tc = std::round(t * fps) / fps;
    const double h = rng.uniform(0.3, 0.9);
    s.expected_peaks += h;
    ++s.humps;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x = (static_cast<double>(i) / fps - tc) / 0.05;
      if (std::abs(x) < 6) c.peak[i] = std::max(c.peak[i], h * std::exp(-0.5 * x * x));
    }
  }
  s.job.limits.v_max = 1.0;
  s.job.limits.a_max = 20.0;  // T_seg(0.1 m) = max(0.178, 0.245) = 0.245 s
  s.job.limits.arm_length = 0.6;
  s.job.limits.centre = core::Vec3(0.15, -0.3, 0.25);
  s.job.params.fps = 60.0;
  return s;
}

double mean_peaks(mg::HandGenerationJob job, int speed, int seeds) {
  job.params.speed = speed;
  double sum = 0.0;
  for (int k = 0; k < seeds; ++k) {
    job.params.seed = 1000 + static_cast<std::uint64_t>(k);
    sum += mg::generate_hand(job).report.peaks;
  }
  return sum / seeds;
}

}  // namespace

TEST(Generator, SegmentDurationUsesTheQuarticFactors) {
  EXPECT_NEAR(mg::min_segment_duration(0.1, 1.0, 1000.0, 1.0), 16.0 / 9.0 * 0.1, 1e-15);
  EXPECT_NEAR(mg::min_segment_duration(0.1, 1000.0, 20.0, 1.0), std::sqrt(12.0 * 0.1 / 20.0), 1e-15);
  EXPECT_NEAR(mg::min_segment_duration(0.1, 1000.0, 20.0, 2.5), 2.5 * std::sqrt(0.06), 1e-15);
}

TEST(Generator, FastPeakRateMatchesThePrediction) {
  const Synthetic s = make_synthetic();
  const auto one = mg::generate_hand(s.job);
  EXPECT_EQ(one.report.humps, s.humps);
  const double fast = mean_peaks(s.job, 0, 200);
  // The count per seed has sd ~ 4 (sum of Bernoulli variances), so the mean
  // over 200 seeds is within ~0.3 of sum(h); trimming at fast never bites here.
  EXPECT_NEAR(fast, s.expected_peaks, 1.5) << "expected " << s.expected_peaks;
}

TEST(Generator, EachSlowerSettingHasFewerPeaks) {
  const Synthetic s = make_synthetic();
  double previous = 1e9;
  for (int speed = 0; speed <= 3; ++speed) {
    const double m = mean_peaks(s.job, speed, 40);
    EXPECT_LT(m, previous) << "speed " << speed;
    previous = m;
  }
}

TEST(Generator, KeptPeaksRespectTheLimits) {
  Synthetic s = make_synthetic();
  // Also with varying amplitude: mu_v grows along the piece.
  for (Eigen::Index i = 0; i < s.job.curves.size(); ++i)
    s.job.curves.mu_v[i] = 0.0005 + 0.01 * static_cast<double>(i) / s.job.curves.size();
  for (int speed = 0; speed <= 3; ++speed) {
    s.job.params.speed = speed;
    const double f = core::speed_factor(static_cast<core::Speed>(speed));
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      s.job.params.seed = seed;
      const auto m = mg::generate_hand(s.job);
      EXPECT_EQ(m.report.candidates, m.report.peaks + m.report.trimmed);
      for (std::size_t q = 1; q < m.peak_times_s.size(); ++q) {
        const double t0 = m.peak_times_s[q - 1], t1 = m.peak_times_s[q];
        ASSERT_GT(t1, t0);
        const double v = std::max(s.job.curves.mu_v[static_cast<Eigen::Index>(t0 * 60)],
                                  s.job.curves.mu_v[static_cast<Eigen::Index>(t1 * 60)]);
        // Two segments of rise A = 2 sqrt(mu_v), each within v_max and a_max.
        const double seg = std::max(16.0 / 9.0 * 2 * std::sqrt(v) / 1.0, std::sqrt(12.0 * 2 * std::sqrt(v) / 20.0));
        EXPECT_GE(t1 - t0, 2.0 * seg * f * (1 - 1e-3)) << "speed " << speed << " seed " << seed;
      }
    }
  }
}

TEST(Generator, SameSeedSameMotionAndHandsAreIndependent) {
  Synthetic s = make_synthetic(30.0);
  s.job.params.seed = 3;
  const auto a = mg::generate_hand(s.job);
  const auto b = mg::generate_hand(s.job);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.peak_times_s, b.peak_times_s);
  s.job.params.seed = 4;
  const auto c = mg::generate_hand(s.job);
  EXPECT_NE(a.positions, c.positions);
  s.job.params.seed = 3;
  s.job.hand = 1;
  const auto d = mg::generate_hand(s.job);
  EXPECT_NE(a.positions, d.positions);
}

TEST(Generator, ControlPointsFollowTheSpatialRules) {
  Synthetic s = make_synthetic(60.0);
  s.job.curves.sigma_m.setZero();
  s.job.curves.sigma_v.setZero();  // m = 0.2, sqrt(v) = 0.05 exactly
  s.job.params.seed = 11;
  const auto m = mg::generate_hand(s.job);
  const core::Vec3 centre = s.job.limits.centre;
  ASSERT_GE(m.peak_times_s.size(), 5u);
  // Rest, then peak, minimum, peak, ..., peak, rest.
  ASSERT_EQ(m.control_times_s.size(), 2 * m.peak_times_s.size() + 1);
  for (Eigen::Index i = 0; i < m.control_points.rows(); ++i) {
    const core::Vec3 off = m.control_points.row(i).transpose() - centre;
    EXPECT_NEAR(off.z(), 0.0, 1e-15);  // frontal plane
    const double dist = off.norm();
    if (i == 0 || i + 1 == m.control_points.rows()) EXPECT_NEAR(dist, 0.0, 1e-15);
    else if (i % 2 == 1) EXPECT_NEAR(dist, 0.25, 1e-12);  // peak: m + sqrt(v)
    else EXPECT_NEAR(dist, 0.15, 1e-12);                  // minimum: m - sqrt(v) (rule 1)
  }
  EXPECT_EQ(m.report.minima_first, static_cast<int>(m.peak_times_s.size()) - 1);
  // Minima lie at the midpoint times.
  for (std::size_t q = 0; q + 1 < m.peak_times_s.size(); ++q)
    EXPECT_NEAR(m.control_times_s[2 * q + 2], 0.5 * (m.peak_times_s[q] + m.peak_times_s[q + 1]), 1e-12);
  // The motion passes through every control point at its time (frame grid aside).
  for (std::size_t j = 0; j < m.control_times_s.size(); ++j) {
    const double t = m.control_times_s[j];
    if (t < 0) continue;
    const auto f = static_cast<Eigen::Index>(std::llround(t * 60.0));
    if (f >= m.positions.rows()) continue;
    EXPECT_LT((m.positions.row(f) - m.control_points.row(static_cast<Eigen::Index>(j))).norm(), 0.02);
  }
}

TEST(Generator, AxesAreHeldPerPhrase) {
  Synthetic s = make_synthetic(60.0);
  s.job.params.primary_axes = 64;  // so a new choice is almost always a new axis
  s.job.params.axis_sigma_max_deg = 1e-6;
  s.job.curves.sigma_m.setZero();
  s.job.curves.sigma_v.setZero();
  s.job.phrases = {{0.0, 20.0}, {20.0, 41.0}, {41.0, 60.0}};
  const auto m = mg::generate_hand(s.job);
  EXPECT_EQ(m.report.axis_changes, 3);
  // Peak directions are constant within each phrase.
  auto angle_of = [&](std::size_t q) {
    const core::Vec3 off = m.control_points.row(static_cast<Eigen::Index>(2 * q + 1)).transpose() - s.job.limits.centre;
    return std::atan2(off.x(), off.y());
  };
  for (std::size_t q = 1; q < m.peak_times_s.size(); ++q) {
    const bool same_phrase = (m.peak_times_s[q] < 20) == (m.peak_times_s[q - 1] < 20) &&
                             (m.peak_times_s[q] < 41) == (m.peak_times_s[q - 1] < 41);
    if (same_phrase) {
      EXPECT_NEAR(angle_of(q), angle_of(q - 1), 1e-6);
    }
  }
  // Without phrases the axis is held for axis_hold_s.
  s.job.phrases.clear();
  s.job.params.axis_hold_s = 10.0;
  const auto h = mg::generate_hand(s.job);
  std::set<long> epochs;
  for (double t : h.peak_times_s) epochs.insert(static_cast<long>(std::floor(t / 10.0)));
  EXPECT_EQ(h.report.axis_changes, static_cast<int>(epochs.size()));
  EXPECT_GE(epochs.size(), 5u);
}

TEST(Generator, RetargetScalesAboutTheShoulders) {
  Synthetic s = make_synthetic(20.0);
  const auto base = mg::generate_hand(s.job);
  s.job.retarget.rig_arm_length = 0.9;  // k = 1.5
  s.job.retarget.performer_shoulder = core::Vec3(0.18, 0, 0);
  s.job.retarget.rig_shoulder = core::Vec3(0.25, 0.01, 0);
  const auto r = mg::generate_hand(s.job);
  ASSERT_EQ(base.positions.rows(), r.positions.rows());
  for (Eigen::Index i = 0; i < r.positions.rows(); i += 7) {
    const core::Vec3 expect = s.job.retarget.rig_shoulder +
                              1.5 * (base.positions.row(i).transpose() - s.job.retarget.performer_shoulder);
    EXPECT_LT((r.positions.row(i).transpose() - expect).norm(), 1e-12);
  }
  EXPECT_EQ(base.report.clamps, r.report.clamps);
}

TEST(Generator, OutputCoversTheCurvesAtTheOutputRate) {
  Synthetic s = make_synthetic(10.0);
  s.job.params.fps = 24.0;
  const auto m = mg::generate_hand(s.job);
  EXPECT_EQ(m.positions.rows(), 240);
  s.job.frames = 100;
  EXPECT_EQ(mg::generate_hand(s.job).positions.rows(), 100);
}

TEST(Generator, FlatPredictionRestsAtTheCentre) {
  Synthetic s = make_synthetic(10.0);
  s.job.curves.peak.setZero();
  const auto m = mg::generate_hand(s.job);
  EXPECT_EQ(m.report.peaks, 0);
  for (Eigen::Index i = 0; i < m.positions.rows(); ++i)
    EXPECT_EQ(m.positions.row(i), s.job.limits.centre.transpose());
}

TEST(Generator, RateSamplingFollowsTheMassOfEachHump) {
  // Plateaus of height 1 that are 2 dt wide (one target peak each) or 4 dt
  // plus a frame wide (two peaks next to each other), and a low hump of half
  // a peak's mass; the rate rule gives 1, 2 and on average 0.5 candidates.
  const double fps = 60.0;
  const Eigen::Index n = 60 * 60;
  mg::HandGenerationJob job = make_synthetic(60.0).job;
  auto& c = job.curves;
  c.peak.setZero(n);
  for (auto* v : {&c.mu_m, &c.sigma_m, &c.mu_v, &c.sigma_v}) v->conservativeResize(n);
  c.mu_m.setConstant(0.2);
  c.sigma_m.setConstant(0.02);
  c.mu_v.setConstant(0.0004);
  c.sigma_v.setZero();
  std::vector<double> single, dbl, low;
  for (double t = 2.0; t < 56.0; t += 6.0) {
    const auto i = static_cast<Eigen::Index>(std::lround(t * fps));
    c.peak.segment(i - 6, 13).setConstant(1.0);        // 13 frames = one peak (2 dt fps + 1)
    c.peak.segment(i + 114, 26).setConstant(1.0);      // two peaks' mass, 2 s later
    c.peak.segment(i + 234, 13).setConstant(0.5);      // half a peak, 4 s later
    single.push_back(t);
    dbl.push_back(t + 126.5 / fps);
    low.push_back(t + 4.0);
  }
  job.params.peak_sampling = 1;
  job.params.speed = 0;
  job.limits.v_max = job.limits.a_max = 1e6;  // no trimming
  double lows = 0.0;
  const int seeds = 200;
  for (int k = 0; k < seeds; ++k) {
    job.params.seed = 500 + static_cast<std::uint64_t>(k);
    const auto out = mg::generate_hand(job);
    int near_single = 0, near_double = 0, near_low = 0;
    for (double t : out.peak_times_s) {
      for (double s : single) near_single += std::abs(t - s) <= 1.0 / fps;
      for (double d : dbl) near_double += std::abs(t - d) <= 0.25;
      for (double l : low) near_low += std::abs(t - l) <= 1.0 / fps;
    }
    ASSERT_EQ(near_single, static_cast<int>(single.size())) << "seed " << job.params.seed;
    ASSERT_EQ(near_double, 2 * static_cast<int>(dbl.size())) << "seed " << job.params.seed;
    lows += near_low;
  }
  EXPECT_NEAR(lows / seeds / static_cast<double>(low.size()), 0.5, 0.05);
  // The thesis's rule on the same curve: one candidate per hump, none double.
  job.params.peak_sampling = 0;
  EXPECT_LE(mg::generate_hand(job).report.candidates, static_cast<int>(3 * single.size()));
}

TEST(Generator, RateSamplingGivesOneCandidatePerTargetPeakAsTheAnalysisMarksIt) {
  // Target peaks as the motion analysis writes them (peak(t) = 1 on the
  // frames within +-dt of a peak on a frame: 13 at 0.1 s and 60 fps) give
  // one candidate each, whatever the seed: each carries one peak's mass.
  const double fps = 60.0, dt = 0.1;
  EXPECT_EQ(mg::target_peak_half_width(dt, fps), 6);
  EXPECT_DOUBLE_EQ(mg::target_peak_mass(dt, fps), 13.0);
  EXPECT_DOUBLE_EQ(mg::target_peak_mass(0.001, fps), 1.0);  // at least the peak's own frame
  EXPECT_DOUBLE_EQ(mg::target_peak_mass(0.1, 25.0), 5.0);   // +-2.5 frames: 2 on each side
  mg::HandGenerationJob job = make_synthetic(60.0).job;
  auto& c = job.curves;
  c.peak.setZero();
  std::vector<double> peaks;
  for (Eigen::Index f = 61; f < 58 * 60; f += 78) peaks.push_back(static_cast<double>(f) / fps);
  for (Eigen::Index i = 0; i < c.peak.size(); ++i)
    for (double t : peaks)
      if (std::abs(static_cast<double>(i) / fps - t) <= dt + 1e-9) c.peak[i] = 1.0;
  job.peak_dt_s = dt;
  job.params.peak_sampling = 1;
  job.limits.v_max = job.limits.a_max = 1e6;  // no trimming
  for (int k = 0; k < 50; ++k) {
    job.params.seed = 700 + static_cast<std::uint64_t>(k);
    const auto out = mg::generate_hand(job);
    ASSERT_EQ(out.report.candidates, static_cast<int>(peaks.size())) << "seed " << job.params.seed;
    for (std::size_t q = 0; q < peaks.size(); ++q)
      EXPECT_NEAR(out.peak_times_s[q], peaks[q], 0.5 / fps) << "seed " << job.params.seed;
  }
}

TEST(Generator, MeanAmplitudesPutEveryPeakAtTheMeanDistance) {
  Synthetic s = make_synthetic(30.0);
  s.job.params.amplitude_sampling = 1;
  s.job.curves.sigma_m.setConstant(0.2);  // large sigmas: ignored in this mode
  s.job.curves.sigma_v.setConstant(0.01);
  const auto out = mg::generate_hand(s.job);
  ASSERT_GT(out.peak_times_s.size(), 3u);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < out.control_times_s.size(); ++i) {
    for (double t : out.peak_times_s) {
      if (out.control_times_s[i] != t) continue;
      const core::Vec3 d = out.control_points.row(static_cast<Eigen::Index>(i)).transpose() - s.job.limits.centre;
      EXPECT_NEAR(d.norm(), 0.2 + 0.05, 1e-12);  // mu_m + sqrt(mu_v)
      ++checked;
    }
  }
  EXPECT_EQ(checked, out.peak_times_s.size());
  EXPECT_EQ(out.report.resampled, 0);
}

TEST(Generator, PeakPowerMovesCandidatesToTheConfidentHumpKeepingTheRate) {
  // Two humps of one peak's mass each: one tall and narrow (1.0 over 13
  // frames), one low and wide (0.25 over 52 frames). At power 1 both get one
  // candidate; at power 2 mass moves to the tall one (rescaled to the same
  // total, then clamped at 1): it keeps its one, the low one gets 0.4 on
  // average.
  mg::HandGenerationJob job = make_synthetic(20.0).job;
  job.curves.peak.setZero();
  job.curves.peak.segment(294, 13).setConstant(1.0);   // around 5 s
  job.curves.peak.segment(874, 52).setConstant(0.25);  // around 15 s
  job.params.peak_sampling = 1;
  job.limits.v_max = job.limits.a_max = 1e6;
  auto count = [&](double power) {
    job.params.peak_power = power;
    double tall = 0, low = 0;
    for (int k = 0; k < 100; ++k) {
      job.params.seed = 40 + static_cast<std::uint64_t>(k);
      for (double t : mg::generate_hand(job).peak_times_s) (t < 10.0 ? tall : low) += 0.01;
    }
    return std::make_pair(tall, low);
  };
  const auto [tall1, low1] = count(1.0);
  EXPECT_NEAR(tall1, 1.0, 1e-9);
  EXPECT_NEAR(low1, 1.0, 1e-9);
  // Power 2: masses 13 and 52/16 = 3.25, scaled by 26 / 16.25 = 1.6 and clamped
  // at 1: the tall hump keeps 13 (e = 1), the low one 5.2 (e = 0.4).
  const auto [tall2, low2] = count(2.0);
  EXPECT_NEAR(tall2, 1.0, 1e-9);
  EXPECT_NEAR(low2, 0.4, 0.12);
}

TEST(Generator, PeakThresholdRampsTheCurveBeforeTheRateRule) {
  // Plateaus of one target peak's mass (13 frames) at heights 0.15, 0.3,
  // 0.35 and 0.5. Threshold 0.3 (ramp 0.2 .. 0.4, power 1): the first never
  // gives a candidate, the second on average half the time, the third three
  // times in four, the last always; with no threshold each on average its
  // height. At power 2 the ramp comes first: the 0.5 plateaus keep theirs.
  mg::HandGenerationJob job = make_synthetic(60.0).job;
  auto& c = job.curves;
  c.peak.setZero();
  const double heights[4] = {0.15, 0.3, 0.35, 0.5};
  std::vector<double> at[4];
  for (double t = 2.0; t < 57.0; t += 2.0) {  // 28 plateaus, 7 of each height
    const int k = static_cast<int>(at[0].size() + at[1].size() + at[2].size() + at[3].size()) % 4;
    c.peak.segment(static_cast<Eigen::Index>(std::lround(t * 60.0)) - 6, 13).setConstant(heights[k]);
    at[k].push_back(t);
  }
  job.params.peak_sampling = 1;
  job.params.peak_power = 1.0;
  job.limits.v_max = job.limits.a_max = 1e6;  // no trimming
  auto mean_counts = [&](double threshold, double power) {
    job.params.peak_threshold = threshold;
    job.params.peak_power = power;
    std::array<double, 4> n{0, 0, 0, 0};
    const int seeds = 200;
    for (int s = 0; s < seeds; ++s) {
      job.params.seed = 900 + static_cast<std::uint64_t>(s);
      for (double t : mg::generate_hand(job).peak_times_s)
        for (int k = 0; k < 4; ++k)
          for (double x : at[k]) n[static_cast<std::size_t>(k)] += std::abs(t - x) <= 1.0 / 60.0;
    }
    for (int k = 0; k < 4; ++k) n[static_cast<std::size_t>(k)] /= seeds * static_cast<double>(at[k].size());
    return n;
  };
  const auto ramped = mean_counts(0.3, 1.0);
  EXPECT_EQ(ramped[0], 0.0);
  EXPECT_NEAR(ramped[1], 0.5, 0.05);
  EXPECT_NEAR(ramped[2], 0.75, 0.05);
  EXPECT_EQ(ramped[3], 1.0);
  for (double none : {0.0, -1.0}) {  // 0 none, -1 unresolved: none
    const auto plain = mean_counts(none, 1.0);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(plain[static_cast<std::size_t>(k)], heights[k], 0.05) << none;
  }
  // Power 2 after the ramp: squares 0, 0.25, 0.5625, 1 rescaled to the ramped
  // mass (2.25 / 1.8125) and clamped: 0, 0.31, 0.70, 1.
  const auto sharpened = mean_counts(0.3, 2.0);
  EXPECT_EQ(sharpened[0], 0.0);
  EXPECT_NEAR(sharpened[1], 0.25 * 2.25 / 1.8125, 0.05);
  EXPECT_NEAR(sharpened[2], 0.5625 * 2.25 / 1.8125, 0.05);
  EXPECT_EQ(sharpened[3], 1.0);
}

TEST(Generator, ValidateNamesTheField) {
  Synthetic s = make_synthetic(5.0);
  auto expect_field = [](mg::HandGenerationJob j, const std::string& field) {
    try {
      mg::generate_hand(j);
      ADD_FAILURE() << "no error for " << field;
    } catch (const core::Error& e) {
      EXPECT_EQ(e.where().field, field);
      EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    }
  };
  auto j = s.job;
  j.curves.mu_m.resize(3);
  expect_field(j, "curves.mu_m");
  j = s.job;
  j.limits.v_max = 0;
  expect_field(j, "limits.v_max");
  j = s.job;
  j.limits.a_max = -1;
  expect_field(j, "limits.a_max");
  j = s.job;
  j.curves.sigma_v[2] = -1;
  expect_field(j, "curves.sigma_v");
  j = s.job;
  j.hand = 2;
  expect_field(j, "hand");
  j = s.job;
  j.phrases = {{5.0, 6.0}, {1.0, 2.0}};
  expect_field(j, "phrases[1]");
  j = s.job;
  j.params.speed = 7;
  expect_field(j, "GenerateParams.speed");
  for (int bad : {-2, 2}) {
    j = s.job;
    j.params.swing = bad;
    expect_field(j, "GenerateParams.swing");
    j = s.job;
    j.params.trim_profile = bad;
    expect_field(j, "GenerateParams.trim_profile");
  }
  for (double bad : {-0.5, 0.05, 1.0, std::nan("")}) {  // 0.05: the ramp would lift p = 0
    j = s.job;
    j.params.peak_threshold = bad;
    expect_field(j, "GenerateParams.peak_threshold");
  }
  try {
    mg::min_segment_duration(0.1, 1.0, 10.0, 1.0, 2);
    ADD_FAILURE() << "no error for profile 2";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "profile");
  }
}

TEST(Generator, DepthTiltsEachPeakOutOfTheFrontalPlaneAndChangesNothingElse) {
  Synthetic s = make_synthetic(60.0);
  s.job.curves.sigma_m.setZero();
  s.job.curves.sigma_v.setZero();
  s.job.params.seed = 11;
  s.job.limits.depth_mean_rad = 30.0 * core::kPi / 180.0;
  s.job.params.depth = 0;  // the thesis: the frontal plane whatever the examples' depth
  const auto flat = mg::generate_hand(s.job);
  s.job.params.depth = 1;
  const auto deep = mg::generate_hand(s.job);
  const core::Vec3 centre = s.job.limits.centre;
  ASSERT_EQ(deep.control_times_s, flat.control_times_s);  // the same peaks, minima and times
  ASSERT_EQ(deep.peak_times_s, flat.peak_times_s);
  for (Eigen::Index i = 1; i + 1 < deep.control_points.rows(); ++i) {
    const core::Vec3 a = flat.control_points.row(i).transpose() - centre;
    const core::Vec3 b = deep.control_points.row(i).transpose() - centre;
    EXPECT_NEAR(a.z(), 0.0, 1e-15);
    EXPECT_NEAR(b.norm(), a.norm(), 1e-12);  // the same distance from the centre
    EXPECT_NEAR(std::atan2(b.z(), std::hypot(b.x(), b.y())), 30.0 * core::kPi / 180.0, 1e-12);
    // The same direction within the frontal plane (theta).
    EXPECT_NEAR(std::atan2(b.x(), b.y()), std::atan2(a.x(), a.y()), 1e-12);
  }
  // With a spread, each peak draws its own elevation around the mean.
  s.job.limits.depth_sd_rad = 10.0 * core::kPi / 180.0;
  const auto spread = mg::generate_hand(s.job);
  ASSERT_EQ(spread.peak_times_s, flat.peak_times_s);
  std::vector<double> phi;
  for (Eigen::Index i = 1; i + 1 < spread.control_points.rows(); i += 2) {
    const core::Vec3 b = spread.control_points.row(i).transpose() - centre;
    phi.push_back(std::atan2(b.z(), std::hypot(b.x(), b.y())));
  }
  double mean = 0.0;
  for (double p : phi) mean += p / static_cast<double>(phi.size());
  double var = 0.0;
  for (double p : phi) var += (p - mean) * (p - mean) / static_cast<double>(phi.size());
  const double se = 10.0 * core::kPi / 180.0 / std::sqrt(static_cast<double>(phi.size()));
  EXPECT_NEAR(mean, 30.0 * core::kPi / 180.0, 4.0 * se);
  EXPECT_GT(std::sqrt(var), 5.0 * core::kPi / 180.0);
  EXPECT_LT(std::sqrt(var), 15.0 * core::kPi / 180.0);
}

TEST(Generator, EaseTrimmingUsesTheHalfCosineFactors) {
  // A half-cosine rise D over T peaks at pi/2 D / T in speed and pi^2/2 D / T^2
  // in acceleration (derivatives of D (1 - cos(pi t / T)) / 2).
  const double D = 0.1, T = 0.3;
  double vpeak = 0.0, apeak = 0.0;
  for (int i = 0; i <= 3000; ++i) {
    const double t = T * i / 3000.0;
    vpeak = std::max(vpeak, std::abs(D * core::kPi / (2 * T) * std::sin(core::kPi * t / T)));
    apeak = std::max(apeak, std::abs(D * core::kPi * core::kPi / (2 * T * T) * std::cos(core::kPi * t / T)));
  }
  EXPECT_NEAR(mg::kEaseSpeedFactor * D / T, vpeak, 1e-9);
  EXPECT_NEAR(mg::kEaseAccelFactor * D / (T * T), apeak, 1e-9);
  EXPECT_NEAR(mg::min_segment_duration(D, 1.0, 1000.0, 1.0, 1), vpeak * T / 1.0, 1e-9);
  EXPECT_NEAR(mg::min_segment_duration(D, 1000.0, 20.0, 1.5, 1), 1.5 * std::sqrt(apeak * T * T / 20.0), 1e-9);
  // Shorter than the thesis's quartic, so fewer peaks are trimmed.
  EXPECT_LT(mg::min_segment_duration(D, 1.0, 20.0, 1.0, 1), mg::min_segment_duration(D, 1.0, 20.0, 1.0, 0));
  Synthetic s = make_synthetic();
  for (Eigen::Index i = 0; i < s.job.curves.size(); ++i) s.job.curves.mu_v[i] = 0.01;  // A = 0.2 m
  s.job.params.speed = static_cast<int>(core::Speed::kMedium);  // s = 1.5 below
  s.job.params.trim_profile = 0;
  const double quartic = mean_peaks(s.job, 1, 20);
  s.job.params.trim_profile = 1;
  const double ease = mean_peaks(s.job, 1, 20);
  EXPECT_GT(ease, quartic);
  // Kept peaks are the ease's gap apart, and some closer than the quartic's.
  const double gap = 2.0 * mg::min_segment_duration(0.2, 1.0, 20.0, 1.5, 1);
  double closest = 1e9;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    s.job.params.seed = seed;
    const auto m = mg::generate_hand(s.job);
    for (std::size_t q = 1; q < m.peak_times_s.size(); ++q) {
      EXPECT_GE(m.peak_times_s[q] - m.peak_times_s[q - 1], gap * (1 - 1e-9)) << "seed " << seed;
      closest = std::min(closest, m.peak_times_s[q] - m.peak_times_s[q - 1]);
    }
  }
  EXPECT_LT(closest, 2.0 * mg::min_segment_duration(0.2, 1.0, 20.0, 1.5, 0));
}

namespace {

// Times of the maxima of |p - mean(p)| (the motion's own mean, as the motion
// analysis of SPEC 2 measures dist) with a prominence of at least 5 % of
// its range on both sides, found by a plain scan.
std::vector<double> own_mean_maxima(const core::Positions& p, double fps) {
  const core::Vec3 mean = p.colwise().mean().transpose();
  std::vector<double> d(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) d[static_cast<std::size_t>(i)] = (p.row(i).transpose() - mean).norm();
  const double lo = *std::min_element(d.begin(), d.end()), hi = *std::max_element(d.begin(), d.end());
  const double need = 0.05 * (hi - lo);
  std::vector<double> out;
  for (std::size_t i = 1; i + 1 < d.size(); ++i) {
    if (!(d[i] > d[i - 1] && d[i] >= d[i + 1])) continue;
    double left = d[i], right = d[i];
    for (std::size_t j = i; j-- > 0 && d[j] <= d[i];) left = std::min(left, d[j]);
    for (std::size_t j = i + 1; j < d.size() && d[j] <= d[i]; ++j) right = std::min(right, d[j]);
    if (d[i] - left >= need && d[i] - right >= need) out.push_back(static_cast<double>(i) / fps);
  }
  return out;
}

}  // namespace

TEST(Generator, SwingAlternatesTheAxisEndsThroughTheCentre) {
  Synthetic s = make_synthetic(60.0);
  s.job.curves.sigma_m.setZero();
  s.job.curves.sigma_v.setZero();
  s.job.params.seed = 11;
  s.job.params.swing = 1;
  s.job.params.axis_hold_s = 1e6;  // one held axis
  s.job.params.depth = 1;
  s.job.limits.depth_mean_rad = 0.3;
  const auto m = mg::generate_hand(s.job);
  const core::Vec3 centre = s.job.limits.centre;
  ASSERT_GE(m.peak_times_s.size(), 5u);
  ASSERT_EQ(m.control_times_s.size(), 2 * m.peak_times_s.size() + 1);
  EXPECT_EQ(m.report.minima_centre, static_cast<int>(m.peak_times_s.size()) - 1);
  for (Eigen::Index i = 1; i + 1 < m.control_points.rows(); ++i) {
    const core::Vec3 off = m.control_points.row(i).transpose() - centre;
    if (i % 2 == 0) {  // a minimum: the centre, at the mean depth of its two peaks
      const core::Vec3 before = m.control_points.row(i - 1).transpose() - centre;
      const core::Vec3 after = m.control_points.row(i + 1).transpose() - centre;
      EXPECT_NEAR(off.head<2>().norm(), 0.0, 1e-15);
      EXPECT_NEAR(off.z(), 0.5 * (before.z() + after.z()), 1e-15);
      continue;
    }
    EXPECT_NEAR(off.norm(), 0.25, 1e-12);  // a peak: m + sqrt(v), as without swing
    EXPECT_NEAR(off.z(), 0.25 * std::sin(0.3), 1e-12);  // the elevation is kept on both ends
    if (i + 2 < m.control_points.rows() - 1) {
      const core::Vec3 next = m.control_points.row(i + 2).transpose() - centre;
      // In the frontal plane the next peak points the other way along the
      // held axis (each direction drawn with an sd of at most 5 degrees).
      const double cos_angle = off.head<2>().normalized().dot(next.head<2>().normalized());
      EXPECT_LT(cos_angle, -std::cos(30.0 * core::kPi / 180.0)) << "peak " << i;
    }
  }
}

TEST(Generator, SwingKeepsTheMotionCentredSoItsOwnMaximaAreThePeaks) {
  // The property that matters downstream: the generated motion, measured
  // from its own mean, has one maximum of dist per generated peak, at the
  // peak. With the thesis's one-sided geometry the mean lies near the local
  // motion centre, so each minimum point is a maximum too.
  Synthetic s = make_synthetic(60.0);
  s.job.curves.sigma_m.setZero();
  s.job.curves.sigma_v.setZero();
  s.job.params.axis_hold_s = 1e6;  // one held axis for the whole take
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    s.job.params.seed = seed;
    s.job.params.swing = 1;
    // In the frontal plane and with depth (as the fidelity preset: both
    // ends forward of the plane).
    s.job.params.depth = seed > 5 ? 1 : 0;
    s.job.limits.depth_mean_rad = 0.3;
    s.job.limits.depth_sd_rad = 0.1;
    const auto m = mg::generate_hand(s.job);
    const std::vector<double> maxima = own_mean_maxima(m.positions, 60.0);
    ASSERT_GE(m.peak_times_s.size(), 10u);
    EXPECT_EQ(maxima.size(), m.peak_times_s.size()) << "seed " << seed;
    for (double t : m.peak_times_s) {
      double best = 1e9;
      for (double x : maxima) best = std::min(best, std::abs(x - t));
      EXPECT_LE(best, 1.5 / 60.0) << "seed " << seed << " peak at " << t;
    }
    s.job.params.swing = 0;
    const auto one_side = mg::generate_hand(s.job);
    EXPECT_GT(static_cast<double>(own_mean_maxima(one_side.positions, 60.0).size()),
              1.5 * static_cast<double>(one_side.peak_times_s.size())) << "seed " << seed;
  }
}

TEST(Generator, CandidatesAtOneTimeWithoutAmplitudeStayOneFrameApart) {
  // Two humps that share their valley frame (a dip of 0.1 between two
  // maxima) both draw that frame often (the thesis's rule, jitter clamped
  // to the hump); with mu_v = 0 the segments need no time, so only the
  // one-frame floor keeps the two peaks apart (else the quartic chain gets
  // two equal control times and generation fails).
  mg::HandGenerationJob job;
  const Eigen::Index n = 120;
  job.curves.fps = 60.0;
  job.curves.peak = core::Vector::Zero(n);
  job.curves.peak.segment(50, 5) << 0.5, 1.0, 0.9, 1.0, 0.5;
  job.curves.mu_m = core::Vector::Constant(n, 0.2);
  job.curves.sigma_m = core::Vector::Zero(n);
  job.curves.mu_v = core::Vector::Zero(n);
  job.curves.sigma_v = core::Vector::Zero(n);
  job.params.peak_sampling = 0;
  job.params.amplitude_sampling = 1;
  int pairs = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    job.params.seed = seed;
    mg::HandMotion m;
    ASSERT_NO_THROW(m = mg::generate_hand(job)) << "seed " << seed;
    for (std::size_t q = 1; q < m.peak_times_s.size(); ++q)
      EXPECT_GE(m.peak_times_s[q] - m.peak_times_s[q - 1], 1.0 / 60.0 - 1e-12) << "seed " << seed;
    pairs += m.peak_times_s.size() == 2 ? 1 : 0;
  }
  EXPECT_GT(pairs, 100);  // both humps usually become peaks
}
