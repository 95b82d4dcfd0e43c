// The SMF writer: read -> write -> read keeps every kept event; songs built
// from seconds get the right ticks; bad values are refused by name.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "midimotion/io/smf.h"
#include "smf_test_bytes.h"

namespace midimotion::testing {
namespace {

io::Song round_trip(const io::Song& s) {
  const Bytes b = io::encode_smf(s);
  return io::parse_smf(b.data(), b.size(), "round-trip.mid");
}

void expect_same_notes(const io::Track& a, const io::Track& b) {
  ASSERT_EQ(a.notes.size(), b.notes.size());
  EXPECT_EQ(a.notes.pitch, b.notes.pitch);
  EXPECT_EQ(a.notes.velocity, b.notes.velocity);
  EXPECT_EQ(a.notes.channel, b.notes.channel);
  EXPECT_EQ(a.note_on_tick, b.note_on_tick);
  EXPECT_EQ(a.note_off_tick, b.note_off_tick);
  EXPECT_EQ(a.notes.onset_s, b.notes.onset_s);
  EXPECT_EQ(a.notes.offset_s, b.notes.offset_s);
}

void expect_same_song(const io::Song& a, const io::Song& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  EXPECT_EQ(a.division.encode(), b.division.encode());
  ASSERT_EQ(a.tempo_map.size(), b.tempo_map.size());
  for (std::size_t i = 0; i < a.tempo_map.size(); ++i) {
    EXPECT_EQ(a.tempo_map[i].tick, b.tempo_map[i].tick);
    EXPECT_EQ(a.tempo_map[i].us_per_quarter, b.tempo_map[i].us_per_quarter);
    EXPECT_EQ(a.tempo_map[i].time_s, b.tempo_map[i].time_s);
  }
  ASSERT_EQ(a.time_signatures.size(), b.time_signatures.size());
  for (std::size_t i = 0; i < a.time_signatures.size(); ++i) {
    EXPECT_EQ(a.time_signatures[i].tick, b.time_signatures[i].tick);
    EXPECT_EQ(a.time_signatures[i].numerator, b.time_signatures[i].numerator);
    EXPECT_EQ(a.time_signatures[i].denominator, b.time_signatures[i].denominator);
  }
  ASSERT_EQ(a.key_signatures.size(), b.key_signatures.size());
  for (std::size_t t = 0; t < a.tracks.size(); ++t) {
    const auto& x = a.tracks[t];
    const auto& y = b.tracks[t];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.programs, y.programs);
    EXPECT_EQ(x.channels, y.channels);
    expect_same_notes(x, y);
    EXPECT_EQ(x.controllers.tick, y.controllers.tick);
    EXPECT_EQ(x.controllers.controller, y.controllers.controller);
    EXPECT_EQ(x.controllers.value, y.controllers.value);
    EXPECT_EQ(x.controllers.channel, y.controllers.channel);
    EXPECT_EQ(x.program_changes.tick, y.program_changes.tick);
    EXPECT_EQ(x.program_changes.key, y.program_changes.key);
    EXPECT_EQ(x.pitch_bends.value, y.pitch_bends.value);
    EXPECT_EQ(x.channel_pressure.value, y.channel_pressure.value);
    EXPECT_EQ(x.poly_aftertouch.key, y.poly_aftertouch.key);
    EXPECT_EQ(x.sysex.size(), y.sysex.size());
    EXPECT_EQ(x.texts.size(), y.texts.size());
    EXPECT_EQ(x.end_tick, y.end_tick);
  }
}

const Bytes kRich = smf_file(
    1, 480,
    {{0x00, 0xFF, 0x03, 0x04, 'S', 'o', 'n', 'g', 0x00, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20,
      0x00, 0xFF, 0x58, 0x04, 3, 2, 24, 8, 0x00, 0xFF, 0x59, 0x02, 2, 0,
      0x83, 0x60, 0xFF, 0x51, 0x03, 0x09, 0x27, 0xC0},
     {0x00, 0xFF, 0x03, 0x05, 'P', 'i', 'a', 'n', 'o', 0x00, 0xC0, 0x05, 0x00, 0xB0, 64, 127,
      0x00, 0x90, 60, 100, 0x00, 64, 80, 0x00, 67, 70,             // chord, running status
      0x10, 0x90, 60, 90,                                          // same-key overlap
      0x00, 0xF0, 0x03, 0x7E, 0x7F, 0xF7, 0x00, 0xF7, 0x01, 0xF8,  // sysex and escape
      0x00, 0xE0, 0x10, 0x50, 0x00, 0xD0, 20, 0x00, 0xA0, 64, 9,
      0x83, 0x50, 0x80, 60, 0, 0x00, 0x80, 64, 0, 0x00, 0x80, 67, 0,
      0x00, 0x90, 72, 50, 0x00, 0x80, 72, 0,                       // zero-length note
      0x00, 0xFF, 0x06, 0x01, 'M', 0x20, 0xB0, 64, 0, 0x40, 0x80, 60, 0},
     {0x00, 0xC9, 0, 0x00, 0x99, 36, 100}});  // a drum note held to End of Track

TEST(SmfWrite, RoundTripKeepsEverything) {
  const io::Song a = parse(kRich);
  ASSERT_EQ(a.tracks.size(), 3u);
  ASSERT_EQ(a.tracks[1].notes.size(), 5u);
  const io::Song b = round_trip(a);
  EXPECT_EQ(b.format, 1);
  expect_same_song(a, b);
  // And again: the written file itself round-trips byte for byte.
  EXPECT_EQ(io::encode_smf(a), io::encode_smf(b));
}

TEST(SmfWrite, SmpteDivisionRoundTrips) {
  const io::Song a = parse(smf_file(0, 0xE364, {{0x00, 0x90, 60, 100, 0x97, 0x35, 0x80, 60, 0}}));
  const io::Song b = round_trip(a);
  EXPECT_TRUE(b.division.smpte);
  EXPECT_EQ(b.division.smpte_format, 29);
  EXPECT_EQ(b.division.ticks_per_frame, 100);
  expect_same_notes(a.tracks[0], b.tracks[0]);
}

TEST(SmfWrite, SongBuiltFromSecondsGetsTicks) {
  io::Song s;
  s.division.ticks_per_quarter = 480;
  io::TempoChange t;
  t.us_per_quarter = 1000000;  // 60 bpm: 480 ticks per second
  s.tempo_map.push_back(t);
  io::Track tr;
  tr.name = "Melody";
  tr.programs = {40};
  tr.notes.push_back(0.0, 0.5, 60, 100, 2);
  tr.notes.push_back(0.5, 1.25, 62, 90, 2);
  s.tracks.push_back(tr);
  const io::Song r = round_trip(s);
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].name, "Melody");
  EXPECT_EQ(r.tracks[0].programs, std::vector<int>{40});
  EXPECT_EQ(r.tracks[0].note_on_tick, (std::vector<std::int64_t>{0, 240}));
  EXPECT_EQ(r.tracks[0].note_off_tick, (std::vector<std::int64_t>{240, 600}));
  EXPECT_DOUBLE_EQ(r.tracks[0].notes.offset_s[1], 1.25);
  EXPECT_EQ(r.tracks[0].notes.channel[0], 2);
  EXPECT_EQ(r.tracks[0].program_changes.channel[0], 2);
}

TEST(SmfWrite, RefusesValuesOutOfRange) {
  io::Song s;
  io::Track tr;
  tr.notes.push_back(0.0, 1.0, 60, 0, 0);  // velocity 0 is not a note
  s.tracks.push_back(tr);
  try {
    io::encode_smf(s);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.where().field, "tracks[0].notes[0]");
  }
  io::Song d;
  d.division.ticks_per_quarter = 0;
  EXPECT_THROW(io::encode_smf(d), core::Error);
}

TEST(SmfWrite, WritesAtomicallyAndReportsIoErrors) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "smf_write_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.mid").string();
  const io::Song a = parse(kRich);
  io::write_smf(a, path);
  // Nothing but the file is left in the folder (no temporary file).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  expect_same_song(a, io::read_smf(path));
  try {
    io::write_smf(a, (dir / "missing" / "out.mid").string());
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kIo);
  }
  std::filesystem::remove_all(dir);
}

TEST(SmfWrite, EmptySongWritesOneEmptyTrack) {
  const io::Song s;
  const io::Song r = round_trip(s);
  EXPECT_EQ(r.tracks.size(), 1u);
  EXPECT_TRUE(r.warnings.empty());
}

}  // namespace
}  // namespace midimotion::testing
