// The offline take of a raw recording against build_take of its decoded
// samples, with the span from the metadata or the caller; and the small
// capture helpers the bindings call (tracker by kind, points to the body
// frame, fake truth over times, MIDI messages from columns).
#include "midimotion/capture/raw_take.h"

#include <gtest/gtest.h>

#include <thread>

#include "midimotion/capture/calibration.h"
#include "midimotion/capture/midi_input.h"
#include "midimotion/capture/open_tracker.h"
#include "midimotion/core/error.h"

using namespace midimotion;
using namespace midimotion::capture;

namespace {

// A short fake performance recorded on a simulated clock, calibrated from the
// fake's exact poses.
io::RawRecording fake_recording(FakeOptions& o) {
  auto clock = std::make_shared<SimulatedClock>(10.0);
  o.rate_hz = 120;
  o.duration_s = 4;
  Recorder rec(make_fake_device(o, clock), clock);
  rec.start();
  while (rec.running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  rec.stop();
  const double t_sh = 0.5 * o.shoulders_s, t_rest = o.shoulders_s + 0.5 * o.rest_s;
  rec.set_calibration(calibrate(fake_truth(o, 0, t_sh).position, fake_truth(o, 1, t_sh).position,
                                fake_truth(o, 0, t_rest).position, fake_truth(o, 1, t_rest).position));
  return rec.raw_recording();
}

TEST(RawTake, EqualsBuildTakeOfTheDecodedSamplesWithTheMetadataSpan) {
  FakeOptions o;
  io::RawRecording rec = fake_recording(o);
  rec.metadata["music_start_s"] = "11.5";
  rec.metadata["take_start_s"] = "11";
  rec.metadata["take_end_s"] = "13";
  const CapturedTake t = take_from_raw_recording(rec, 60.0);
  const CapturedTake ref = build_take(decode_raw_recording(rec), rec.calibration, 60.0, 11.5, 11.0, 13.0,
                                      rec.device_name.empty() ? rec.device_kind : rec.device_name);
  EXPECT_EQ(t.take.left, ref.take.left);
  EXPECT_EQ(t.take.right, ref.take.right);
  EXPECT_EQ(t.offset_s, ref.offset_s);
  // The caller's values win over the metadata.
  RawTakeSpan span;
  span.music_start_s = 12.0;
  span.begin_s = 12.0;
  const CapturedTake given = take_from_raw_recording(rec, 60.0, span);
  EXPECT_DOUBLE_EQ(given.offset_s, 12.0 - given.first_time_s);
  EXPECT_GE(given.first_time_s, 12.0);
}

TEST(RawTake, WithoutMetadataTheMusicStartsAtTheFirstSample) {
  FakeOptions o;
  const io::RawRecording rec = fake_recording(o);
  const CapturedTake t = take_from_raw_recording(rec, 60.0);
  const auto samples = decode_raw_recording(rec);
  ASSERT_FALSE(samples.empty());
  const CapturedTake ref = build_take(samples, rec.calibration, 60.0, samples.front().time_s, -1e300, 1e300,
                                      rec.device_name.empty() ? rec.device_kind : rec.device_name);
  EXPECT_EQ(t.take.left, ref.take.left);
  EXPECT_EQ(t.offset_s, ref.offset_s);
}

TEST(RawTake, MetadataThatIsNotANumberIsCorruptNamingTheKey) {
  FakeOptions o;
  io::RawRecording rec = fake_recording(o);
  rec.metadata["take_end_s"] = "soon";
  try {
    take_from_raw_recording(rec, 60.0);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt);
    EXPECT_EQ(e.where().field, "metadata.take_end_s");
  }
}

TEST(CaptureHelpers, UnknownTrackerKindIsRefusedNamingTheKind) {
  try {
    open_tracker("wiimote", "", SerialOptions{}, steady_clock());
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.where().field, "kind");
  }
}

TEST(CaptureHelpers, PointsToBodyAndFakeTruthPositionsMatchTheirSingleForms) {
  FakeOptions o;
  const std::vector<double> times = {0.25, 1.5, 3.0};
  const core::RowMatrix truth = fake_truth_positions(o, 1, times);
  ASSERT_EQ(truth.rows(), 3);
  for (Eigen::Index i = 0; i < 3; ++i)
    EXPECT_EQ(core::Vec3(truth.row(i).transpose()), fake_truth(o, 1, times[static_cast<std::size_t>(i)]).position);
  const io::TrackerCalibration c = calibrate({-0.2, 0.5, 1.0}, {0.2, 0.5, 1.0}, {-0.2, -0.1, 1.0}, {0.2, -0.1, 1.0});
  const core::RowMatrix body = points_to_body(c, truth);
  for (Eigen::Index i = 0; i < 3; ++i)
    EXPECT_EQ(core::Vec3(body.row(i).transpose()), to_body(c, truth.row(i).transpose()));
  EXPECT_THROW(points_to_body(c, core::RowMatrix(2, 4)), core::Error);
}

TEST(CaptureHelpers, MidiMessagesFromColumnsRefuseOutOfRangeNamingTheMessage) {
  const auto m = midi_messages_from_columns({0.5, 1.0}, {0x90, 0x80}, {60, 60}, {100, 0});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_TRUE(m[0].is_note_on());
  EXPECT_TRUE(m[1].is_note_off());
  EXPECT_EQ(m[1].time_s, 1.0);
  auto field_of = [](std::vector<int> status, std::vector<int> data1) {
    try {
      midi_messages_from_columns(std::vector<double>(status.size(), 0.0), status, data1,
                                 std::vector<int>(data1.size(), 0));
    } catch (const core::Error& e) {
      return e.where().field;
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of({0x90, 0xF0}, {60, 60}), "messages[1]");
  EXPECT_EQ(field_of({0x7F}, {60}), "messages[0]");
  EXPECT_EQ(field_of({0x90}, {128}), "messages[0]");
  EXPECT_EQ(field_of({0x90}, {60, 61}), "messages");
}

}  // namespace
