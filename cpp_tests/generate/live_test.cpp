// Causal generation (generate/live.h): the quartic chain, one hand's causal
// generator on synthetic prediction rows, and the live dance on notes.
#include "midimotion/generate/live.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"
#include "midimotion/core/rng.h"
#include "midimotion/generate/quartic.h"

namespace mg = midimotion::generate;
namespace core = midimotion::core;

namespace {

// Random control points: times 0.05..1.05 s apart, values N(0, 1).
void random_points(core::Rng& rng, int n, std::vector<double>& t, std::vector<double>& v) {
  double tt = rng.uniform();
  for (int i = 0; i < n; ++i) {
    t.push_back(tt);
    v.push_back(rng.normal(0.0, 1.0));
    tt += 0.05 + rng.uniform();
  }
}

// The field an error names, or "" when `f` does not throw core::Error.
std::string error_field(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.where().field;
  }
  return "";
}

mg::LiveHandSetup hand_setup(std::uint64_t seed = 1) {
  mg::LiveHandSetup s;
  s.hand = 0;
  s.limits.v_max = 1.0;
  s.limits.a_max = 10.0;
  s.limits.arm_length = 0.6;
  s.limits.centre = core::Vec3(0.1, -0.2, 0.15);
  s.params.seed = seed;
  s.params.fps = 60.0;
  s.peak_dt_s = 0.1;
  return s;
}

// Prediction rows that wander: peak a slow wave in [0, 1], amplitudes
// around 0.2 m and 0.05^2 m^2.
mg::FramePrediction wandering(Eigen::Index i) {
  const double t = static_cast<double>(i) / 60.0;
  mg::FramePrediction p;
  p.peak = 0.5 + 0.5 * std::sin(2.1 * t) * std::cos(0.37 * t);
  p.mu_m = 0.2 + 0.1 * std::sin(0.5 * t);
  p.sigma_m = 0.03;
  p.mu_v = 0.0025 * (1.0 + 0.8 * std::cos(0.9 * t));
  p.sigma_v = 0.0005;
  return p;
}

mg::FramePrediction constant(double peak) {
  mg::FramePrediction p;
  p.peak = peak;
  p.mu_m = 0.2;
  p.sigma_m = 0.03;
  p.mu_v = 0.0025;
  p.sigma_v = 0.0005;
  return p;
}

// A hand stepped over `frames` frames of `rows`, phrase index `phrase(i)`.
mg::LiveHand run_hand(const mg::LiveHandSetup& s, Eigen::Index frames,
                      const std::function<mg::FramePrediction(Eigen::Index)>& rows,
                      const std::function<int(Eigen::Index)>& phrase = nullptr) {
  mg::LiveHand h(s);
  for (Eigen::Index i = 0; i < frames; ++i) h.step(rows(i), phrase ? phrase(i) : -1);
  return h;
}

}  // namespace

// ---- QuarticChain -----------------------------------------------------------

TEST(QuarticChain, EqualsQuarticCurveBuiltAtOnceOnTheSamePoints) {
  core::Rng rng(5);
  for (int c = 0; c < 40; ++c) {
    std::vector<double> t, v;
    random_points(rng, 1 + c % 12, t, v);
    const double a0 = rng.normal(0.0, 3.0);
    const mg::QuarticCurve curve(t, v, a0);
    mg::QuarticChain chain(a0);
    for (std::size_t i = 0; i < t.size(); ++i) chain.append(t[i], v[i]);
    ASSERT_EQ(chain.segment_accel(), curve.segment_accel());
    ASSERT_EQ(chain.clamped(), curve.clamped());
    ASSERT_EQ(chain.clamps(), curve.clamps());
    std::vector<double> cv(400), cd(400), qv(400), qd(400);
    chain.sample(30.0, 400, cv.data(), cd.data());
    curve.sample(30.0, 400, qv.data(), qd.data());
    EXPECT_EQ(cv, qv);
    EXPECT_EQ(cd, qd);
    for (int k = 0; k < 50; ++k) {
      const double x = t.front() - 0.5 + rng.uniform() * (t.back() - t.front() + 1.0);
      EXPECT_EQ(chain.value(x), curve.value(x));
      EXPECT_EQ(chain.velocity(x), curve.velocity(x));
      EXPECT_EQ(chain.acceleration(x), curve.acceleration(x));
    }
  }
}

TEST(QuarticChain, AppendingNeverChangesTheCurveUpToTheOldLastPoint) {
  core::Rng rng(6);
  std::vector<double> t, v;
  random_points(rng, 60, t, v);
  mg::QuarticChain chain(1.5);
  std::vector<double> grid;
  for (double x = t.front() - 0.2; x < t.back() + 0.5; x += 0.013) grid.push_back(x);
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<double> before_v, before_d;
    for (double x : grid) {
      before_v.push_back(chain.value(x));
      before_d.push_back(chain.velocity(x));
    }
    chain.append(t[i], v[i]);
    if (i == 0) continue;
    for (std::size_t g = 0; g < grid.size() && grid[g] <= t[i - 1]; ++g) {
      ASSERT_EQ(chain.value(grid[g]), before_v[g]) << "point " << i << " at " << grid[g];
      ASSERT_EQ(chain.velocity(grid[g]), before_d[g]);
    }
  }
}

TEST(QuarticChain, RejectsBadPointsNamingTheField) {
  mg::QuarticChain chain;
  chain.append(1.0, 0.0);
  EXPECT_EQ(error_field([&] { chain.append(1.0, 2.0); }), "t");
  EXPECT_EQ(error_field([&] { chain.append(0.5, 2.0); }), "t");
  EXPECT_EQ(error_field([&] { chain.append(std::nan(""), 2.0); }), "t");
  EXPECT_EQ(error_field([&] { chain.append(2.0, INFINITY); }), "value");
  EXPECT_EQ(error_field([] { mg::QuarticChain bad(NAN); }), "start_accel");
  EXPECT_EQ(chain.segments(), 0u);  // the refused points were not kept
}

// ---- LiveHand -----------------------------------------------------------------

TEST(LiveHand, AppendingNeverChangesAnEarlierFrameAndTheNextFrameIsDetermined) {
  for (int amplitude : {0, 1}) {
    mg::LiveHandSetup s = hand_setup(3);
    s.params.amplitude_sampling = amplitude;
    s.params.depth = 1;
    s.limits.depth_sd_rad = 0.3;
    mg::LiveHand h(s);
    const Eigen::Index n = 3000;
    std::vector<core::Vec3> first_seen(n + 1), first_vel(n + 1);
    for (Eigen::Index i = 0; i < n; ++i) {
      h.step(wandering(i), static_cast<int>(i / 400));
      // Frames i and i + 1 are known now; they must never change.
      for (Eigen::Index j : {i, i + 1}) {
        const double t = static_cast<double>(j) / 60.0;
        if (j == i + 1 || i == 0) {
          first_seen[j] = h.position(t);
          first_vel[j] = h.velocity(t);
        }
      }
    }
    EXPECT_GT(h.report().peaks, 20);
    for (Eigen::Index j = 0; j <= n; ++j) {
      const double t = static_cast<double>(j) / 60.0;
      ASSERT_EQ(h.position(t), first_seen[j]) << "frame " << j;
      ASSERT_EQ(h.velocity(t), first_vel[j]) << "frame " << j;
    }
  }
}

TEST(LiveHand, CandidatesExpectedCountFollowsThePredictedMass) {
  // A constant peak(t) = c carries a mass of c^power per frame; one peak's
  // mass is w = 2 peak_dt_s fps + 1 frames, so about mass / w candidates.
  const Eigen::Index n = 60 * 600;  // ten minutes
  for (double c : {0.2, 0.6, 1.0}) {
    for (double power : {1.0, 2.0}) {
      double sum = 0.0;
      const int seeds = 12;
      const double w = 2.0 * 0.1 * 60.0 + 1.0;
      const double expected = static_cast<double>(n) * std::pow(c, power) / w;
      for (int seed = 1; seed <= seeds; ++seed) {
        mg::LiveHandSetup s = hand_setup(static_cast<std::uint64_t>(seed));
        s.params.peak_power = power;
        const mg::LiveHand h = run_hand(s, n, [&](Eigen::Index) { return constant(c); });
        const int got = h.report().candidates;
        EXPECT_NEAR(got, expected, 0.1 * expected + 2.0) << "c " << c << " power " << power << " seed " << seed;
        sum += got;
      }
      EXPECT_NEAR(sum / seeds, expected, 0.03 * expected + 1.0) << "c " << c << " power " << power;
    }
  }
}

TEST(LiveHand, SpeedAndAccelerationStayWithinTheLimitsOverTheSpeedFactor) {
  for (int speed = 0; speed < 4; ++speed) {
    for (int amplitude : {0, 1}) {
      mg::LiveHandSetup s = hand_setup(11 + static_cast<std::uint64_t>(speed));
      s.params.speed = speed;
      s.params.amplitude_sampling = amplitude;
      s.params.depth = 1;
      s.limits.depth_sd_rad = 0.4;
      const double factor = core::speed_factor(static_cast<core::Speed>(speed));
      const Eigen::Index n = 60 * 120;
      const mg::LiveHand h = run_hand(s, n, wandering, [](Eigen::Index i) { return static_cast<int>(i / 300); });
      ASSERT_GT(h.report().peaks, 10);
      double vmax = 0.0, amax = 0.0;
      for (double t = 0.0; t < static_cast<double>(n) / 60.0; t += 1e-3) {
        vmax = std::max(vmax, h.velocity(t).norm());
        const core::Vec3 a(h.chain(0).acceleration(t), h.chain(1).acceleration(t), h.chain(2).acceleration(t));
        amax = std::max(amax, a.norm());
      }
      EXPECT_LE(vmax, s.limits.v_max / factor * (1.0 + 1e-9)) << "speed " << speed;
      EXPECT_LE(amax, s.limits.a_max / (factor * factor) * (1.0 + 1e-9)) << "speed " << speed;
      EXPECT_GT(vmax, 0.2 * s.limits.v_max / factor) << "the hand hardly moves";
    }
  }
}

TEST(LiveHand, SameSeedGivesTheSameMotionAnotherSeedAnother) {
  const auto positions = [](std::uint64_t seed) {
    const mg::LiveHand h = run_hand(hand_setup(seed), 3600, wandering);
    std::vector<double> out;
    for (Eigen::Index i = 0; i < 3600; ++i) {
      const core::Vec3 p = h.position(static_cast<double>(i) / 60.0);
      out.insert(out.end(), p.data(), p.data() + 3);
    }
    return out;
  };
  EXPECT_EQ(positions(7), positions(7));
  EXPECT_NE(positions(7), positions(8));
  // The two hands are two streams of one seed.
  mg::LiveHandSetup right = hand_setup(7);
  right.hand = 1;
  EXPECT_NE(run_hand(right, 3600, wandering).peak_times_s(), run_hand(hand_setup(7), 3600, wandering).peak_times_s());
}

TEST(LiveHand, TrimmedCountsTheCandidatesWhileAPeakIsPending) {
  // A dense rate at a slow speed: candidates fire while the hand is still
  // on its way to a decided peak.
  mg::LiveHandSetup s = hand_setup(4);
  s.params.speed = static_cast<int>(core::Speed::kVerySlow);
  s.peak_dt_s = 0.02;  // w = 3.4 frames: a candidate every few frames
  const mg::LiveHand dense = run_hand(s, 3600, [](Eigen::Index) { return constant(1.0); });
  const mg::GenerationReport r = dense.report();
  EXPECT_GT(r.trimmed, 0);
  EXPECT_EQ(r.candidates, r.peaks + r.trimmed);
  EXPECT_EQ(static_cast<int>(dense.peak_times_s().size()), r.peaks);
  // Peaks are apart by at least two segments (peak -> minimum -> peak).
  for (std::size_t k = 1; k < dense.peak_times_s().size(); ++k)
    EXPECT_GE(dense.peak_times_s()[k] - dense.peak_times_s()[k - 1], 2.0 * r.t_seg_min_s - 1e-12);
  // A sparse rate at a fast speed: every candidate becomes a peak.
  mg::LiveHandSetup f = hand_setup(4);
  f.params.speed = static_cast<int>(core::Speed::kFast);
  const mg::LiveHand sparse = run_hand(f, 3600, [](Eigen::Index) { return constant(0.05); });
  EXPECT_GT(sparse.report().peaks, 0);
  EXPECT_EQ(sparse.report().trimmed, 0);
}

TEST(LiveHand, HoldsEachAxisForAPhrase) {
  // One phrase throughout: one axis choice; a new phrase every frame: a new
  // axis for every peak.
  const mg::LiveHand one = run_hand(hand_setup(2), 3600, wandering, [](Eigen::Index) { return 0; });
  EXPECT_EQ(one.report().axis_changes, 1);
  const mg::LiveHand each =
      run_hand(hand_setup(2), 3600, wandering, [](Eigen::Index i) { return static_cast<int>(i); });
  EXPECT_EQ(each.report().axis_changes, each.report().peaks);
  // Phrases unknown: the axis_hold_s intervals.
  mg::LiveHandSetup s = hand_setup(2);
  s.params.axis_hold_s = 1e6;
  EXPECT_EQ(run_hand(s, 3600, wandering).report().axis_changes, 1);
}

TEST(LiveHand, RestsAtItsCentreWithoutPeaksAndIsRetargetedLikeItsControlPoints) {
  mg::LiveHandSetup s = hand_setup(1);
  const mg::LiveHand still = run_hand(s, 600, [](Eigen::Index) { return constant(0.0); });
  EXPECT_EQ(still.report().candidates, 0);
  EXPECT_EQ(still.position(5.0), s.limits.centre);
  // Retargeting commutes with the generation: k (p - shoulder) + rig shoulder.
  mg::LiveHandSetup r = s;
  r.retarget.rig_arm_length = 0.9;
  r.retarget.performer_shoulder = core::Vec3(0.2, 0.0, 0.0);
  r.retarget.rig_shoulder = core::Vec3(0.25, 0.1, -0.05);
  const mg::LiveHand a = run_hand(s, 3600, wandering), b = run_hand(r, 3600, wandering);
  ASSERT_EQ(a.peak_times_s(), b.peak_times_s());
  const double k = 0.9 / 0.6;
  for (double t = 0.0; t < 60.0; t += 0.05) {
    const core::Vec3 expected = r.retarget.rig_shoulder + k * (a.position(t) - r.retarget.performer_shoulder);
    ASSERT_LT((b.position(t) - expected).norm(), 1e-12) << t;
  }
}

TEST(LiveHand, ErrorsNameTheField) {
  auto setup_field = [](const std::function<void(mg::LiveHandSetup&)>& edit) {
    mg::LiveHandSetup s = hand_setup();
    edit(s);
    return error_field([&] { mg::LiveHand h(s); });
  };
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.hand = 2; }), "hand");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.limits.v_max = 0.0; }), "limits.v_max");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.limits.a_max = NAN; }), "limits.a_max");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.limits.depth_sd_rad = -1.0; }), "limits.depth_sd_rad");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.retarget.rig_arm_length = -1.0; }), "retarget.rig_arm_length");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.peak_dt_s = 0.0; }), "peak_dt_s");
  EXPECT_EQ(setup_field([](mg::LiveHandSetup& s) { s.params.fps = -1.0; }), "GenerateParams.fps");
  mg::LiveHand h(hand_setup());
  mg::FramePrediction p = constant(0.5);
  p.mu_v = NAN;
  EXPECT_EQ(error_field([&] { h.step(p); }), "prediction.mu_v");
  EXPECT_EQ(h.frames(), 0);
}
