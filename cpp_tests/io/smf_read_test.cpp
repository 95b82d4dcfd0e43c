// The SMF reader on tiny files built byte by byte: every message kind, both
// division kinds, running status, note pairing, tempo maps across tracks.
#include <gtest/gtest.h>

#include <cmath>

#include "midimotion/io/smf.h"
#include "smf_test_bytes.h"

namespace midimotion::testing {
namespace {

using io::Song;

TEST(SmfRead, Type0NoteAtDefaultTempo) {
  // 96 ticks per quarter, 120 bpm by default: 96 ticks = 0.5 s.
  const Song s = parse(smf_file(0, 96, {{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 64}}));
  ASSERT_EQ(s.format, 0);
  ASSERT_EQ(s.tracks.size(), 1u);
  const auto& n = s.tracks[0].notes;
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n.pitch[0], 60);
  EXPECT_EQ(n.velocity[0], 100);
  EXPECT_EQ(n.channel[0], 0);
  EXPECT_DOUBLE_EQ(n.onset_s[0], 0.0);
  EXPECT_DOUBLE_EQ(n.offset_s[0], 0.5);
  EXPECT_EQ(s.tracks[0].note_off_tick[0], 96);
  EXPECT_DOUBLE_EQ(s.duration_s, 0.5);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.division.ticks_per_quarter, 96);
  EXPECT_FALSE(s.division.smpte);
}

TEST(SmfRead, RunningStatusAndVelocityZeroNoteOff) {
  // One status byte for all: note-ons and velocity-0 "note-offs".
  const Song s = parse(smf_file(0, 96, {{0x00, 0x91, 60, 90,   // C on, channel 1
                                         0x00, 64, 80,         // E on (running status)
                                         0x60, 60, 0,          // C off (velocity 0)
                                         0x60, 64, 0}}));      // E off
  const auto& n = s.tracks[0].notes;
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n.pitch[0], 60);
  EXPECT_EQ(n.pitch[1], 64);
  EXPECT_EQ(n.channel[1], 1);
  EXPECT_DOUBLE_EQ(n.offset_s[0], 0.5);
  EXPECT_DOUBLE_EQ(n.offset_s[1], 1.0);
  EXPECT_EQ(s.tracks[0].channels, std::vector<int>{1});
}

TEST(SmfRead, RunningStatusSurvivesMetaAndSysex) {
  const Song s = parse(smf_file(0, 96, {{0x00, 0x90, 60, 90,
                                         0x00, 0xFF, 0x01, 0x02, 'h', 'i',  // text meta
                                         0x00, 0xF0, 0x03, 0x7E, 0x01, 0xF7,  // sysex
                                         0x60, 60, 0,                        // running status note-off
                                         0x00, 62, 70,                       // running status note-on
                                         0x60, 62, 0}}));
  const auto& tr = s.tracks[0];
  ASSERT_EQ(tr.notes.size(), 2u);
  EXPECT_DOUBLE_EQ(tr.notes.offset_s[0], 0.5);
  EXPECT_DOUBLE_EQ(tr.notes.onset_s[1], 0.5);
  EXPECT_DOUBLE_EQ(tr.notes.offset_s[1], 1.0);
  ASSERT_EQ(tr.sysex.size(), 1u);
  EXPECT_FALSE(tr.sysex[0].escape);
  EXPECT_EQ(tr.sysex[0].data, std::string("\x7E\x01\xF7", 3));
  ASSERT_EQ(tr.texts.size(), 1u);
  EXPECT_EQ(tr.texts[0].text, "hi");
}

TEST(SmfRead, SameKeyOverlapsPairFirstInFirstOut) {
  // C on at 0, C on again at 10, offs at 20 and 30: the first off ends the
  // first note (0-20), the second the second (10-30).
  const Song s = parse(smf_file(0, 100, {{0x00, 0x90, 60, 100, 0x0A, 0x90, 60, 50, 0x0A, 0x80, 60, 0,
                                          0x0A, 0x80, 60, 0}}));
  const auto& tr = s.tracks[0];
  ASSERT_EQ(tr.notes.size(), 2u);
  EXPECT_EQ(tr.note_on_tick, (std::vector<std::int64_t>{0, 10}));
  EXPECT_EQ(tr.note_off_tick, (std::vector<std::int64_t>{20, 30}));
  EXPECT_EQ(tr.notes.velocity[0], 100);
  EXPECT_EQ(tr.notes.velocity[1], 50);
}

TEST(SmfRead, OverlapsOnOtherChannelsAreSeparate) {
  const Song s = parse(smf_file(0, 100, {{0x00, 0x90, 60, 100, 0x0A, 0x91, 60, 50, 0x0A, 0x81, 60, 0,
                                          0x0A, 0x80, 60, 0}}));
  const auto& tr = s.tracks[0];
  ASSERT_EQ(tr.notes.size(), 2u);
  EXPECT_EQ(tr.note_off_tick, (std::vector<std::int64_t>{30, 20}));
}

TEST(SmfRead, NotesStillOnEndAtEndOfTrack) {
  Bytes events{0x00, 0x90, 60, 100, 0x10, 0x90, 64, 100, 0x83, 0x00, 0xFF, 0x2F, 0x00};  // EOT at 16+384
  Bytes file = smf_header(0, 1, 96);
  append(file, smf_track(events));
  const Song s = parse(file);
  const auto& tr = s.tracks[0];
  ASSERT_EQ(tr.notes.size(), 2u);
  EXPECT_EQ(tr.note_off_tick, (std::vector<std::int64_t>{400, 400}));
  EXPECT_EQ(tr.end_tick, 400);
  ASSERT_EQ(s.warnings.size(), 1u);  // "2 notes still on", not an error
  EXPECT_NE(s.warnings[0].message.find("2 note(s) still on"), std::string::npos);
  // Not corruption: strict mode loads it too.
  EXPECT_NO_THROW(parse(file, true));
}

TEST(SmfRead, TempoInConductorTrackTimesOtherTracks) {
  // Track 0: 60 bpm at tick 0, 120 bpm at tick 96. Track 1: a note 0-192.
  // 96 ticks at 1 s/quarter + 96 ticks at 0.5 s/quarter = 1.5 s.
  const Song s = parse(smf_file(1, 96,
                                {{0x00, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40,   // 1000000 us
                                  0x60, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20},  // 500000 us at 96
                                 {0x00, 0x90, 60, 100, 0x81, 0x40, 0x80, 60, 0, 0x40, 0x90, 62, 1, 0x00, 0x80, 62, 0}}));
  ASSERT_EQ(s.tracks.size(), 2u);
  ASSERT_EQ(s.tempo_map.size(), 2u);
  EXPECT_EQ(s.tempo_map[1].tick, 96);
  EXPECT_DOUBLE_EQ(s.tempo_map[1].time_s, 1.0);
  EXPECT_DOUBLE_EQ(s.tempo_map[0].bpm(), 60.0);
  const auto& n = s.tracks[1].notes;
  ASSERT_EQ(n.size(), 2u);
  EXPECT_DOUBLE_EQ(n.offset_s[0], 1.5);
  EXPECT_DOUBLE_EQ(n.onset_s[1], 1.5 + 64.0 / 96 * 0.5);
  EXPECT_TRUE(s.tracks[0].notes.empty());
}

TEST(SmfRead, TempoInALaterTrackAppliesToEarlierTracks) {
  const Song s = parse(smf_file(1, 96,
                                {{0x00, 0x90, 60, 100, 0x81, 0x40, 0x80, 60, 0},
                                 {0x60, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40}}));  // 60 bpm from tick 96
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 0.5 + 1.0);
}

TEST(SmfRead, ManyTempoChangesStayExact) {
  // 1000 alternating tempos of 1 tick each: integer arithmetic, no drift.
  Bytes events;
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t us = (i % 2) ? 333333 : 777777;
    append(events, {0x01, 0xFF, 0x51, 0x03, static_cast<std::uint8_t>(us >> 16),
                    static_cast<std::uint8_t>(us >> 8), static_cast<std::uint8_t>(us)});
  }
  append(events, {0x00, 0x90, 60, 100, 0x01, 0x80, 60, 0});
  const Song s = parse(smf_file(0, 480, {events}));
  // Tick 1000 is reached through 999 one-tick segments after the default one.
  long double us = 500000;  // tick 0..1 at the default tempo
  for (int i = 0; i < 999; ++i) us += (i % 2) ? 333333 : 777777;
  const double expect_on = static_cast<double>(us / (480.0L * 1e6L));
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.onset_s[0], expect_on);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], static_cast<double>((us + 333333) / (480.0L * 1e6L)));
}

TEST(SmfRead, SmpteDivision25fps) {
  // 0xE7 = -25 fps, 40 ticks per frame = 1000 ticks per second; tempo ignored.
  const Song s = parse(smf_file(0, 0xE728,
                                {{0x00, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40,
                                  0x00, 0x90, 60, 100, 0x87, 0x68, 0x80, 60, 0}}));  // 1000 ticks
  EXPECT_TRUE(s.division.smpte);
  EXPECT_EQ(s.division.smpte_format, 25);
  EXPECT_EQ(s.division.ticks_per_frame, 40);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 1.0);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(SmfRead, SmpteDivisionDropFrame2997) {
  // 0xE3 = -29: 29.97 fps; 100 ticks per frame. 2997 ticks = 1.0 s.
  const Song s = parse(smf_file(0, 0xE364, {{0x00, 0x90, 60, 100, 0x97, 0x35, 0x80, 60, 0}}));
  EXPECT_EQ(s.division.smpte_format, 29);
  EXPECT_NEAR(s.division.frames_per_second(), 29.97002997, 1e-8);
  EXPECT_NEAR(s.tracks[0].notes.offset_s[0], 2997.0 / (100.0 * 30000.0 / 1001.0), 1e-12);
  EXPECT_NEAR(s.tracks[0].notes.offset_s[0], 1.0, 2e-3);
}

TEST(SmfRead, SmpteDivisionWithIllegalRateWarns) {
  const Bytes b = smf_file(0, 0xF060, {{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0}});  // -16 fps
  const Song s = parse(b);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 12);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 96.0 / (16 * 96));
  try {
    parse(b, true);
    FAIL() << "strict mode accepted an illegal SMPTE rate";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt);
    EXPECT_EQ(e.where().byte_offset, 12);
  }
}

TEST(SmfRead, Type2TracksAreTimedByTheirOwnTempo) {
  const Song s = parse(smf_file(2, 96,
                                {{0x00, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40, 0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0},
                                 {0x00, 0x90, 62, 100, 0x60, 0x80, 62, 0}}));
  EXPECT_EQ(s.format, 2);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 1.0);  // its own 60 bpm
  EXPECT_DOUBLE_EQ(s.tracks[1].notes.offset_s[0], 0.5);  // default 120 bpm
  EXPECT_DOUBLE_EQ(s.seconds_at(96, 1), 0.5);
  EXPECT_DOUBLE_EQ(s.seconds_at(96, 0), 1.0);
}

TEST(SmfRead, EveryChannelVoiceMessage) {
  const Song s = parse(smf_file(0, 96,
                                {{0x00, 0xC3, 41,              // program 41 on channel 3
                                  0x00, 0xC3, 41,              // the same again
                                  0x00, 0xC3, 7,               // program 7
                                  0x00, 0xB3, 64, 127,         // sustain on
                                  0x00, 0xB3, 91, 30,          // reverb depth
                                  0x00, 0x93, 60, 100,
                                  0x00, 0xA3, 60, 77,          // polyphonic aftertouch
                                  0x00, 0xD3, 55,              // channel pressure
                                  0x00, 0xE3, 0x00, 0x40,      // pitch bend centre
                                  0x00, 0xE3, 0x00, 0x00,      // lowest
                                  0x00, 0xE3, 0x7F, 0x7F,      // highest
                                  0x60, 0x83, 60, 0,
                                  0x00, 0xB3, 64, 0}}));       // sustain off
  const auto& tr = s.tracks[0];
  EXPECT_EQ(tr.programs, (std::vector<int>{41, 7}));
  EXPECT_EQ(tr.first_program(), 41);
  EXPECT_EQ(tr.program_changes.size(), 3u);
  ASSERT_EQ(tr.controllers.size(), 3u);
  EXPECT_EQ(tr.controllers.controller, (std::vector<std::uint8_t>{64, 91, 64}));
  EXPECT_EQ(tr.controllers.value, (std::vector<std::uint8_t>{127, 30, 0}));
  EXPECT_DOUBLE_EQ(tr.controllers.time_s[2], 0.5);
  EXPECT_EQ(tr.controllers.channel[0], 3);
  ASSERT_EQ(tr.poly_aftertouch.size(), 1u);
  EXPECT_EQ(tr.poly_aftertouch.key[0], 60);
  EXPECT_EQ(tr.poly_aftertouch.value[0], 77);
  ASSERT_EQ(tr.channel_pressure.size(), 1u);
  EXPECT_EQ(tr.channel_pressure.value[0], 55);
  ASSERT_EQ(tr.pitch_bends.size(), 3u);
  EXPECT_EQ(tr.pitch_bends.value, (std::vector<std::int16_t>{0, -8192, 8191}));
  EXPECT_EQ(tr.notes.size(), 1u);
  EXPECT_EQ(tr.channels, std::vector<int>{3});
}

TEST(SmfRead, MetaEvents) {
  const Song s = parse(smf_file(0, 96,
                                {{0x00, 0xFF, 0x03, 0x05, 'P', 'i', 'a', 'n', 'o',
                                  0x00, 0xFF, 0x58, 0x04, 6, 3, 24, 8,     // 6/8
                                  0x00, 0xFF, 0x59, 0x02, 0xFD, 0x01,      // 3 flats, minor
                                  0x00, 0xFF, 0x00, 0x02, 0x00, 0x01,      // sequence number
                                  0x00, 0xFF, 0x54, 0x05, 0x60, 0, 0, 0, 0,  // SMPTE offset
                                  0x60, 0xFF, 0x06, 0x01, 'A',             // marker
                                  0x00, 0xFF, 0x7F, 0x01, 0x00}}));        // sequencer specific
  const auto& tr = s.tracks[0];
  EXPECT_EQ(tr.name, "Piano");
  ASSERT_EQ(tr.texts.size(), 2u);
  EXPECT_EQ(tr.texts[1].type, 6);
  EXPECT_DOUBLE_EQ(tr.texts[1].time_s, 0.5);
  ASSERT_EQ(s.time_signatures.size(), 1u);
  EXPECT_EQ(s.time_signatures[0].numerator, 6);
  EXPECT_EQ(s.time_signatures[0].denominator, 8);
  ASSERT_EQ(s.key_signatures.size(), 1u);
  EXPECT_EQ(s.key_signatures[0].sharps, -3);
  EXPECT_TRUE(s.key_signatures[0].minor);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(SmfRead, SysexEscapeEvents) {
  const Song s = parse(smf_file(0, 96, {{0x00, 0xF0, 0x02, 0x43, 0x12,    // sysex start, no F7
                                         0x10, 0xF7, 0x02, 0x00, 0xF7,    // continuation packet
                                         0x00, 0xF7, 0x01, 0xFA}}));      // escape: a real-time byte
  const auto& tr = s.tracks[0];
  ASSERT_EQ(tr.sysex.size(), 3u);
  EXPECT_TRUE(tr.sysex[1].escape);
  EXPECT_EQ(tr.sysex[1].tick, 16);
  EXPECT_EQ(tr.sysex[2].data, std::string("\xFA", 1));
}

TEST(SmfRead, UnknownChunksAreSkipped) {
  Bytes file = smf_header(1, 1, 96);
  append(file, {'X', 'F', 'I', 'H', 0, 0, 0, 3, 1, 2, 3});
  append(file, smf_track(with_eot({0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0})));
  append(file, {'J', 'u', 'n', 'k', 0, 0, 0, 0});
  const Song s = parse(file);
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_EQ(s.tracks[0].notes.size(), 1u);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(SmfRead, HeaderLongerThanSixBytesIsSkippedOver) {
  Bytes file{'M', 'T', 'h', 'd', 0, 0, 0, 8, 0, 0, 0, 1, 0, 96, 0xAA, 0xBB};
  append(file, smf_track(with_eot({0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0})));
  const Song s = parse(file);
  EXPECT_EQ(s.tracks[0].notes.size(), 1u);
}

TEST(SmfRead, RiffRmidWrapper) {
  const Bytes smf = smf_file(0, 96, {{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0}});
  Bytes riff{'R', 'I', 'F', 'F', 0, 0, 0, 0, 'R', 'M', 'I', 'D', 'd', 'a', 't', 'a'};
  const auto n = static_cast<std::uint32_t>(smf.size());
  riff.insert(riff.end(), {static_cast<std::uint8_t>(n), static_cast<std::uint8_t>(n >> 8), 0, 0});
  append(riff, smf);
  append(riff, {'D', 'I', 'S', 'P', 0xFF, 0xFF, 0, 0});  // a chunk overrunning the RIFF: outside the SMF
  const Song s = parse(riff);
  EXPECT_TRUE(s.rmid);
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 0.5);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(SmfRead, NotesSortedByOnsetThenPitch) {
  const Song s = parse(smf_file(0, 96, {{0x00, 0x90, 67, 100, 0x00, 0x90, 60, 100, 0x00, 0x90, 64, 100,
                                         0x60, 0x80, 60, 0, 0x00, 0x80, 64, 0, 0x00, 0x80, 67, 0}}));
  EXPECT_EQ(s.tracks[0].notes.pitch, (std::vector<std::uint8_t>{60, 64, 67}));
}

TEST(SmfRead, NoteOffsWithoutNoteOnAreIgnored) {
  const Song s = parse(smf_file(0, 96, {{0x00, 0x80, 60, 0, 0x00, 0x90, 62, 10, 0x10, 0x80, 62, 0}}));
  EXPECT_EQ(s.tracks[0].notes.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].message.find("without a sounding note"), std::string::npos);
}

TEST(SmfRead, ZeroLengthNotesAreKept) {
  const Song s = parse(smf_file(0, 96, {{0x10, 0x90, 60, 10, 0x00, 0x80, 60, 0}}));
  ASSERT_EQ(s.tracks[0].notes.size(), 1u);
  EXPECT_EQ(s.tracks[0].notes.onset_s[0], s.tracks[0].notes.offset_s[0]);
}

TEST(SmfRead, FourByteDeltaTimes) {
  // FF FF FF 7F = 0x0FFFFFFF ticks, the largest delta.
  const Song s = parse(smf_file(0, 96, {{0x00, 0x90, 60, 10, 0xFF, 0xFF, 0xFF, 0x7F, 0x80, 60, 0}}));
  EXPECT_EQ(s.tracks[0].note_off_tick[0], 0x0FFFFFFF);
  EXPECT_DOUBLE_EQ(s.tracks[0].notes.offset_s[0], 0x0FFFFFFF / 96.0 * 0.5);
}

TEST(SmfRead, IllegalSystemMessagesAreSkippedWithAWarning) {
  // F1 xx, F2 xx xx, F3 xx, F6, F8, FE inside a track, then a note.
  const Bytes b = smf_file(0, 96, {{0x00, 0xF1, 0x7F, 0x00, 0xF2, 0x7F, 0x7F, 0x00, 0xF3, 0x01, 0x00, 0xF6,
                                    0x00, 0xF8, 0x00, 0xFE, 0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0}});
  const Song s = parse(b);
  ASSERT_EQ(s.tracks[0].notes.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 22);
  EXPECT_THROW(parse(b, true), core::Error);
}

TEST(SmfRead, ReadSmfFromAFileAndMissingFile) {
  const Bytes b = smf_file(0, 96, {{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0}});
  const std::string path = ::testing::TempDir() + "smf_read_test.mid";
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
  const Song s = io::read_smf(path);
  EXPECT_EQ(s.path, path);
  EXPECT_EQ(s.tracks[0].notes.size(), 1u);
  std::remove(path.c_str());
  try {
    io::read_smf(path);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kIo);
    EXPECT_EQ(e.where().path, path);
  }
}

}  // namespace
}  // namespace midimotion::testing
