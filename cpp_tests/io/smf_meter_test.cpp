// The beat grid the SMF reader gives every track (io::meter_of), against
// beat times worked out by hand from the tempo map and time signatures.
#include <gtest/gtest.h>

#include <vector>

#include "midimotion/core/limits.h"
#include "midimotion/io/smf.h"
#include "smf_test_bytes.h"

namespace midimotion::testing {
namespace {

TEST(SmfMeter, NoTimeSignatureIsFourFourAtTheFileTempo) {
  // 96 ticks per quarter, 120 bpm: a beat every 0.5 s; one note of 480 ticks.
  const io::Song s = parse(smf_file(0, 96, {{0x00, 0x90, 60, 100, 0x83, 0x60, 0x80, 60, 64}}));
  const core::Meter& m = s.tracks[0].notes.meter;
  // Beats up to the first downbeat after the end (tick 480): ticks 0..768.
  ASSERT_EQ(m.size(), 9u);
  for (std::size_t k = 0; k < m.size(); ++k) {
    EXPECT_DOUBLE_EQ(m.beat_s[k], 0.5 * static_cast<double>(k)) << k;
    EXPECT_EQ(m.beat_in_bar[k], k % 4) << k;
    EXPECT_EQ(m.beats_in_bar[k], 4) << k;
  }
}

TEST(SmfMeter, PickupBarSignatureChangeAndTempoChange) {
  // Conductor track: 1/4 at tick 0 (a one-beat pickup), 3/4 at tick 96, and
  // 60 bpm from tick 192; the note track plays ticks 0..480.
  const io::Song s = parse(smf_file(
      1, 96,
      {{0x00, 0xFF, 0x58, 0x04, 1, 2, 24, 8,           // 1/4
        0x60, 0xFF, 0x58, 0x04, 3, 2, 24, 8,           // 3/4 at 96
        0x60, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40},     // 1 000 000 us per quarter at 192
       {0x00, 0x90, 60, 100, 0x83, 0x60, 0x80, 60, 64}}));
  // Ticks 0, 96 (0.5 s at 120 bpm), 192 (1.0 s), then 1 s a beat.
  const std::vector<double> when{0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const std::vector<int> beat{0, 0, 1, 2, 0, 1, 2, 0};
  const std::vector<int> beats{1, 3, 3, 3, 3, 3, 3, 3};
  // Type 1: the conductor's signatures time the note track; the conductor
  // has no notes, so no grid of its own, and meter_of gives it the same.
  EXPECT_TRUE(s.tracks[0].notes.meter.empty());
  for (const core::Meter& m : {s.tracks[1].notes.meter, io::meter_of(s, 0)}) {
    ASSERT_EQ(m.size(), when.size());
    for (std::size_t k = 0; k < when.size(); ++k) {
      EXPECT_NEAR(m.beat_s[k], when[k], 1e-12) << k;
      EXPECT_EQ(m.beat_in_bar[k], beat[k]) << k;
      EXPECT_EQ(m.beats_in_bar[k], beats[k]) << k;
    }
  }
  const core::MetricPosition p = core::metric_position(s.tracks[1].notes.meter, 3.0);
  EXPECT_EQ(p.strength, 1.0);  // tick 384: the second 3/4 downbeat
}

TEST(SmfMeter, SignatureInsideABeatStartsANewBar) {
  // 4/4, then 2/4 at tick 48 (half a beat in): the grid restarts there.
  const io::Song s = parse(smf_file(0, 96, {{0x00, 0xFF, 0x58, 0x04, 4, 2, 24, 8,
                                             0x30, 0xFF, 0x58, 0x04, 2, 2, 24, 8,
                                             0x00, 0x90, 60, 100, 0x60, 0x80, 60, 64}}));
  const core::Meter& m = s.tracks[0].notes.meter;
  ASSERT_GE(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m.beat_s[1], 0.25);
  EXPECT_EQ(m.beat_in_bar[1], 0);
  EXPECT_EQ(m.beats_in_bar[1], 2);
  EXPECT_DOUBLE_EQ(m.beat_s[2], 0.75);
  EXPECT_EQ(m.beat_in_bar[2], 1);
  m.validate();
}

TEST(SmfMeter, ATinyBeatUnitStopsAtTheBeatCap) {
  // 1 tick per quarter and 2^30 as the denominator: far more beats than the
  // cap before the note ends; the grid stops at kMaxMeterBeats, increasing.
  const io::Song s = parse(smf_file(0, 1, {{0x00, 0xFF, 0x58, 0x04, 4, 30, 24, 8,
                                            0x00, 0x90, 60, 100, 0x81, 0x00, 0x80, 60, 64}}));
  const core::Meter& m = s.tracks[0].notes.meter;
  EXPECT_EQ(m.size(), io::kMaxMeterBeats);
  m.validate();
}

TEST(SmfMeter, TheGridEndsAtTheDurationLimit) {
  // 96 ticks per quarter at 120 bpm (0.5 s a beat): a note held for 2^27
  // ticks ends after about 8 days; the grid stops at the first beat at or
  // past the 6-hour limit instead of running to the note's end.
  const io::Song s = parse(smf_file(0, 96, {{0x00, 0x90, 60, 100, 0xC0, 0x80, 0x80, 0x00, 0x80, 60, 64}}));
  ASSERT_GT(s.duration_s, 8 * 24 * 3600.0);
  const core::Meter& m = s.tracks[0].notes.meter;
  ASSERT_EQ(m.size(), static_cast<std::size_t>(core::kMaxDurationS / 0.5) + 1);
  EXPECT_DOUBLE_EQ(m.beat_s.back(), core::kMaxDurationS);
  EXPECT_LT(m.beat_s[m.size() - 2], core::kMaxDurationS);
  m.validate();
}

TEST(SmfMeter, SmpteDivisionHasNoBeats) {
  const io::Song s = parse(smf_file(0, 0xE728, {{0x00, 0x90, 60, 100, 0x60, 0x80, 60, 64}}));
  EXPECT_TRUE(s.tracks[0].notes.meter.empty());
}

}  // namespace
}  // namespace midimotion::testing
