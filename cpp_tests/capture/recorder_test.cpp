// The recorder with the fake performer on a simulated clock: long takes run in
// well under a second of real time through exactly the live code path.
#include "midimotion/capture/recorder.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <ctime>
#include <thread>

using namespace midimotion;
using namespace midimotion::capture;

namespace {

// Runs a recorder until its source ends or disconnects, polling like a UI timer.
std::uint64_t run_to_end(Recorder& rec, std::vector<Sample>* polled = nullptr) {
  std::uint64_t n = 0;
  std::vector<Sample> buf;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (rec.running() && std::chrono::steady_clock::now() < deadline) {
    buf.clear();
    n += rec.poll(buf);
    if (polled) polled->insert(polled->end(), buf.begin(), buf.end());
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  buf.clear();
  n += rec.poll(buf);
  if (polled) polled->insert(polled->end(), buf.begin(), buf.end());
  rec.stop();
  return n;
}

io::TrackerCalibration truth_calibration(const FakeOptions& o) {
  // Shoulders and rest poses straight from the fake's script.
  const double t_sh = 0.5 * o.shoulders_s, t_rest = o.shoulders_s + 0.5 * o.rest_s;
  return calibrate(fake_truth(o, 0, t_sh).position, fake_truth(o, 1, t_sh).position,
                   fake_truth(o, 0, t_rest).position, fake_truth(o, 1, t_rest).position);
}

}  // namespace

TEST(Recorder, TenSimulatedMinutesAt240HzLoseNothing) {
  auto clock = std::make_shared<SimulatedClock>(100.0);
  FakeOptions o;
  o.rate_hz = 240;
  o.duration_s = 600;
  RecorderOptions ro;
  ro.ring_capacity = 1 << 12;
  Recorder rec(make_fake_device(o, clock), clock, ro);
  // CPU time of the process (both threads): wall time depends on the machine's load.
  const std::clock_t cpu0 = std::clock();
  rec.start();
  const std::uint64_t polled = run_to_end(rec);
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const RecorderStatus st = rec.status();
  EXPECT_EQ(st.state, "ended");
  ASSERT_EQ(st.samples_per_sensor.size(), 2u);
  EXPECT_EQ(st.samples_per_sensor[0], 144000u);
  EXPECT_EQ(st.samples_per_sensor[1], 144000u);
  EXPECT_EQ(st.dropped, 0u);
  EXPECT_EQ(st.duplicates, 0u);
  // The live view got every sample it had room for; the rest is counted.
  EXPECT_EQ(polled + st.live_overruns, 288000u);
  EXPECT_NEAR(st.measured_rate_hz, 240.0, 1e-6);
  EXPECT_DOUBLE_EQ(st.first_time_s, 100.0);
  EXPECT_LT(cpu, 10.0);
  RecordProperty("cpu_seconds", std::to_string(cpu));

  rec.set_calibration(truth_calibration(o));
  const double music_start = 102.0;
  const CapturedTake t = rec.take(60.0, music_start);
  EXPECT_EQ(t.take.frames(), 36000);
  EXPECT_DOUBLE_EQ(t.first_time_s, 100.0);
  EXPECT_DOUBLE_EQ(t.offset_s, 2.0);
  EXPECT_NEAR(t.take.left_arm_length, 0.6, 1e-9);
  EXPECT_NEAR(t.take.right_arm_length, 0.6, 1e-9);
  // Body-frame positions match the fake performer's script (1 mm Hydra quantisation).
  for (Eigen::Index i : {Eigen::Index(0), Eigen::Index(61), Eigen::Index(240), Eigen::Index(35999)}) {
    const double tt = i / 60.0;
    const core::Vec3 truth = to_body(rec.calibration(), fake_truth(o, 0, tt).position);
    EXPECT_LE((t.take.left.row(i).transpose() - truth).norm(), 0.002) << "frame " << i;
  }
  // Shoulder pose: the left hand is at the left shoulder, +0.2 m on body x.
  EXPECT_NEAR(t.take.left(0, 0), 0.2, 0.001);
  EXPECT_NEAR(t.take.right(0, 0), -0.2, 0.001);
}

TEST(Recorder, SkippedAndDuplicatedHydraFramesAreDetected) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeOptions o;
  o.duration_s = 30;
  o.skip_frames = {100, 101, 5000};
  o.duplicate_frames = {2000, 3000};
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  run_to_end(rec);
  const auto st = rec.status();
  EXPECT_EQ(st.dropped, 6u);     // 3 frames x 2 sensors
  EXPECT_EQ(st.duplicates, 4u);  // 2 frames x 2 sensors, removed from the take
  EXPECT_EQ(st.samples_per_sensor[0], 30u * 240u - 3u);
  bool warned = false;
  for (const auto& w : st.warnings) warned |= w.message.find("6 frames were lost") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Recorder, TimingDetectsDropsWithoutSequenceNumbers) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeOptions o;
  o.layout = "isotrak2";
  o.rate_hz = 30;
  o.duration_s = 20;
  o.chunk_bytes = 9;  // records split across reads
  o.skip_frames = {50, 300, 301};
  o.duplicate_frames = {70};
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  run_to_end(rec);
  const auto st = rec.status();
  EXPECT_EQ(st.dropped, 6u);
  EXPECT_EQ(st.duplicates, 2u);
  EXPECT_EQ(st.samples_per_sensor[1], 600u - 3u);
}

TEST(Recorder, DisconnectionKeepsTheTakeSoFar) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeOptions o;
  o.disconnect_at_s = 5.0;
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  run_to_end(rec);
  const auto st = rec.status();
  EXPECT_EQ(st.state, "disconnected");
  EXPECT_NE(st.message.find("disconnected"), std::string::npos);
  ASSERT_FALSE(st.warnings.empty());
  EXPECT_NE(st.warnings[0].message.find("kept"), std::string::npos);
  EXPECT_EQ(st.samples_per_sensor[0], 1200u);
  const auto t = rec.take(60.0, 0.0);
  EXPECT_EQ(t.take.frames(), 300);  // 0 .. 1199/240 s at 60 fps
  // The raw recording marks the disconnection.
  const auto raw = rec.raw_recording();
  ASSERT_FALSE(raw.chunks.empty());
  EXPECT_EQ(raw.chunks.back().kind, io::RawChunk::kEvent);
}

TEST(Recorder, ReplayOfTheRawRecordingGivesTheSameTake) {
  for (const char* layout : {"hydra", "fastrak", "isotrak2"}) {
    auto clock = std::make_shared<SimulatedClock>(10.0);
    FakeOptions o;
    o.layout = layout;
    o.rate_hz = std::string(layout) == "hydra" ? 240 : 60;
    o.duration_s = 20;
    o.chunk_bytes = 7;
    o.skip_frames = {400};
    Recorder rec(make_fake_device(o, clock), clock);
    rec.start();
    run_to_end(rec);
    rec.set_calibration(truth_calibration(o));
    const CapturedTake live = rec.take(60.0, 12.5);
    // Through a file's bytes and back, then decoded offline.
    io::RawRecording raw = rec.raw_recording();
    const auto bytes = io::serialise_raw_recording(raw);
    const io::RawRecording back = io::parse_raw_recording(bytes.data(), bytes.size(), "take.mmraw");
    ASSERT_TRUE(back.calibration.valid);
    const auto samples = decode_raw_recording(back);
    const CapturedTake offline = build_take(samples, back.calibration, 60.0, 12.5);
    ASSERT_EQ(offline.take.frames(), live.take.frames()) << layout;
    EXPECT_EQ(offline.take.left, live.take.left) << layout;
    EXPECT_EQ(offline.take.right, live.take.right) << layout;
    EXPECT_EQ(offline.offset_s, live.offset_s);
    // Replayed "as if live" through the recorder.
    auto clock2 = std::make_shared<SimulatedClock>(10.0);
    ReplayOptions ropt;
    ropt.keep_times = true;
    Recorder again(make_replay_device(back, ropt, clock2), clock2);
    again.start();
    run_to_end(again);
    again.set_calibration(back.calibration);
    const CapturedTake replayed = again.take(60.0, 12.5);
    EXPECT_EQ(replayed.take.left, live.take.left) << layout;
    EXPECT_EQ(again.status().dropped, rec.status().dropped) << layout;
  }
}

// A simulated clock whose sleeps wait until the test lets time reach them.
class GatedClock : public Clock {
 public:
  double now() const override { return now_.load(); }
  void sleep_until(double t) override {
    while (t > limit_.load()) std::this_thread::sleep_for(std::chrono::microseconds(50));
    double cur = now_.load();
    while (cur < t && !now_.compare_exchange_weak(cur, t)) {
    }
  }
  void open_until(double t) { limit_ = t; }

 private:
  std::atomic<double> now_{0.0}, limit_{0.0};
};

TEST(Recorder, ClearStartsANewTakeAndReplaysStillMatch) {
  auto clock = std::make_shared<GatedClock>();
  FakeOptions o;
  o.duration_s = 10;
  o.realtime = true;
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  // Let 3 simulated seconds pass, then begin the take.
  clock->open_until(3.0);
  while (rec.status().last_time_s < 3.0) std::this_thread::sleep_for(std::chrono::microseconds(100));
  rec.clear();
  clock->open_until(1e9);
  run_to_end(rec);
  const auto samples = rec.samples();
  ASSERT_FALSE(samples.empty());
  EXPECT_GE(samples.front().time_s, 3.0);
  const auto raw = rec.raw_recording();
  ASSERT_TRUE(raw.metadata.count("decoder_state"));
  const auto offline = decode_raw_recording(raw);
  ASSERT_EQ(offline.size(), samples.size());
  EXPECT_EQ(offline.back().position, samples.back().position);
}

TEST(Recorder, RecentMeanAndCalibrationFromThePoses) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeOptions o;
  o.duration_s = 0.9;  // still in the shoulders pose
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  run_to_end(rec);
  const auto m = rec.recent_mean(0.5);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0].x(), -0.2, 0.001);
  EXPECT_NEAR(m[1].x(), 0.2, 0.001);
  EXPECT_NEAR(m[0].y(), 0.5, 0.001);
}

TEST(Calibration, BodyFrameFromShouldersAndRest) {
  FakeOptions o;
  const auto c = truth_calibration(o);
  ASSERT_TRUE(c.valid);
  // The fake faces the base: body x = -tracker x, y = y, z = -z.
  EXPECT_NEAR((c.rotation - core::Vec3(-1, 1, -1).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((c.origin - core::Vec3(0, 0.5, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.left_arm_length, 0.6, 1e-12);
  const core::Vec3 ls = to_body(c, core::Vec3(-0.2, 0.5, 1.0));
  EXPECT_NEAR((ls - core::Vec3(0.2, 0, 0)).norm(), 0.0, 1e-12);
  // A point in front of the performer (towards the base, tracker -z) is +z.
  EXPECT_GT(to_body(c, core::Vec3(0, 0.5, 0.5)).z(), 0.0);
  // Invariance: moving and turning the tracker does not change body coordinates.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, core::Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const core::Vec3 shift(1, -2, 0.5);
  auto moved = [&](const core::Vec3& p) { return core::Vec3(turn * p + shift); };
  const auto c2 = calibrate(moved(c.left_shoulder), moved(c.right_shoulder),
                            moved(c.left_shoulder + core::Vec3(0.05, -0.6, 0.0)),
                            moved(c.right_shoulder + core::Vec3(-0.05, -0.6, 0.0)));
  const auto c1 = calibrate(c.left_shoulder, c.right_shoulder, c.left_shoulder + core::Vec3(0.05, -0.6, 0.0),
                            c.right_shoulder + core::Vec3(-0.05, -0.6, 0.0));
  const core::Vec3 hand(0.1, 0.3, 0.6);
  EXPECT_NEAR((to_body(c1, hand) - to_body(c2, moved(hand))).norm(), 0.0, 1e-12);
}

TEST(Calibration, DegeneratePosesNameTheStep) {
  try {
    calibrate(core::Vec3(0, 0, 0), core::Vec3(0.05, 0, 0), core::Vec3(0, -0.6, 0), core::Vec3(0.05, -0.6, 0));
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "shoulders");
  }
  try {
    calibrate(core::Vec3(-0.2, 0, 0), core::Vec3(0.2, 0, 0), core::Vec3(-0.8, 0, 0), core::Vec3(0.8, 0, 0));
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "rest");
  }
}

TEST(FrameChecker, CounterWrapIsNotADrop) {
  FrameChecker c(250.0, true);
  Sample s;
  for (int k = 250; k < 262; ++k) {
    s.sequence = k % 256;
    s.time_s = k / 250.0;
    EXPECT_TRUE(c.accept(s));
  }
  EXPECT_EQ(c.dropped(), 0u);
  s.sequence = 10;  // 5 missing (6..9 after 5)
  s.time_s = 266 / 250.0;
  c.accept(s);
  EXPECT_EQ(c.dropped(), 4u);
  // A silence longer than the counter's cycle is measured by time.
  s.sequence = 10 + 1;
  s.time_s += 600 / 250.0;
  c.accept(s);
  EXPECT_EQ(c.dropped(), 4u + 599u);
}

TEST(FrameChecker, BurstsAfterAStallAreNotDrops) {
  FrameChecker c(60.0, false);
  Sample s;
  double t = 0;
  for (int k = 0; k < 10; ++k, t += 1 / 60.0) {
    s.time_s = t;
    s.position.x() = k;
    c.accept(s);
  }
  // A 3-period stall, then the late records arrive together.
  t += 2 / 60.0;
  for (int k = 0; k < 3; ++k) {
    s.time_s = t;
    s.position.x() += 1;
    c.accept(s);
  }
  EXPECT_EQ(c.dropped(), 0u);
}

TEST(FakeDevice, ValidatesItsOptions) {
  FakeOptions o;
  o.layout = "liberty";
  EXPECT_THROW(make_fake_device(o, std::make_shared<SimulatedClock>()), core::Error);
  o.layout = "hydra";
  o.rate_hz = 0;
  EXPECT_THROW(make_fake_device(o, std::make_shared<SimulatedClock>()), core::Error);
}

TEST(Hardware, OpeningAbsentDevicesFailsCleanly) {
  try {
    open_polhemus("fastrak", "/nonexistent/ttyUSB9", {}, nullptr);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kDevice);
    EXPECT_EQ(e.where().path, "/nonexistent/ttyUSB9");
  }
  const Enumeration en = enumerate_devices();
  EXPECT_FALSE(en.message.empty());
}

TEST(Recorder, ForgettingOldHistoryKeepsTheRecentPastConsistent) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeOptions o;
  o.duration_s = 30;
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  run_to_end(rec);
  rec.forget_older_than(5.0);
  const auto st = rec.status();
  EXPECT_EQ(st.samples_per_sensor[0], 5u * 240u + 1u);  // (last - 5 s) .. last, both ends in
  EXPECT_EQ(st.samples, 2u * (5u * 240u + 1u));
  const auto samples = rec.samples();
  const auto offline = decode_raw_recording(rec.raw_recording());
  ASSERT_EQ(offline.size(), samples.size());
  EXPECT_EQ(offline.front().position, samples.front().position);
  EXPECT_EQ(offline.back().time_s, samples.back().time_s);
}

namespace {

// A clock that fails (as an allocation does when memory runs out) once the
// recorder asks it for the time of the take's end.
class FailingClock : public Clock {
 public:
  explicit FailingClock(std::shared_ptr<SimulatedClock> inner) : inner_(std::move(inner)) {}
  double now() const override {
    if (armed) throw std::bad_alloc();
    return inner_->now();
  }
  void sleep_until(double t) override { inner_->sleep_until(t); }
  std::atomic<bool> armed{false};

 private:
  std::shared_ptr<SimulatedClock> inner_;
};

}  // namespace

// Anything thrown on the recorder's thread used to reach std::terminate
// (Blender died with SIGABRT): the thread stops, keeps the take so far and
// reports the failure through status().
TEST(Recorder, AFailureOnTheThreadStopsItAndKeepsTheTake) {
  auto sim = std::make_shared<SimulatedClock>(0.0);
  auto failing = std::make_shared<FailingClock>(sim);
  FakeOptions o;
  o.rate_hz = 120;
  o.duration_s = 3;
  Recorder rec(make_fake_device(o, sim), failing);
  failing->armed = true;  // the fake's end is where the recorder asks its clock
  rec.start();
  run_to_end(rec);
  const RecorderStatus st = rec.status();
  EXPECT_EQ(st.state, "failed");
  EXPECT_NE(st.message.find("bad_alloc"), std::string::npos) << st.message;
  EXPECT_GE(st.samples, 2u * 3 * 120 - 4);
  ASSERT_FALSE(st.warnings.empty());
  EXPECT_NE(st.warnings.back().message.find("kept"), std::string::npos);
  EXPECT_EQ(rec.samples().size(), st.samples);
}

// An endless source (capture fake --seconds 1e9) stops at the duration limit
// instead of filling memory.
TEST(Recorder, AnEndlessSourceStopsAtTheDurationLimit) {
  auto clock = std::make_shared<SimulatedClock>(0.0);
  FakeOptions o;
  o.rate_hz = 100;
  o.duration_s = 0;  // endless
  RecorderOptions ro;
  ro.max_duration_s = 5.0;
  Recorder rec(make_fake_device(o, clock), clock, ro);
  rec.start();
  run_to_end(rec);
  const RecorderStatus st = rec.status();
  EXPECT_EQ(st.state, "failed");
  EXPECT_NE(st.message.find("limit of 5 s"), std::string::npos) << st.message;
  ASSERT_EQ(st.samples_per_sensor.size(), 2u);
  EXPECT_NEAR(static_cast<double>(st.samples_per_sensor[0]), 500.0, 20.0);
  EXPECT_GT(rec.take(60.0, 0.0).take.frames(), 290);
  // The limit itself is bounded by the policy.
  ro.max_duration_s = 1e9;
  EXPECT_THROW(ro.validate(), core::Error);
  o.duration_s = 1e9;
  EXPECT_THROW(o.validate(), core::Error);
}

TEST(FrameChecker, HugeTimeGapsSaturateInsteadOfOverflowing) {
  FrameChecker seq(240.0, true);
  Sample s;
  s.sequence = 0;
  s.time_s = 0.0;
  EXPECT_TRUE(seq.accept(s));
  s.sequence = 1;
  s.time_s = 1e300;  // llround(1e300 * 240) - 1 was undefined
  EXPECT_TRUE(seq.accept(s));
  EXPECT_EQ(seq.dropped(), static_cast<std::uint64_t>(core::kMaxFrames - 1));
  FrameChecker timed(240.0, false);
  s.sequence = -1;
  s.time_s = 0.0;
  EXPECT_TRUE(timed.accept(s));
  s.time_s = 1e300;
  s.position.x() = 1.0;
  EXPECT_TRUE(timed.accept(s));
  EXPECT_EQ(timed.dropped(), static_cast<std::uint64_t>(core::kMaxFrames - 1));
}
