// The SMF reader on broken input: what is an error (kind and exact byte
// offset), what loads with a warning, and what strict mode refuses.
#include <gtest/gtest.h>

#include <string>

#include "midimotion/io/smf.h"
#include "smf_test_bytes.h"

namespace midimotion::testing {
namespace {

using core::ErrorKind;

struct Failure {
  ErrorKind kind;
  std::int64_t offset;
  std::string message;
};

Failure failure_of(const Bytes& b, bool strict = false) {
  try {
    parse(b, strict);
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().path, "test.mid");
    return {e.kind(), e.where().byte_offset, e.message()};
  }
  ADD_FAILURE() << "no error";
  return {ErrorKind::kIo, -2, ""};
}

Bytes one_track(const Bytes& events, int declared_tracks = 1) {
  Bytes b = smf_header(0, declared_tracks, 96);
  append(b, smf_track(events));
  return b;
}

const Bytes kNote{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 0};

TEST(SmfMalformed, EmptyIsNotMidi) {
  const auto f = failure_of({});
  EXPECT_EQ(f.kind, ErrorKind::kNotFormat);
  EXPECT_EQ(f.offset, 0);
  EXPECT_NE(f.message.find("MThd"), std::string::npos);
}

TEST(SmfMalformed, WrongMagicIsNotMidi) {
  const auto f = failure_of({'M', 'T', 'h', 'x', 0, 0, 0, 6, 0, 0, 0, 1, 0, 96});
  EXPECT_EQ(f.kind, ErrorKind::kNotFormat);
  EXPECT_EQ(f.offset, 0);
  const auto g = failure_of({'h', 'e', 'l', 'l', 'o'});
  EXPECT_EQ(g.kind, ErrorKind::kNotFormat);
}

TEST(SmfMalformed, RiffThatIsNotRmidIsNotMidi) {
  const auto f = failure_of({'R', 'I', 'F', 'F', 4, 0, 0, 0, 'W', 'A', 'V', 'E'});
  EXPECT_EQ(f.kind, ErrorKind::kNotFormat);
  EXPECT_EQ(f.offset, 8);
  // Found by fuzzing: a RIFF header cut before its form type points inside the input.
  const auto g = failure_of({'R', 'I', 'F', 'F', 4, 0});
  EXPECT_EQ(g.kind, ErrorKind::kNotFormat);
  EXPECT_EQ(g.offset, 6);
}

TEST(SmfMalformed, RmidWithoutDataChunk) {
  const auto f = failure_of({'R', 'I', 'F', 'F', 12, 0, 0, 0, 'R', 'M', 'I', 'D', 'D', 'I', 'S', 'P', 0, 0, 0, 0});
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 12);
}

TEST(SmfMalformed, TruncatedHeader) {
  const auto f = failure_of({'M', 'T', 'h', 'd', 0, 0});
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 4);
}

TEST(SmfMalformed, HeaderLengthTooShort) {
  const auto f = failure_of({'M', 'T', 'h', 'd', 0, 0, 0, 4, 0, 0, 0, 1, 0, 96});
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 4);
}

TEST(SmfMalformed, UnknownFormat) {
  Bytes b = smf_file(3, 96, {kNote});
  const auto f = failure_of(b);
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 8);
}

TEST(SmfMalformed, ZeroDivision) {
  const auto f = failure_of(smf_file(0, 0, {kNote}));
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 12);
  const auto g = failure_of(smf_file(0, 0xE700, {kNote}));  // SMPTE with 0 ticks per frame
  EXPECT_EQ(g.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(g.offset, 13);
}

TEST(SmfMalformed, NoTrackChunkWhenOneIsDeclared) {
  const auto f = failure_of(smf_header(0, 1, 96));
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 14);
}

TEST(SmfMalformed, GarbageWhereTheFirstTrackShouldBe) {
  Bytes b = smf_header(0, 1, 96);
  append(b, {0x00, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20, 0x00, 0x90});
  const auto f = failure_of(b);
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 14);
}

TEST(SmfMalformed, MissingEndOfTrackWarnsOrFailsWhenStrict) {
  const Bytes b = one_track(kNote);  // no 00 FF 2F 00
  const io::Song s = parse(b);
  ASSERT_EQ(s.tracks[0].notes.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 30);  // the end of the chunk
  EXPECT_EQ(s.warnings[0].where.path, "test.mid");
  EXPECT_NE(s.warnings[0].message.find("End of Track"), std::string::npos);
  const auto f = failure_of(b, true);
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 30);
}

TEST(SmfMalformed, TrackLengthOverrunningTheFile) {
  Bytes b = smf_header(0, 1, 96);
  append(b, {'M', 'T', 'r', 'k', 0, 0, 0, 100});
  append(b, with_eot(kNote));
  const io::Song s = parse(b);
  ASSERT_EQ(s.tracks[0].notes.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 18);  // the length field
  const auto f = failure_of(b, true);
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 18);
}

TEST(SmfMalformed, TrailingGarbage) {
  Bytes b = smf_file(0, 96, {kNote});
  const auto end = static_cast<std::int64_t>(b.size());
  append(b, {0x01, 0x02, 0x03});
  const io::Song s = parse(b);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, end);
  EXPECT_EQ(failure_of(b, true).offset, end);
  // Longer garbage that cannot be a chunk id.
  Bytes c = smf_file(0, 96, {kNote});
  append(c, {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08});
  const io::Song t = parse(c);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0].where.byte_offset, end);
}

TEST(SmfMalformed, TruncatedLastEvent) {
  const Bytes b = one_track({0x00, 0x90, 60, 100, 0x60, 0x80, 60});  // note-off without velocity
  const io::Song s = parse(b);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 26);  // the truncated event's delta time
  EXPECT_NE(s.warnings[0].message.find("truncated"), std::string::npos);
  EXPECT_NE(s.warnings[1].message.find("still on"), std::string::npos);
  ASSERT_EQ(s.tracks[0].notes.size(), 1u);
  const auto f = failure_of(b, true);
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 26);
}

TEST(SmfMalformed, TruncatedMetaAndSysex) {
  const io::Song s = parse(one_track({0x00, 0xFF, 0x01, 0x10, 'a', 'b'}));  // 16 bytes promised, 2 there
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 22);
  const io::Song t = parse(one_track({0x00, 0xF0, 0x85}));  // length VLQ cut short
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_EQ(t.warnings[0].where.byte_offset, 22);
  const io::Song u = parse(one_track({0x00, 0x90, 60, 100, 0x83}));  // a delta time cut short
  ASSERT_GE(u.warnings.size(), 1u);
  EXPECT_EQ(u.warnings[0].where.byte_offset, 26);
}

TEST(SmfMalformed, StatusByteWhereADataByteBelongs) {
  const auto f = failure_of(one_track(with_eot({0x00, 0x90, 60, 0x90, 0x60, 0x80, 60, 0})));
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 25);
  EXPECT_NE(f.message.find("data byte"), std::string::npos);
}

TEST(SmfMalformed, RunningStatusWithoutAStatus) {
  const auto f = failure_of(one_track(with_eot({0x00, 60, 100})));
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 23);
}

TEST(SmfMalformed, DeltaTimeLongerThanFourBytes) {
  const auto f = failure_of(one_track(with_eot({0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x90, 60, 100})));
  EXPECT_EQ(f.kind, ErrorKind::kCorrupt);
  EXPECT_EQ(f.offset, 26);
}

TEST(SmfMalformed, HeaderTrackCountDiffersFromChunks) {
  Bytes b = smf_header(1, 3, 96);
  append(b, smf_track(with_eot(kNote)));
  const io::Song s = parse(b);
  ASSERT_EQ(s.tracks.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 10);
  EXPECT_EQ(failure_of(b, true).offset, 10);
}

TEST(SmfMalformed, FormatZeroWithTwoTracks) {
  const io::Song s = parse(smf_file(0, 96, {kNote, kNote}));
  ASSERT_EQ(s.tracks.size(), 2u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 8);
}

TEST(SmfMalformed, ShortTempoAndSignatureEventsAreIgnored) {
  const io::Song s = parse(smf_file(0, 96, {{0x00, 0xFF, 0x51, 0x02, 0x07, 0xA1,  // tempo with 2 bytes
                                             0x00, 0xFF, 0x51, 0x03, 0, 0, 0,     // tempo 0
                                             0x00, 0xFF, 0x58, 0x02, 4, 2,        // short time signature
                                             0x00, 0xFF, 0x59, 0x01, 0}}));       // short key signature
  EXPECT_TRUE(s.tempo_map.empty());
  EXPECT_TRUE(s.time_signatures.empty());
  EXPECT_TRUE(s.key_signatures.empty());
  EXPECT_EQ(s.warnings.size(), 4u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 22);
}

TEST(SmfMalformed, BytesAfterEndOfTrackAreIgnored) {
  Bytes events = with_eot(kNote);
  append(events, {0x00, 0x90, 62, 100});
  const io::Song s = parse(one_track(events));
  EXPECT_EQ(s.tracks[0].notes.size(), 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where.byte_offset, 34);
}

TEST(SmfMalformed, EveryTruncationOfAValidFileIsCleanlyHandled) {
  // Cut a file with every kind of event at every byte: each prefix gives a
  // song or a core::Error, never anything else.
  const Bytes full = smf_file(1, 96,
                              {{0x00, 0xFF, 0x03, 0x01, 'x', 0x00, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20},
                               {0x00, 0xC0, 5, 0x00, 0xB0, 64, 127, 0x00, 0x90, 60, 100, 0x00, 64, 90,
                                0x00, 0xF0, 0x02, 0x01, 0xF7, 0x60, 60, 0, 0x00, 0xE0, 0, 0x40, 0x00, 0xD0, 3,
                                0x00, 0xA0, 64, 3, 0x81, 0x00, 0x80, 64, 0}});
  for (std::size_t n = 0; n <= full.size(); ++n) {
    const Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      const io::Song s = parse(cut);
      EXPECT_GE(s.tracks.size(), 1u) << n;
    } catch (const core::Error& e) {
      EXPECT_TRUE(e.kind() == ErrorKind::kNotFormat || e.kind() == ErrorKind::kCorrupt) << n;
      EXPECT_GE(e.where().byte_offset, 0) << n;
      EXPECT_LE(e.where().byte_offset, static_cast<std::int64_t>(n)) << n;
    }
  }
}

}  // namespace
}  // namespace midimotion::testing
