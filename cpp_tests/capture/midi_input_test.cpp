// MIDI input: the byte decoder against hand-written streams, the fake
// keyboard through the recorder thread on a simulated clock, replays, takes
// written as SMF and read back, and the ALSA backend's error without a sequencer.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "midimotion/capture/midi_recorder.h"

using namespace midimotion;
using namespace midimotion::capture;

namespace {

std::vector<MidiMessage> decode(const std::vector<std::vector<std::uint8_t>>& chunks, MidiParserState* keep = nullptr) {
  MidiParserState s;
  std::vector<MidiMessage> out;
  for (std::size_t i = 0; i < chunks.size(); ++i)
    decode_midi_bytes(s, chunks[i].data(), chunks[i].size(), static_cast<double>(i), out);
  if (keep) *keep = s;
  return out;
}

void expect_message(const MidiMessage& m, int status, int d1, int d2, double t) {
  EXPECT_EQ(m.status, status);
  EXPECT_EQ(m.data1, d1);
  EXPECT_EQ(m.data2, d2);
  EXPECT_DOUBLE_EQ(m.time_s, t);
}

void wait_until_stopped(MidiRecorder& rec) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (rec.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  ASSERT_FALSE(rec.running());
}

}  // namespace

TEST(MidiDecode, RunningStatusRepeatsTheLastChannelStatus) {
  const auto m = decode({{0x90, 60, 100, 62, 90, 60, 0}});
  ASSERT_EQ(m.size(), 3u);
  expect_message(m[0], 0x90, 60, 100, 0);
  expect_message(m[1], 0x90, 62, 90, 0);
  expect_message(m[2], 0x90, 60, 0, 0);
  EXPECT_TRUE(m[2].is_note_off());
}

TEST(MidiDecode, RealtimeBytesInsideAMessageChangeNothing) {
  MidiParserState s;
  const auto m = decode({{0xF8, 0x91, 0xFE, 64, 0xF8, 70, 0xFA}}, &s);
  ASSERT_EQ(m.size(), 1u);
  expect_message(m[0], 0x91, 64, 70, 0);
  EXPECT_EQ(s.realtime, 4u);
}

TEST(MidiDecode, AMessageSplitOverChunksIsStampedWhenItCompletes) {
  const auto m = decode({{0xB0}, {64}, {127, 0xC2, 5}});
  ASSERT_EQ(m.size(), 2u);
  expect_message(m[0], 0xB0, 64, 127, 2);
  expect_message(m[1], 0xC2, 5, 0, 2);  // one data byte
}

TEST(MidiDecode, SysexIsSkippedAndCancelsRunningStatus) {
  MidiParserState s;
  // note-on, sysex, then data bytes that running status must not claim, then a new status.
  const auto m = decode({{0x90, 60, 100, 0xF0, 0x7E, 0x7F, 0x06, 0xF7, 61, 62, 0x80, 60, 0}}, &s);
  ASSERT_EQ(m.size(), 2u);
  expect_message(m[0], 0x90, 60, 100, 0);
  expect_message(m[1], 0x80, 60, 0, 0);
  EXPECT_EQ(s.sysex_messages, 1u);
  EXPECT_EQ(s.stray_bytes, 2u);
}

TEST(MidiDecode, AStatusByteEndsAnUnterminatedSysex) {
  const auto m = decode({{0xF0, 1, 2, 3, 0xE0, 0, 64}});
  ASSERT_EQ(m.size(), 1u);
  expect_message(m[0], 0xE0, 0, 64, 0);
}

TEST(MidiDecode, SystemCommonDataBytesAreSkipped) {
  MidiParserState s;
  // song position (2 data bytes), MTC quarter frame (1), tune request (0), then a note.
  const auto m = decode({{0xF2, 1, 2, 0xF1, 3, 0xF6, 0x92, 70, 80}}, &s);
  ASSERT_EQ(m.size(), 1u);
  expect_message(m[0], 0x92, 70, 80, 0);
  EXPECT_EQ(s.system_common, 3u);
  EXPECT_EQ(s.stray_bytes, 0u);
}

TEST(MidiDecode, EncodeThenDecodeIsTheIdentity) {
  const auto script = fake_midi_script(40);
  std::vector<std::uint8_t> bytes;
  for (const auto& m : script) {
    const auto b = encode_midi_message(m);
    bytes.insert(bytes.end(), b.begin(), b.end());
  }
  const auto m = decode({bytes});
  ASSERT_EQ(m.size(), script.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m[i].status, script[i].status);
    EXPECT_EQ(m[i].data1, script[i].data1);
    EXPECT_EQ(m[i].data2, script[i].data2);
  }
}

TEST(FakeMidi, RecordedMessagesAreTheScriptArrivingWithinTheJitter) {
  auto clock = std::make_shared<SimulatedClock>(50.0);
  FakeMidiOptions o;
  o.script = fake_midi_script(64, 0.125);
  o.jitter_s = 0.004;
  o.seed = 7;
  MidiRecorder rec(make_fake_midi_device(o, clock), clock);
  rec.anchor(0.0);  // timeline 0 at the fake's start (before the thread moves the simulated clock)
  rec.start();
  wait_until_stopped(rec);
  const auto st = rec.status();
  EXPECT_EQ(st.state, "ended");
  const auto got = rec.timeline_messages();
  ASSERT_EQ(got.size(), o.script.size());
  const auto arrivals = fake_midi_arrivals(o);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].status, o.script[i].status) << i;
    EXPECT_EQ(got[i].data1, o.script[i].data1) << i;
    EXPECT_EQ(got[i].data2, o.script[i].data2) << i;
    EXPECT_NEAR(got[i].time_s, arrivals[i], 1e-9) << i;
    EXPECT_GE(got[i].time_s, o.script[i].time_s - 1e-9);
    EXPECT_LE(got[i].time_s, o.script[i].time_s + o.jitter_s + 1e-9);
  }
  EXPECT_EQ(st.sysex_messages, 1u);
  EXPECT_GT(st.realtime_bytes, 0u);
  EXPECT_EQ(st.stray_bytes, 0u);
}

TEST(FakeMidi, ADisconnectionKeepsWhatWasRecordedAndSaysSo) {
  auto clock = std::make_shared<SimulatedClock>();
  FakeMidiOptions o;
  o.script = fake_midi_script(32, 0.25);
  o.disconnect_at_s = 4.0;
  MidiRecorder rec(make_fake_midi_device(o, clock), clock);
  rec.anchor(0.0);
  rec.start();
  wait_until_stopped(rec);
  const auto st = rec.status();
  EXPECT_EQ(st.state, "disconnected");
  EXPECT_NE(st.message.find("disconnected at 4"), std::string::npos) << st.message;
  ASSERT_FALSE(st.warnings.empty());
  EXPECT_NE(st.warnings.back().message.find("kept"), std::string::npos);
  std::size_t before = 0;
  for (const auto& m : o.script) before += m.time_s < 4.0;
  EXPECT_EQ(rec.messages().size(), before);
  const io::Song song = rec.take({});
  EXPECT_GT(song.note_count(), 0u);
}

TEST(FakeMidi, ReplayOfTheRawRecordingGivesTheSameMessages) {
  auto clock = std::make_shared<SimulatedClock>(3.0);
  FakeMidiOptions o;
  o.script = fake_midi_script(20);
  o.jitter_s = 0.01;
  o.disconnect_at_s = 4.0;
  MidiRecorder rec(make_fake_midi_device(o, clock), clock);
  rec.start();
  wait_until_stopped(rec);
  const io::RawRecording raw = rec.raw_recording();
  const auto bytes = io::serialise_raw_recording(raw);
  io::RawRecording back = io::parse_raw_recording(bytes.data(), bytes.size());

  auto clock2 = std::make_shared<SimulatedClock>(100.0);
  ReplayOptions ro;
  ro.keep_times = true;
  MidiRecorder replay(make_midi_replay_device(back, ro, clock2), clock2);
  replay.start();
  wait_until_stopped(replay);
  EXPECT_EQ(replay.status().state, "disconnected");
  const auto a = rec.messages(), b = replay.messages();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].data1, b[i].data1);
    EXPECT_DOUBLE_EQ(a[i].time_s, b[i].time_s);
  }
}

TEST(FakeMidi, ATrackerRecordingIsRefusedByTheMidiReplay) {
  io::RawRecording raw;
  raw.device_kind = "hydra";
  try {
    make_midi_replay_device(raw, {}, std::make_shared<SimulatedClock>(), "take.mmraw");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "device_kind");
    EXPECT_EQ(e.where().path, "take.mmraw");
  }
}

TEST(MidiRecorderTimeline, AnchorsMapClockToTimelineFromTheLatestAnchor) {
  auto clock = std::make_shared<SimulatedClock>(10.0);
  FakeMidiOptions o;
  MidiRecorder rec(make_fake_midi_device(o, clock), clock);
  EXPECT_THROW(rec.timeline_time(11.0), core::Error);
  rec.anchor_at(10.0, 2.0);
  rec.anchor_at(20.0, 0.0);  // playback restarted from 0
  EXPECT_DOUBLE_EQ(rec.timeline_time(9.0), 1.0);  // before every anchor: the first
  EXPECT_DOUBLE_EQ(rec.timeline_time(12.5), 4.5);
  EXPECT_DOUBLE_EQ(rec.timeline_time(21.0), 1.0);
}

TEST(MidiTakeSong, NotesReadBackWithinATickOfTheirExactSeconds) {
  std::vector<MidiMessage> tl;
  // onsets at irregular times, as played; timeline starts 1.5 s before music time 0
  const double begin = 1.5;
  const double on[] = {1.5, 1.7331, 2.01234, 2.5, 3.14159};
  for (int i = 0; i < 5; ++i) {
    tl.push_back({on[i], 0x90, static_cast<std::uint8_t>(60 + i), static_cast<std::uint8_t>(50 + i)});
    tl.push_back({on[i] + 0.2345, 0x80, static_cast<std::uint8_t>(60 + i), 0});
  }
  tl.push_back({2.2, 0xB0, 64, 127});
  tl.push_back({2.3, 0xE0, 0, 80});
  for (double bpm : {60.0, 97.0, 180.0}) {
    MidiTakeOptions o;
    o.begin_s = begin;
    o.end_s = 5.0;
    o.bpm = bpm;
    o.ticks_per_quarter = 480;
    const io::Song song = song_from_midi(tl, o);
    const auto bytes = io::encode_smf(song);
    const io::Song back = io::parse_smf(bytes.data(), bytes.size(), "<take>", {});
    const double tick_s = 60.0 / bpm / 480;
    ASSERT_EQ(back.tracks.size(), 1u);
    const auto& n = back.tracks[0].notes;
    ASSERT_EQ(n.size(), 5u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(n.onset_s[i], on[i] - begin, tick_s) << bpm;
      EXPECT_NEAR(n.offset_s[i], on[i] + 0.2345 - begin, tick_s) << bpm;
      EXPECT_EQ(n.pitch[i], 60 + i);
      EXPECT_EQ(n.velocity[i], 50 + i);
    }
    ASSERT_EQ(back.tempo_map.size(), 1u);
    EXPECT_NEAR(back.tempo_map[0].bpm(), bpm, 1e-3);
    EXPECT_NEAR(back.duration_s, 5.0 - begin, tick_s);
    ASSERT_EQ(back.tracks[0].controllers.size(), 1u);
    EXPECT_NEAR(back.tracks[0].controllers.time_s[0], 0.7, tick_s);
    ASSERT_EQ(back.tracks[0].pitch_bends.size(), 1u);
    EXPECT_EQ(back.tracks[0].pitch_bends.value[0], 80 * 128 - 8192);
  }
}

TEST(MidiTakeSong, HeldCountInAndOrphanNotesAreHandledAndWarned) {
  std::vector<MidiMessage> tl = {
      {0.5, 0x90, 40, 90},  // during the count-in, released after the start: left out
      {1.2, 0x80, 40, 0},
      {1.5, 0x80, 41, 0},   // a note-off without a note-on
      {2.0, 0x90, 60, 70},  // still held at the end: ends at end_s
      {2.5, 0x91, 62, 80},
      {2.6, 0x91, 62, 0},
  };
  MidiTakeOptions o;
  o.begin_s = 1.0;
  o.end_s = 4.0;
  const io::Song s = song_from_midi(tl, o);
  const auto& n = s.tracks[0].notes;
  ASSERT_EQ(n.size(), 2u);
  EXPECT_DOUBLE_EQ(n.onset_s[0], 1.0);
  EXPECT_DOUBLE_EQ(n.offset_s[0], 3.0);
  EXPECT_EQ(n.channel[1], 1);
  EXPECT_NEAR(n.offset_s[1] - n.onset_s[1], 0.1, 1e-12);
  EXPECT_EQ(s.warnings.size(), 3u);
  EXPECT_DOUBLE_EQ(s.duration_s, 3.0);
}

TEST(MidiTakeSong, TheSustainPedalPlayedIsOnTheNotes) {
  // The pedal pressed at 1.5 and 2.2 s and released at 2.0 (take time
  // 0.5, 1.2 and 1.0 from begin_s 1.0), still held at the end (3.0).
  const std::vector<MidiMessage> tl = {
      {1.2, 0x90, 60, 70}, {1.5, 0xB0, 64, 127}, {2.0, 0xB0, 64, 0}, {2.2, 0xB0, 64, 100}, {2.4, 0x80, 60, 0}};
  MidiTakeOptions o;
  o.begin_s = 1.0;
  o.end_s = 4.0;
  const io::Song song = song_from_midi(tl, o);
  const core::Pedal& p = song.tracks[0].notes.pedal;
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p.down_s[0], 0.5, 1e-12);
  EXPECT_NEAR(p.up_s[0], 1.0, 1e-12);
  EXPECT_NEAR(p.down_s[1], 1.2, 1e-12);
  EXPECT_NEAR(p.up_s[1], 3.0, 1e-12);
}

TEST(MidiTakeSong, BadOptionsNameTheField) {
  MidiTakeOptions o;
  o.bpm = 0;
  try {
    song_from_midi({}, o);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "bpm");
  }
}

TEST(AlsaMidi, WithoutASequencerOpeningSaysWhatToCheck) {
  if (!alsa_midi_available()) GTEST_SKIP() << "this build has no ALSA backend";
  if (std::filesystem::exists("/dev/snd/seq")) GTEST_SKIP() << "this machine has an ALSA sequencer";
  try {
    open_alsa_midi("", std::make_shared<SimulatedClock>());
    FAIL() << "opened a sequencer that does not exist";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kDevice);
    EXPECT_NE(e.message().find("/dev/snd/seq"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("snd-seq"), std::string::npos) << e.message();
  }
  const Enumeration found = enumerate_midi_inputs();
  EXPECT_TRUE(found.devices.empty());
  EXPECT_NE(found.message.find("/dev/snd/seq"), std::string::npos) << found.message;
}
