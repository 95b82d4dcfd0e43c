// Motion analysis (SPEC 2) on sine oscillations whose peaks, S, m and v are
// known, with 1, 2 and 3 takes, sync offsets, trims and partial coverage.
#include "midimotion/motion/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mm = midimotion;
using mm::motion::PieceTakes;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A take at fps whose left hand swings A sin(pi (t - shift)) along x about
// (0.2, -0.3, 0.1) and right hand B sin(...) along y about (-0.2, -0.3, 0.1):
// dist = |A sin|, maxima every second at t = shift + 0.5 + k.
mm::core::Take sine_take(double fps, int frames, double a, double b, double shift = 0.0) {
  mm::core::Take t;
  t.fps = fps;
  t.left.resize(frames, 3);
  t.right.resize(frames, 3);
  for (int i = 0; i < frames; ++i) {
    const double s = std::sin(kPi * (i / fps - shift));
    t.left.row(i) << 0.2 + a * s, -0.3, 0.1;
    t.right.row(i) << -0.2, -0.3 + b * s, 0.1;
  }
  t.left_arm_length = 0.6;
  t.right_arm_length = 0.62;
  t.source = "sine";
  return t;
}

PieceTakes piece(std::vector<mm::core::Take> takes, Eigen::Index frames) {
  PieceTakes p;
  p.takes = std::move(takes);
  p.frames = frames;
  return p;
}

// Direct O(n w) window mean / variance of |A sin(pi i / fps)| on frames lo..hi.
void direct_window(double a, double fps, Eigen::Index lo, Eigen::Index hi, double& m, double& v) {
  double s = 0.0, s2 = 0.0;
  for (Eigen::Index j = lo; j <= hi; ++j) s += a * std::abs(std::sin(kPi * j / fps));
  m = s / static_cast<double>(hi - lo + 1);
  for (Eigen::Index j = lo; j <= hi; ++j) s2 += std::pow(a * std::abs(std::sin(kPi * j / fps)) - m, 2);
  v = s2 / static_cast<double>(hi - lo + 1);
}

}  // namespace

TEST(MotionAnalysis, Percentile) {
  EXPECT_DOUBLE_EQ(mm::motion::percentile({4, 1, 3, 2}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(mm::motion::percentile({4, 1, 3, 2}, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(mm::motion::percentile({4, 1, 3, 2}, 0.0), 1.0);
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(mm::motion::percentile(v, 99.0), 99.0);
  EXPECT_DOUBLE_EQ(mm::motion::percentile(v, 99.5), 99.5);
  EXPECT_EQ(mm::motion::percentile({}, 99.0), 0.0);
}

TEST(MotionAnalysis, SineOneTake) {
  const double fps = 60.0, a = 0.2, b = 0.1;
  const int n = 1200;  // 20 s: whole periods, so the centre is exact
  const auto res = mm::motion::analyse({piece({sine_take(fps, n, a, b)}, n)}, {}, fps);
  // Peaks at 0.5 + k s = frames 30 + 60 k; S = 60.
  EXPECT_EQ(res.window_frames, 60);
  const auto& L = res.pieces[0].left;
  ASSERT_EQ(L.peak_times_s[0].size(), 20u);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(L.peak_times_s[0][k], 0.5 + k, 1e-12);
  EXPECT_EQ(res.left.peak_count, 20);
  EXPECT_EQ(res.right.peak_count, 20);
  EXPECT_NEAR(res.left.centre.x(), 0.2, 1e-12);
  EXPECT_NEAR(res.right.centre.y(), -0.3, 1e-12);
  EXPECT_DOUBLE_EQ(res.left.arm_length, 0.6);
  EXPECT_DOUBLE_EQ(res.right.arm_length, 0.62);
  // m and v equal the direct window computation, and the continuous values
  // 2A/pi and A^2 (1/2 - 4/pi^2) within the sampling error.
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; i += 13) {
    double m, v;
    direct_window(a, fps, std::max<Eigen::Index>(0, i - 30), std::min<Eigen::Index>(n - 1, i + 30), m, v);
    worst = std::max({worst, std::abs(L.mu_m(i) - m), std::abs(L.mu_v(i) - v)});
  }
  EXPECT_LT(worst, 1e-12);
  // The window holds S + 1 = 61 frames, one more than a period of |sin|, so
  // it differs from the continuous average by at most max / S.
  EXPECT_NEAR(L.mu_m(600), 2 * a / kPi, a / 60);
  EXPECT_NEAR(L.mu_v(600), a * a * (0.5 - 4 / (kPi * kPi)), a * a / 60);
  EXPECT_NEAR(L.mu_m(630), 2 * a / kPi, a / 60);
  // One take: sigmas are 0 and the user is told.
  EXPECT_EQ(L.sigma_m.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(L.sigma_v.cwiseAbs().maxCoeff(), 0.0);
  bool told = false;
  for (const auto& w : res.warnings) told |= w.message.find("at least two takes") != std::string::npos;
  EXPECT_TRUE(told);
  // peak(t): 1 on frames 24..36 around the peak at frame 30 (dt = 0.1 s), 0 between.
  EXPECT_EQ(L.peak(23), 0.0);
  for (int i = 24; i <= 36; ++i) EXPECT_EQ(L.peak(i), 1.0) << i;
  EXPECT_EQ(L.peak(37), 0.0);
  EXPECT_EQ(L.peak(60), 0.0);
  // Limits: the 99th percentile of |central difference| speed, close to A pi.
  std::vector<double> speed;
  const auto t = sine_take(fps, n, a, b);
  for (int i = 1; i + 1 < n; ++i) speed.push_back((t.left.row(i + 1) - t.left.row(i - 1)).norm() * fps / 2);
  EXPECT_NEAR(res.left.v_max, mm::motion::percentile(speed, 99.0), 1e-12);
  EXPECT_NEAR(res.left.v_max, a * kPi, 1e-3 * a * kPi);
  EXPECT_NEAR(res.left.a_max, a * kPi * kPi, 2e-3 * a * kPi * kPi);
  EXPECT_NEAR(res.right.v_max, b * kPi, 1e-3 * b * kPi);
  for (auto x : L.valid) ASSERT_EQ(x, 1);
}

TEST(MotionAnalysis, TwoAndThreeTakesSyncTrimsAndCoverage) {
  const double fps = 60.0;
  const int n = 1200;
  // Take 0: amplitude 0.1; take 1: 0.3, recorded with the music starting 1 s
  // into it (offset 1); take 2: 0.2, covering only music 6..14 s via trims.
  PieceTakes p;
  p.frames = n;
  p.takes = {sine_take(fps, n, 0.1, 0.1), sine_take(fps, n + 60, 0.3, 0.3, 1.0), sine_take(fps, n, 0.2, 0.2)};
  p.offset_s = {0.0, 1.0, 0.0};
  p.trim_start_s = {0.0, 1.0, 6.0};
  p.trim_end_s = {0.0, 0.0, 1200 / fps - 1 / fps - 14.0};
  p.hands = {0, 0, 1};  // take 2 gives only its left hand
  const auto res = mm::motion::analyse({p}, {}, fps);
  const auto& L = res.pieces[0].left;
  const auto& R = res.pieces[0].right;
  // Take 1's peaks, in music time, are the same as take 0's.
  ASSERT_EQ(L.peak_times_s[1].size(), 20u);
  EXPECT_NEAR(L.peak_times_s[1][3], 3.5, 1e-9);
  EXPECT_TRUE(R.peak_times_s[2].empty());
  EXPECT_EQ(L.takes_covering[300], 2);
  EXPECT_EQ(L.takes_covering[600], 3);
  EXPECT_EQ(L.takes_covering[6 * 60], 3);
  EXPECT_EQ(L.takes_covering[6 * 60 - 1], 2);
  EXPECT_EQ(L.takes_covering[14 * 60], 3);
  EXPECT_EQ(L.takes_covering[14 * 60 + 1], 2);
  EXPECT_EQ(R.takes_covering[600], 2);
  // m_k = c A_k in the interior with c = mean |sin| over the window.
  double c, v1;
  direct_window(1.0, fps, 600 - 30, 600 + 30, c, v1);
  EXPECT_NEAR(L.mu_m(600), c * 0.2, 1e-9);
  EXPECT_NEAR(L.sigma_m(600), c * 0.1, 1e-9);  // sd of (0.1, 0.3, 0.2) c, unbiased
  EXPECT_NEAR(L.mu_v(600), v1 * (0.01 + 0.09 + 0.04) / 3, 1e-9);
  EXPECT_NEAR(L.mu_m(300), c * 0.2, 1e-9);  // takes 0 and 1
  EXPECT_NEAR(L.sigma_m(300), c * 0.2 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(R.sigma_m(600), c * 0.2 / std::sqrt(2.0), 1e-9);
  // Take 2's window at 6 s is clipped to its first covered frame.
  double m2, v2;
  direct_window(0.2, fps, 360, 390, m2, v2);
  double m0, v0, mt1, vt1;
  direct_window(0.1, fps, 330, 390, m0, v0);
  direct_window(0.3, fps, 330, 390, mt1, vt1);
  EXPECT_NEAR(L.mu_m(360), (m0 + mt1 + m2) / 3, 1e-9);
  // All three have peaks at the same times: peak = 1 there.
  EXPECT_EQ(L.peak(6 * 60 + 30), 1.0);
  EXPECT_EQ(L.peak(6 * 60), 0.0);
  bool told = false;
  for (const auto& w : res.warnings) told |= w.message.find("at least two takes") != std::string::npos;
  EXPECT_FALSE(told);
}

TEST(MotionAnalysis, PeakFractionAndOverride) {
  // Take 1's peaks are 0.25 s later than take 0's: peak = 0.5 near each.
  const double fps = 60.0;
  const int n = 600;
  PieceTakes p = piece({sine_take(fps, n, 0.2, 0.2), sine_take(fps, n, 0.2, 0.2, 0.25)}, n);
  mm::core::MotionParams params;
  params.window_frames = 20;
  const auto res = mm::motion::analyse({p}, params, fps);
  EXPECT_EQ(res.window_frames, 20);
  const auto& L = res.pieces[0].left;
  EXPECT_EQ(L.peak(90), 0.5);        // take 0's peak at 1.5 s
  EXPECT_EQ(L.peak(90 + 15), 0.5);   // take 1's at 1.75 s
  EXPECT_EQ(L.peak(90 + 45), 0.0);
}

TEST(MotionAnalysis, ResamplesOtherRatesAndRejectsBadInput) {
  // A 120 fps take analysed at 60 fps gives the same peaks.
  const auto res = mm::motion::analyse({piece({sine_take(120.0, 2400, 0.2, 0.1)}, 1200)}, {}, 60.0);
  EXPECT_EQ(res.window_frames, 60);
  ASSERT_EQ(res.pieces[0].left.peak_times_s[0].size(), 20u);
  EXPECT_NEAR(res.pieces[0].left.peak_times_s[0][0], 0.5, 1e-12);
  // A take entirely before the music after sync is skipped with a warning.
  PieceTakes before = piece({sine_take(60.0, 120, 0.2, 0.1)}, 600);
  before.offset_s = {10.0};
  const auto r2 = mm::motion::analyse({before}, {}, 60.0);
  EXPECT_FALSE(r2.warnings.empty());
  EXPECT_EQ(r2.pieces[0].left.valid[0], 0);
  PieceTakes bad = piece({sine_take(60.0, 120, 0.2, 0.1)}, 120);
  bad.offset_s = {0.0, 1.0};
  EXPECT_THROW(mm::motion::analyse({bad}, {}, 60.0), mm::core::Error);
  bad.offset_s = {};
  bad.hands = {3};
  EXPECT_THROW(mm::motion::analyse({bad}, {}, 60.0), mm::core::Error);
  EXPECT_THROW(mm::motion::analyse({}, {}, 0.0), mm::core::Error);
}

TEST(MotionAnalysis, ResamplesATakeOnceFromItsOwnFrames) {
  // A 60 fps take on a 30 fps grid, synced by half a grid frame (1/60 s):
  // each grid frame falls on a frame of the take, so the result is that of
  // the take's odd frames given as a 30 fps take without offset; sampling
  // the take at 30 fps first and interpolating again would average frames.
  const mm::core::Take fine = sine_take(60.0, 1201, 0.2, 0.1, 0.13);
  mm::core::Take odd = fine;
  odd.fps = 30.0;
  odd.left.resize(600, 3);
  odd.right.resize(600, 3);
  for (int i = 0; i < 600; ++i) {
    odd.left.row(i) = fine.left.row(2 * i + 1);
    odd.right.row(i) = fine.right.row(2 * i + 1);
  }
  PieceTakes at_own_rate = piece({fine}, 590);
  at_own_rate.offset_s = {1.0 / 60.0};  // take time = music time + 1/60 s
  const auto got = mm::motion::analyse({at_own_rate}, {}, 30.0);
  const auto want = mm::motion::analyse({piece({odd}, 590)}, {}, 30.0);
  EXPECT_EQ(got.window_frames, want.window_frames);
  EXPECT_NEAR(got.left.v_max, want.left.v_max, 1e-9);
  EXPECT_NEAR(got.right.a_max, want.right.a_max, 1e-7);
  const auto& g = got.pieces[0].left;
  const auto& w = want.pieces[0].left;
  ASSERT_EQ(g.valid, w.valid);
  EXPECT_LT((g.mu_m - w.mu_m).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((g.mu_v - w.mu_v).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(g.peak, w.peak);
}

TEST(MotionAnalysis, PeakDepthIsTheElevationOfThePeaksOutOfTheFrontalPlane) {
  // Each hand circles in a plane containing the direction d (elevation phi,
  // azimuth theta) with a radius largest where it points along d: one peak
  // of distance per turn, at the hand's centre plus a multiple of d.
  auto hand = [](double phi_deg, double theta_deg, const mm::core::Vec3& c0, mm::core::Positions& pos) {
    const double phi = phi_deg * kPi / 180.0, th = theta_deg * kPi / 180.0;
    const mm::core::Vec3 d(std::sin(th) * std::cos(phi), std::cos(th) * std::cos(phi), std::sin(phi));
    const mm::core::Vec3 e(std::cos(th), -std::sin(th), 0.0);  // perpendicular to d
    for (Eigen::Index i = 0; i < pos.rows(); ++i) {
      const double a = 2.0 * kPi * static_cast<double>(i) / 60.0;  // one turn a second
      const double r = 0.15 + 0.05 * std::cos(a);
      pos.row(i) = (c0 + r * (std::cos(a) * d + std::sin(a) * e)).transpose();
    }
  };
  mm::core::Take t = sine_take(60.0, 600, 0.1, 0.1);
  hand(25.0, 40.0, mm::core::Vec3(0.2, -0.3, 0.1), t.left);
  hand(-10.0, -70.0, mm::core::Vec3(-0.2, -0.3, 0.1), t.right);
  const auto a = mm::motion::analyse({piece({t}, 600)}, {}, 60.0);
  EXPECT_GE(a.left.peak_count, 8);
  EXPECT_NEAR(a.left.depth_mean_rad, 25.0 * kPi / 180.0, 1e-9);
  EXPECT_NEAR(a.left.depth_sd_rad, 0.0, 1e-9);
  EXPECT_NEAR(a.right.depth_mean_rad, -10.0 * kPi / 180.0, 1e-9);
  // The sine takes of the other tests swing within the frontal plane.
  const auto flat = mm::motion::analyse({piece({sine_take(60.0, 600, 0.1, 0.1)}, 600)}, {}, 60.0);
  EXPECT_NEAR(flat.left.depth_mean_rad, 0.0, 1e-12);
  EXPECT_NEAR(flat.left.depth_sd_rad, 0.0, 1e-12);
}

TEST(MotionAnalysis, AlignTakeCoversTheSyncedTrimmedSpanAndInterpolatesTheTakesFrames) {
  // A 30 fps take from take time 0.5 s to 1.5 s whose left hand moves along
  // x at 1 m/s (x = take time), synced 0.2 s late, trimmed 0.1 s and 0.3 s:
  // it covers music 0.4 .. 1.0 s, grid frames 24 .. 60 at 60 fps, where
  // x = i / 60 + 0.2 exactly (linear motion).
  mm::core::Take t;
  t.fps = 30.0;
  t.start_s = 0.5;
  t.left.resize(31, 3);
  t.right.resize(31, 3);
  for (int j = 0; j < 31; ++j) {
    t.left.row(j) << 0.5 + j / 30.0, -0.3, 0.1;
    t.right.row(j) << -0.2, -0.3, 0.1 + 0.5 * j / 30.0;
  }
  t.source = "ramp";
  PieceTakes p = piece({sine_take(60.0, 120, 0.2, 0.1), t}, 100);
  p.offset_s = {0.0, 0.2};
  p.trim_start_s = {0.0, 0.1};
  p.trim_end_s = {0.0, 0.3};
  const auto a = mm::motion::align_take(p, 1, 60.0);
  EXPECT_EQ(a.first, 24);
  EXPECT_EQ(a.last, 60);
  ASSERT_EQ(a.left.rows(), 37);
  ASSERT_EQ(a.right.rows(), 37);
  for (Eigen::Index i = 0; i < a.left.rows(); ++i) {
    const double take_time = (24 + i) / 60.0 + 0.2;
    EXPECT_NEAR(a.left(i, 0), take_time, 1e-12);
    EXPECT_NEAR(a.right(i, 2), 0.1 + 0.5 * (take_time - 0.5), 1e-12);
  }
  // The first take covers the whole piece frames it has (0 .. 99 of 120 frames).
  const auto whole = mm::motion::align_take(p, 0, 60.0);
  EXPECT_EQ(whole.first, 0);
  EXPECT_EQ(whole.last, 99);
  // Synced past its end, it covers nothing; a bad take index or fps is refused.
  p.offset_s = {0.0, 5.0};
  const auto none = mm::motion::align_take(p, 1, 60.0);
  EXPECT_LT(none.last, none.first);
  EXPECT_EQ(none.left.rows(), 0);
  EXPECT_THROW(mm::motion::align_take(p, 2, 60.0), mm::core::Error);
  EXPECT_THROW(mm::motion::align_take(p, 0, 0.0), mm::core::Error);
}

TEST(MotionAnalysis, HumpWindowsGiveEachFrameTheMomentsOfItsPeaksOscillation) {
  // A left hand swinging along x to either side, peaks at frames 60, 90,
  // 171, 200, 320 of their own heights (an odd gap, so two bounds fall
  // between frames), each swing a raised cosine from the midpoint before
  // its peak to the midpoint after it (the first and last as wide on their
  // outer side as on their inner), the heights balanced so that the mean
  // position is the rest point; the take is trimmed by 0.5 s, so its
  // covered frames start at 30. The reference takes the analysis' own
  // peaks and averages dist directly over each peak's frames from midpoint
  // to midpoint.
  const double fps = 60.0;
  const int n = 400, a = 30;
  const std::vector<double> at = {60, 90, 171, 200, 320};
  std::vector<double> height = {0.2, 0.3, 0.25, 0.0, 0.1};
  std::vector<double> edge = {45, 75, 130.5, 185.5, 260, 380};  // midpoints, and the outer bounds
  // Each swing's mean is half its height: sum of sign * height * width = 0.
  height[3] = (30 * height[0] - 55.5 * height[1] + 55 * height[2] + 120 * height[4]) / 74.5;
  mm::core::Take t;
  t.fps = fps;
  t.left.resize(n, 3);
  t.right.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    double x = 0.0;
    for (std::size_t q = 0; q < at.size(); ++q) {
      if (i < edge[q] || i > edge[q + 1]) continue;
      const double half = i < at[q] ? at[q] - edge[q] : edge[q + 1] - at[q];
      x = (q % 2 == 0 ? 1.0 : -1.0) * height[q] * 0.5 * (1.0 + std::cos(kPi * (i - at[q]) / half));
    }
    t.left.row(i) << x, -0.3, 0.1;
    t.right.row(i) << -0.2, -0.3 + 0.1 * std::sin(kPi * i / fps), 0.1;
  }
  t.source = "swings";
  mm::core::MotionParams humps;
  humps.hump_windows = 1;
  PieceTakes trimmed = piece({t}, n);
  trimmed.trim_start_s = {a / fps};
  const auto fixed = mm::motion::analyse({trimmed}, {}, fps);
  const auto got = mm::motion::analyse({trimmed}, humps, fps);
  const auto& L = got.pieces[0].left;
  ASSERT_EQ(L.peak_times_s[0].size(), at.size());
  std::vector<double> p;
  for (double s : L.peak_times_s[0]) p.push_back(s * fps);
  for (std::size_t q = 0; q < at.size(); ++q) EXPECT_NEAR(p[q], at[q], 1e-9);
  // dist from the take's mean position over its covered frames, as the analysis measures it.
  Eigen::RowVector3d c = t.left.bottomRows(n - a).colwise().mean();
  std::vector<double> dist(n);
  for (int i = 0; i < n; ++i) dist[i] = (t.left.row(i) - c).norm();
  const std::size_t k = p.size();
  std::vector<double> b(k + 1);
  for (std::size_t j = 1; j < k; ++j) b[j] = 0.5 * (p[j - 1] + p[j]);
  b[0] = 2 * p[0] - b[1];
  b[k] = 2 * p[k - 1] - b[k - 1];
  double worst = 0.0;
  int checked = 0;
  EXPECT_EQ(L.valid[a - 1], 0);
  for (int i = a; i < n; ++i) {
    std::size_t j = 0;
    while (j < k && !(b[j] <= i && (i < b[j + 1] || (j + 1 == k && i <= b[k])))) ++j;
    if (j == k) {
      // Outside every oscillation: the window S, as without hump windows.
      EXPECT_EQ(L.mu_m(i), fixed.pieces[0].left.mu_m(i)) << i;
      continue;
    }
    double s = 0.0, s2 = 0.0;
    const int lo = std::max(a, static_cast<int>(std::ceil(b[j])));
    const int hi = std::min(n - 1, static_cast<int>(std::floor(b[j + 1])));
    for (int f = lo; f <= hi; ++f) s += dist[f];
    const double cnt = hi - lo + 1.0, m = s / cnt;
    for (int f = lo; f <= hi; ++f) s2 += (dist[f] - m) * (dist[f] - m);
    worst = std::max({worst, std::abs(L.mu_m(i) - m), std::abs(L.mu_v(i) - s2 / cnt)});
    ++checked;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(checked, 300);
  // Every swing has the same shape, so m + sqrt(v) at its peak is the same
  // fraction of its height, h (1/2 + 1/sqrt(8)) for a raised cosine, however
  // far apart the peaks; the window S mixes the close pairs and the long
  // rise to 320, off by more than a tenth.
  auto spread_of_ratios = [&](const mm::motion::HandTargets& h) {
    double lo = 1e9, hi = -1e9;
    for (std::size_t q = 0; q < k; ++q) {
      const auto i = static_cast<Eigen::Index>(at[q]);
      const double r = (h.mu_m(i) + std::sqrt(h.mu_v(i))) / height[q];
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      if (&h == &L) {
        EXPECT_NEAR(r, 0.5 + 1.0 / std::sqrt(8.0), 0.02) << q;
      }
    }
    return hi - lo;
  };
  EXPECT_LT(spread_of_ratios(L), 0.02);
  EXPECT_GT(spread_of_ratios(fixed.pieces[0].left), 0.1);
  // The other fields are as with the window S, and a bad value is refused.
  EXPECT_EQ(L.peak, fixed.pieces[0].left.peak);
  EXPECT_EQ(got.window_frames, fixed.window_frames);
  humps.hump_windows = 2;
  EXPECT_THROW(mm::motion::analyse({piece({t}, n)}, humps, fps), mm::core::Error);
}

TEST(MotionAnalysis, HumpWindowsOfATakesOnlyPeakSpanSAroundIt) {
  // One swing peaking at frame 100: no interval between peaks, so S falls
  // back to 60 frames and the only oscillation is frames 70 .. 130, p -+ S/2;
  // outside it the window S as without hump windows.
  const double fps = 60.0;
  const int n = 240, p = 100;
  mm::core::Take t;
  t.fps = fps;
  t.left.resize(n, 3);
  t.right.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const double x = std::abs(i - p) < 40 ? 0.2 * 0.5 * (1.0 + std::cos(kPi * (i - p) / 40.0)) : 0.0;
    t.left.row(i) << x, -0.3, 0.1;
    t.right.row(i) << -0.2, -0.3, 0.1 + x;
  }
  t.source = "one swing";
  mm::core::MotionParams humps;
  humps.hump_windows = 1;
  const auto fixed = mm::motion::analyse({piece({t}, n)}, {}, fps);
  const auto got = mm::motion::analyse({piece({t}, n)}, humps, fps);
  ASSERT_EQ(got.window_frames, 60);
  const auto& L = got.pieces[0].left;
  ASSERT_EQ(L.peak_times_s[0].size(), 1u);
  ASSERT_NEAR(L.peak_times_s[0][0] * fps, p, 1e-9);
  Eigen::RowVector3d c = t.left.colwise().mean();
  double s = 0.0, s2 = 0.0;
  for (int f = p - 30; f <= p + 30; ++f) s += (t.left.row(f) - c).norm();
  const double m = s / 61.0;
  for (int f = p - 30; f <= p + 30; ++f) s2 += std::pow((t.left.row(f) - c).norm() - m, 2);
  for (int i = p - 30; i <= p + 30; ++i) {
    EXPECT_NEAR(L.mu_m(i), m, 1e-12) << i;
    EXPECT_NEAR(L.mu_v(i), s2 / 61.0, 1e-12) << i;
  }
  EXPECT_EQ(L.mu_m(p - 31), fixed.pieces[0].left.mu_m(p - 31));
  EXPECT_EQ(L.mu_m(p + 31), fixed.pieces[0].left.mu_m(p + 31));
  EXPECT_NE(L.mu_m(p + 10), fixed.pieces[0].left.mu_m(p + 10));
}
