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
#include "midimotion/generate/bvh_arms.h"
#include "midimotion/generate/model_generation.h"
#include "midimotion/generate/quartic.h"
#include "midimotion/music/causal_features.h"
#include "test_util.h"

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

// The field the error `f` throws names.
std::string error_field(const std::function<void()>& f) { return midimotion::testing::thrown_error(f).where().field; }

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

// ---- LiveDance and causal_run ---------------------------------------------

namespace {

// A model with random networks (the causal fidelity inputs), both hands trained.
midimotion::learn::Model made_up_model(std::uint64_t seed = 3) {
  namespace ml = midimotion::learn;
  ml::Model m;
  m.music.causal = 1;
  m.music.note_cues = 1;
  m.music.metric_cues = 1;
  m.music.piece_normalise = 1;
  m.learn.preset = 2;
  core::Rng rng(seed);
  for (int h = 0; h < 2; ++h) {
    ml::HandModel& hm = m.hand(h);
    const int ns = ml::spatial_inputs(m.music), nt = ml::temporal_inputs(m.music);
    hm.spatial = ml::Network(ns, 5, 4);
    hm.temporal = ml::Network(nt, 5, 1);
    hm.spatial.initialise(rng);
    hm.temporal.initialise(rng);
    hm.spatial_norm.mean = core::Vector::Zero(ns);
    hm.spatial_norm.scale = core::Vector::Ones(ns);
    hm.temporal_norm.mean = core::Vector::Zero(nt);
    hm.temporal_norm.scale = core::Vector::Constant(nt, 2.0);
    hm.target_scale = Eigen::Vector4d(0.4, 0.05, 0.006, 0.002);
    hm.arm_length = 0.6;
    hm.v_max = 1.2;
    hm.a_max = 14.0;
    hm.centre = core::Vec3(h == 0 ? 0.2 : -0.2, -0.3, 0.25);
    hm.depth_sd_rad = 0.2;
    hm.trained = true;
  }
  return m;
}

// A made-up 12 s track: phrases of arpeggiated chords (their notes 4 ms
// apart) and single notes, louder and softer, with a rest between phrases.
core::NoteArrays made_up_track(std::uint64_t seed = 8) {
  core::Rng rng(seed);
  core::NoteArrays n;
  for (double phrase = 0.3; phrase < 12.0; phrase += 2.6 + rng.uniform()) {
    const int root = 45 + static_cast<int>(rng.below(24));
    double t = phrase;
    for (int k = 0; k < 6; ++k, t += 0.18 + 0.25 * rng.uniform()) {
      const int voices = k % 3 == 0 ? 3 : 1;
      const double hold = 0.08 + 0.5 * rng.uniform();
      const int loud = 40 + static_cast<int>(rng.below(80));
      for (int v = 0; v < voices; ++v) n.push_back(t + 0.004 * v, t + hold, root + 2 * k + 3 * v, loud, 0);
    }
  }
  return n;
}

// The BVH skeleton's rig (body frame Y up, generate/bvh_arms.h) with its
// bones' rotation modes mixed: quaternions and Euler orders.
mg::RigAtRest made_up_rig() {
  mg::RigAtRest rig = mg::bvh_arms_rig({0.62, 0.58});
  const char* modes[7] = {"XYZ", "QUATERNION", "XYZ", "YXZ", "QUATERNION", "ZXY", "XZY"};
  for (int role = 0; role < mg::kRigRoles; ++role) rig.bones[role].rotation_mode = modes[role];
  return rig;
}

core::GenerateParams live_params(std::uint64_t seed = 5) {
  core::GenerateParams p;
  p.fps = 30.0;
  p.speed = 0;
  p.seed = seed;
  return p;
}

// Every value of two results equal within `tol`.
void expect_same_result(const mg::LiveResult& a, const mg::LiveResult& b, double tol) {
  for (int h = 0; h < 2; ++h) {
    ASSERT_EQ(a.positions[h].rows(), b.positions[h].rows());
    EXPECT_LE((a.positions[h] - b.positions[h]).cwiseAbs().maxCoeff(), tol);
    ASSERT_EQ(a.peak_times_s[h].size(), b.peak_times_s[h].size());
    for (std::size_t k = 0; k < a.peak_times_s[h].size(); ++k)
      EXPECT_NEAR(a.peak_times_s[h][k], b.peak_times_s[h][k], tol);
    EXPECT_EQ(a.reports[h].candidates, b.reports[h].candidates);
    EXPECT_EQ(a.reports[h].trimmed, b.reports[h].trimmed);
  }
  ASSERT_EQ(a.rigged, b.rigged);
  for (int k = 0; k < 6 && a.rigged; ++k) {
    ASSERT_EQ(a.bones[k].rows(), b.bones[k].rows());
    ASSERT_EQ(a.bones[k].cols(), b.bones[k].cols());
    EXPECT_LE((a.bones[k] - b.bones[k]).cwiseAbs().maxCoeff(), tol) << mg::rig_role_name(k + 1);
    EXPECT_EQ(a.modes[k], b.modes[k]);
  }
}

struct TimedEvent {
  double t;
  int type;  // 0 on, 1 off
  std::size_t note;
  double given = 0.0;  // the time as given (before a late event is moved)
};

// The notes' events in the order causal_run feeds them.
std::vector<TimedEvent> events_of(const core::NoteArrays& notes) {
  std::vector<TimedEvent> out;
  for (const auto& e : midimotion::music::note_events(notes)) out.push_back({e.time, e.type, e.note});
  return out;
}

void give(mg::LiveDance& d, const core::NoteArrays& notes, const TimedEvent& e, double t) {
  if (e.type == 0) {
    d.note_on(t, notes.pitch[e.note], notes.velocity[e.note]);
  } else {
    d.note_off(t, notes.pitch[e.note]);
  }
}

}  // namespace

TEST(LiveDance, FedEventByEventWithAdvanceEqualsCausalRunOnTheSameNotes) {
  const auto model = made_up_model();
  const auto notes = made_up_track();
  const mg::RigAtRest rig = made_up_rig();
  const mg::LiveResult offline = mg::causal_run(model, notes, live_params(), -1, 0, nullptr, &rig);
  ASSERT_GT(offline.positions[0].rows(), 300);
  EXPECT_GT(offline.reports[0].peaks + offline.reports[1].peaks, 5);
  // A live loop: every few milliseconds the events heard since the last
  // tick, then the frames up to the tick.
  mg::LiveDance live(model, live_params(), 0, notes.meter, &rig);
  const auto events = events_of(notes);
  core::Rng rng(12);
  std::size_t next = 0;
  const double end_s = static_cast<double>(offline.positions[0].rows() - 1) / 30.0;
  for (double tick = 0.0; tick < end_s; tick += 0.005 + 0.05 * rng.uniform()) {
    for (; next < events.size() && events[next].t <= tick; ++next) give(live, notes, events[next], events[next].t);
    live.advance(tick);
  }
  for (; next < events.size(); ++next) give(live, notes, events[next], events[next].t);
  live.advance(end_s);
  EXPECT_EQ(live.late(), 0);
  expect_same_result(live.result(), offline, 1e-12);
}

TEST(LiveDance, LateEventsAreMovedJustAfterTheLastFrameAndCounted) {
  const auto model = made_up_model();
  const auto notes = made_up_track(9);
  const mg::RigAtRest rig = made_up_rig();
  // Events given only after the frames up to each tick: those of the
  // frames computed since are late.
  mg::LiveDance live(model, live_params(), 0, notes.meter, &rig);
  const auto events = events_of(notes);
  std::vector<double> moved_on(notes.size()), moved_off(notes.size());
  std::size_t next = 0;
  int late = 0;
  double last = 0.0;
  const double end_s = 13.5;
  for (double tick = 0.0; tick < end_s; tick += 0.1) {
    live.advance(tick);
    std::vector<TimedEvent> now;
    const double after = std::nextafter(live.time_s(), INFINITY);
    for (; next < events.size() && events[next].t <= tick; ++next) {
      TimedEvent e = events[next];
      e.given = e.t;
      e.t = std::max({e.t, after, last});
      last = e.t;
      late += e.t != events[next].t ? 1 : 0;
      now.push_back(e);
    }
    // At equal moved times, the order causal_run uses (ons, then pitch).
    std::stable_sort(now.begin(), now.end(), [&](const TimedEvent& a, const TimedEvent& b) {
      if (a.t != b.t) return a.t < b.t;
      if (a.type != b.type) return a.type < b.type;
      return notes.pitch[a.note] < notes.pitch[b.note];
    });
    for (const TimedEvent& e : now) {
      give(live, notes, e, e.given);
      (e.type == 0 ? moved_on : moved_off)[e.note] = e.t;
    }
  }
  ASSERT_EQ(next, events.size());
  live.advance(end_s);
  EXPECT_GT(late, 10);
  EXPECT_EQ(live.late(), late);
  EXPECT_EQ(live.result().late, late);
  core::NoteArrays moved;
  for (std::size_t i = 0; i < notes.size(); ++i)
    moved.push_back(moved_on[i], moved_off[i], notes.pitch[i], notes.velocity[i], 0);
  const Eigen::Index frames = live.frames();
  expect_same_result(live.result(), mg::causal_run(model, moved, live_params(), frames, 0, nullptr, &rig), 1e-12);
}

TEST(LiveDance, NoFrameDependsOnNotesAfterItsTime) {
  // The notes as known at time T (later onsets gone, later offsets not yet
  // heard) give the same frames up to T, bones included.
  const auto model = made_up_model();
  const auto notes = made_up_track();
  const mg::RigAtRest rig = made_up_rig();
  const mg::LiveResult whole = mg::causal_run(model, notes, live_params(), -1, 0, nullptr, &rig);
  for (double T : {2.0, 5.55, 9.0}) {
    core::NoteArrays known;
    for (std::size_t i = 0; i < notes.size(); ++i)
      if (notes.onset_s[i] <= T)
        known.push_back(notes.onset_s[i], notes.offset_s[i] <= T ? notes.offset_s[i] : T + 100.0, notes.pitch[i],
                        notes.velocity[i], 0);
    const Eigen::Index upto = static_cast<Eigen::Index>(std::floor(T * 30.0)) + 1;
    const mg::LiveResult part = mg::causal_run(model, known, live_params(), upto, 0, nullptr, &rig);
    for (int h = 0; h < 2; ++h) EXPECT_EQ(part.positions[h], whole.positions[h].topRows(upto)) << "T " << T;
    for (int k = 0; k < 6; ++k) EXPECT_EQ(part.bones[k], whole.bones[k].topRows(upto)) << "T " << T;
  }
}

TEST(LiveDance, FeedTakesNoteOnsOffsAndZeroVelocityOnsAsOffs) {
  const auto model = made_up_model();
  std::vector<midimotion::capture::MidiMessage> messages = {
      {0.5, 0x90, 60, 100}, {0.5, 0x91, 64, 90}, {0.7, 0xB0, 64, 127},  // a control change: ignored
      {0.9, 0x80, 60, 0},   {1.1, 0x91, 64, 0},  {1.5, 0x90, 67, 80}};
  mg::LiveDance fed(model, live_params());
  EXPECT_EQ(fed.feed(messages), 0);
  fed.advance(3.0);
  mg::LiveDance called(model, live_params());
  called.note_on(0.5, 60, 100);
  called.note_on(0.5, 64, 90);
  called.note_off(0.9, 60);
  called.note_off(1.1, 64);
  called.note_on(1.5, 67, 80);
  called.advance(3.0);
  expect_same_result(fed.result(), called.result(), 0.0);
  // The same messages again, now behind the computed frames: all late.
  EXPECT_EQ(fed.feed({{1.0, 0x90, 62, 70}, {2.0, 0x80, 62, 0}}), 2);
  EXPECT_EQ(fed.late(), 2);
  // Before any frame, only a time before 0 is late (moved to 0); one
  // before the previous event is moved to its time.
  mg::LiveDance fresh(model, live_params());
  EXPECT_TRUE(fresh.note_on(-0.5, 60, 90));
  EXPECT_FALSE(fresh.note_on(0.0, 62, 90));
  EXPECT_FALSE(fresh.note_on(0.4, 64, 90));
  EXPECT_TRUE(fresh.note_off(0.2, 60));
  EXPECT_EQ(fresh.late(), 2);
  mg::LiveDance same(model, live_params());
  for (int pitch : {60, 62, 64}) same.note_on(pitch == 64 ? 0.4 : 0.0, pitch, 90);
  same.note_off(0.4, 60);
  fresh.advance(2.0);
  same.advance(2.0);
  expect_same_result(fresh.result(), same.result(), 0.0);
}

TEST(LiveDance, AHandNotTrainedRestsAtItsCentre) {
  auto model = made_up_model();
  model.right.trained = false;
  model.left.v_max = 0.0;  // a performer who never moved that hand
  const auto notes = made_up_track();
  const mg::LiveResult r = mg::causal_run(model, notes, live_params());
  for (int h = 0; h < 2; ++h) {
    EXPECT_FALSE(r.trained[h]);
    for (Eigen::Index i = 0; i < r.positions[h].rows(); ++i)
      ASSERT_EQ(r.positions[h].row(i), model.hand(h).centre.transpose());
    EXPECT_TRUE(r.peak_times_s[h].empty());
  }
  // On a rig the centre is scaled to the rig's arm (upper arm + forearm).
  const mg::RigAtRest rig = made_up_rig();
  const mg::LiveResult on_rig = mg::causal_run(model, notes, live_params(), 10, 0, nullptr, &rig);
  const double k = mg::rig_arms(rig).arm_length[1] / model.right.arm_length;
  EXPECT_LT((on_rig.positions[1].row(9) - k * model.right.centre.transpose()).norm(), 1e-12);
}

TEST(LiveDance, BonesEqualTheOfflineSolveOfTheSameTargets) {
  // Frame i's bones come from [p(i-1), p(i), p(i+1)] with the elbow side
  // carried in: the solve of the whole take gives the same rotations (but
  // at its last frame, whose roll is one-sided offline).
  const auto model = made_up_model();
  const mg::RigAtRest rig = made_up_rig();
  const mg::LiveResult r = mg::causal_run(model, made_up_track(), live_params(), -1, 0, nullptr, &rig);
  const mg::RigArms arms = mg::rig_arms(rig);
  const Eigen::Index n = r.positions[0].rows();
  for (int side = 0; side < 2; ++side) {
    mg::ArmSolveOptions opt = mg::arm_solve_options(rig, side, live_params());
    const mg::ArmSolution s = mg::solve_arm(arms.arm[side], mg::body_to_armature(r.positions[side], arms.body),
                                            mg::held_parent_pose(arms, side, n), opt);
    for (int b = 0; b < 3; ++b) {
      const int k = mg::arm_role(side, b) - 1;
      const core::RowMatrix& offline = r.modes[k] == "QUATERNION" ? s.quaternion[b] : s.euler[b];
      const auto diff = (r.bones[k].topRows(n - 1) - offline.topRows(n - 1)).cwiseAbs().maxCoeff();
      EXPECT_LE(diff, 1e-12) << mg::rig_role_name(k + 1);
      const double range = (r.bones[k].colwise().maxCoeff() - r.bones[k].colwise().minCoeff()).maxCoeff();
      EXPECT_GT(range, 0.01) << mg::rig_role_name(k + 1) << " hardly moves";
    }
  }
}

TEST(LiveDance, TheSameSeedGivesTheSameDanceAnotherSeedAnother) {
  const auto model = made_up_model();
  const auto notes = made_up_track();
  const auto a = mg::causal_run(model, notes, live_params(5)), b = mg::causal_run(model, notes, live_params(5));
  expect_same_result(a, b, 0.0);
  const auto c = mg::causal_run(model, notes, live_params(6));
  EXPECT_NE(a.peak_times_s[0], c.peak_times_s[0]);
}

TEST(LiveDance, ErrorsNameTheField) {
  const auto model = made_up_model();
  mg::LiveDance d(model, live_params());
  EXPECT_EQ(error_field([&] { d.note_on(0.5, 200, 90); }), "pitch");
  EXPECT_EQ(error_field([&] { d.note_on(0.5, 60, 0); }), "velocity");
  EXPECT_EQ(error_field([&] { d.note_on(NAN, 60, 90); }), "t_s");
  EXPECT_EQ(error_field([&] { d.note_off(INFINITY, 60); }), "t_s");
  EXPECT_EQ(error_field([&] { d.advance(NAN); }), "t_s");
  EXPECT_EQ(error_field([&] { d.advance(1e12); }), "t_s");
  EXPECT_EQ(d.frames(), 0);
  EXPECT_EQ(error_field([&] { d.bone(1, 0); }), "rig");
  EXPECT_EQ(error_field([&] { d.position(0, 0); }), "frame");
  core::GenerateParams bad = live_params();
  bad.fps = 0.0;
  EXPECT_EQ(error_field([&] { mg::LiveDance x(model, bad); }), "GenerateParams.fps");
  auto onsets = model;
  onsets.learn.peak_rows = 1;  // its peak(t) needs the whole file's onsets
  EXPECT_EQ(error_field([&] { mg::LiveDance x(onsets, live_params()); }), "model.learn.peak_rows");
  EXPECT_EQ(error_field([&] { mg::causal_run(model, made_up_track(), live_params(), -2); }), "frames");
  core::NoteArrays reversed;
  reversed.push_back(2.0, 1.0, 60, 90, 0);
  EXPECT_EQ(error_field([&] { mg::causal_run(model, reversed, live_params()); }), "notes[0]");
  mg::RigAtRest rig = made_up_rig();
  rig.bones[mg::kLeftHand].rotation_mode = "AXIS_ANGLE";
  EXPECT_EQ(error_field([&] { mg::LiveDance x(model, live_params(), 0, {}, &rig); }), "left_hand.rotation_mode");
}

TEST(LiveDance, ACausalModelGeneratesAsTheFidelityPreset) {
  core::GenerateParams p;  // every field "as the model's preset"
  const core::GenerateParams causal = mg::params_for_preset(p, 2), fidelity = mg::params_for_preset(p, 1);
  EXPECT_EQ(causal.peak_sampling, 1);
  EXPECT_EQ(causal.amplitude_sampling, fidelity.amplitude_sampling);
  EXPECT_EQ(causal.peak_power, 2.0);
  EXPECT_EQ(causal.depth, 1);
  EXPECT_EQ(causal.swing, 1);
  EXPECT_EQ(causal.trim_profile, 1);
  EXPECT_EQ(causal.peak_threshold, mg::kFidelityPeakThreshold);
  EXPECT_EQ(fidelity.peak_threshold, 0.3);
  const core::GenerateParams thesis = mg::params_for_preset(p, 0);
  EXPECT_EQ(thesis.peak_threshold, 0.0);
  EXPECT_EQ(thesis.peak_power, 1.0);
  EXPECT_EQ(thesis.swing, 0);
  EXPECT_EQ(thesis.trim_profile, 0);
  EXPECT_TRUE(mg::generates_like_fidelity(2));
  EXPECT_FALSE(mg::generates_like_fidelity(0));
  // generate_motion: a causal model moves as the same model marked fidelity.
  auto model = made_up_model();
  const auto notes = made_up_track();
  const auto features = midimotion::music::extract_features(notes, 0, model.music, 30.0, -1);
  const auto as_causal = mg::generate_motion(model, features, live_params());
  model.learn.preset = 1;
  const auto as_fidelity = mg::generate_motion(model, features, live_params());
  EXPECT_EQ(as_causal.take.left, as_fidelity.take.left);
  EXPECT_EQ(as_causal.take.right, as_fidelity.take.right);
  model.learn.preset = 2;
  EXPECT_NO_THROW(model.learn.validate());
  model.learn.preset = 3;
  EXPECT_EQ(error_field([&] { model.learn.validate(); }), "LearnParams.preset");
}

TEST(LiveHand, SwingAlternatesTheAxisEndsThroughTheCentre) {
  mg::LiveHandSetup s = hand_setup(5);
  s.params.swing = 1;
  s.params.amplitude_sampling = 1;  // every peak at m + sqrt(v) = 0.25 m
  s.params.axis_hold_s = 1e6;       // one held axis
  const mg::LiveHand h = run_hand(s, 3600, [](Eigen::Index) { return constant(0.3); });
  ASSERT_GT(h.report().peaks, 6);
  EXPECT_EQ(h.report().minima_centre, h.report().peaks);  // after every peak, the centre
  const core::Positions cp = h.control_points();
  std::vector<core::Vec3> peaks;  // the points m + sqrt(v) = 0.25 m from the centre
  for (Eigen::Index i = 0; i < cp.rows(); ++i) {
    const core::Vec3 off = cp.row(i).transpose() - s.limits.centre;
    if (off.norm() > 0.2) peaks.push_back(off);
    else EXPECT_NEAR(off.norm(), 0.0, 1e-12) << "point " << i;  // every other point is the centre
  }
  ASSERT_EQ(static_cast<int>(peaks.size()), h.report().peaks);
  for (std::size_t k = 1; k < peaks.size(); ++k)
    EXPECT_LT(peaks[k].normalized().dot(peaks[k - 1].normalized()), -std::cos(30.0 * core::kPi / 180.0)) << k;
}
