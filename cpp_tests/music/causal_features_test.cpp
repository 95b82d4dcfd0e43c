// Causal music features (music/causal_features.h): that no frame depends on
// music after its time, that the stream fed live equals the offline run, and
// the changed windows against the offline features (features.h) or a direct
// computation.
#include "midimotion/music/causal_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "midimotion/core/error.h"
#include "music/made_up_tracks.h"

namespace mm = midimotion;
using mm::core::MusicParams;
using mm::core::NoteArrays;
namespace sp = mm::music::spatial;
namespace tp = mm::music::temporal;
namespace cu = mm::music::cues;

namespace {

MusicParams causal(int cues = 1, int normalise = 0) {
  MusicParams p;
  p.causal = 1;
  p.note_cues = cues;
  p.metric_cues = cues;
  p.piece_normalise = normalise;
  return p;
}

// A made-up 20 s track whose chords are rolled over 8 ms.
NoteArrays random_track(std::uint64_t seed) { return mm::test::random_track(seed, 0.004); }

// The notes as known at time t: onsets after t gone, offsets after t unknown (far away).
NoteArrays known_at(const NoteArrays& n, double t) {
  NoteArrays out;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n.onset_s[i] <= t)
      out.push_back(n.onset_s[i], n.offset_s[i] <= t ? n.offset_s[i] : t + 100.0, n.pitch[i], n.velocity[i], 0);
  return out;
}

// Single notes, one every `step` seconds, with the given pitches.
NoteArrays melody(const std::vector<int>& pitches, double step, double start = 0.5) {
  NoteArrays n;
  for (std::size_t k = 0; k < pitches.size(); ++k) {
    const double on = start + step * static_cast<double>(k);
    n.push_back(on, on + 0.9 * step, pitches[k], 90, 0);
  }
  return n;
}

}  // namespace

TEST(CausalFeatures, NoFrameDependsOnMusicAfterItsTime) {
  const NoteArrays n = random_track(7);
  for (int normalise = 0; normalise <= 1; ++normalise) {
    const MusicParams p = causal(1, normalise);
    const auto full = mm::music::extract_features(n, 0, p, 60.0, 1300);
    for (Eigen::Index i : {0, 17, 301, 702, 1299}) {
      const auto cut = mm::music::extract_features(known_at(n, static_cast<double>(i) / 60.0), 0, p, 60.0, i + 1);
      EXPECT_EQ(cut.spatial, full.spatial.topRows(i + 1)) << "frame " << i << " normalise " << normalise;
      EXPECT_EQ(cut.temporal, full.temporal.topRows(i + 1)) << "frame " << i;
    }
  }
}

TEST(CausalFeatures, TheStreamFedAsNotesArriveEqualsTheOfflineRun) {
  const NoteArrays n = random_track(3);
  const MusicParams p = causal(1, 1);
  const auto offline = mm::music::extract_causal_features(n, 0, p, 50.0, 1000);
  // Live: each event given as late as allowed (just before the frame it belongs to),
  // note-offs and note-ons interleaved in time order.
  struct Ev { double t; bool on; std::size_t k; };
  std::vector<Ev> ev;
  for (std::size_t k = 0; k < n.size(); ++k) ev.push_back({n.onset_s[k], true, k}), ev.push_back({n.offset_s[k], false, k});
  std::stable_sort(ev.begin(), ev.end(), [](const Ev& a, const Ev& b) { return a.t < b.t || (a.t == b.t && a.on && !b.on); });
  mm::music::CausalMusic live(p, 0, 50.0);
  mm::core::RowMatrix s(1000, live.spatial_width()), t(1000, live.temporal_width());
  std::size_t e = 0;
  for (Eigen::Index i = 0; i < 1000; ++i) {
    for (; e < ev.size() && ev[e].t <= live.next_time(); ++e) {
      if (ev[e].on) live.note_on(ev[e].t, n.pitch[ev[e].k], n.velocity[ev[e].k]);
      else live.note_off(ev[e].t, n.pitch[ev[e].k]);
    }
    live.next(s.row(i).data(), t.row(i).data());
  }
  EXPECT_EQ(s, offline.spatial);
  EXPECT_EQ(t, offline.temporal);
  EXPECT_EQ(mm::music::extract_features(n, 0, p, 50.0, 1000).spatial, offline.spatial);  // causal = 1 dispatches
}

TEST(CausalFeatures, ContourIsTheOfflineContourDelayedByHalfTheSmoothing) {
  const NoteArrays n = melody({60, 64, 67, 72, 67, 64, 60, 55, 60, 65}, 0.4);
  MusicParams off;
  const auto f = mm::music::extract_causal_features(n, 0, causal(0), 100.0, 500);
  std::vector<double> times;
  for (Eigen::Index i = 60; i < 500; ++i) {
    // The latest fine sample at or before t, delayed by h = 0.15 s.
    const double t = static_cast<double>(i) / 100.0;
    times.push_back((std::floor(t * 1000.0 - 0.5) + 0.5) / 1000.0 - 0.5 * off.contour_smoothing_s);
  }
  const std::vector<double> ref = mm::music::pitch_contour_at(n, off, times);
  for (std::size_t k = 0; k < ref.size(); ++k) ASSERT_NEAR(f.contour[static_cast<Eigen::Index>(k) + 60], ref[k], 1e-9) << k;
}

TEST(CausalFeatures, LoudnessIsTheOfflineLoudnessAtTheLatestFineSample) {
  const NoteArrays n = random_track(11);
  MusicParams p = causal(0);
  p.sustain = static_cast<int>(mm::core::Sustain::kDecaying);
  const auto f = mm::music::extract_causal_features(n, 0, p, 60.0, 1200);
  std::vector<double> times;
  for (Eigen::Index i = 0; i < 1200; ++i)
    times.push_back((std::floor(static_cast<double>(i) / 60.0 * 1000.0 - 0.5) + 0.5) / 1000.0);
  const std::vector<double> ref = mm::music::loudness_at(n, 0, p, times);
  for (std::size_t k = 0; k < ref.size(); ++k) ASSERT_NEAR(f.loudness[static_cast<Eigen::Index>(k)], ref[k], 1e-12) << k;
}

TEST(CausalFeatures, PitchMaximaAreTheOfflineMaximaHalfTheSmoothingLater) {
  const NoteArrays n = melody({60, 64, 67, 72, 67, 64, 60, 64, 69, 74, 69, 62, 60, 60}, 0.5);
  MusicParams off;
  const auto offline = mm::music::extract_features(n, 0, off, 100.0, -1);
  const auto live = mm::music::extract_causal_features(n, 0, causal(0), 100.0, offline.frames() + 300);
  ASSERT_EQ(live.pitch_maxima_s.size(), offline.pitch_maxima_s.size());
  for (std::size_t k = 0; k < live.pitch_maxima_s.size(); ++k)
    EXPECT_NEAR(live.pitch_maxima_s[k], offline.pitch_maxima_s[k] + 0.15, 1e-3) << k;
}

TEST(CausalFeatures, TemporalInputsLookOnlyBack) {
  const NoteArrays n = melody({60, 67, 60, 67, 60, 67, 60, 67, 60, 67, 60}, 0.6);
  const MusicParams p = causal(0);
  const auto f = mm::music::extract_causal_features(n, 0, p, 60.0, 500);
  EXPECT_TRUE((f.temporal.col(tp::kUntilPitchMax).array() == p.missing_peak_cap_s).all());
  EXPECT_TRUE((f.temporal.col(tp::kUntilLoudnessMax).array() == p.missing_peak_cap_s).all());
  // Time since the latest pitch maximum: t - that maximum, once found.
  ASSERT_GE(f.pitch_maxima_s.size(), 3u);
  const double m = f.pitch_maxima_s[1];
  const Eigen::Index i = static_cast<Eigen::Index>(std::ceil((m + 0.45) * 60.0));
  EXPECT_NEAR(f.temporal(i, tp::kSincePitchMax), static_cast<double>(i) / 60.0 - m, 1e-9);
}

TEST(CausalFeatures, APhraseEndsWhenTheGapPassesTheFactorTimesTheMeanInterval) {
  // Onsets every 0.5 s for 3 s, then silence: the phrase ends 2 x 0.5 s after the last onset.
  NoteArrays n = melody({60, 62, 64, 65, 67, 69, 71}, 0.5, 0.0);
  const MusicParams p = causal(0);
  mm::music::CausalMusic s(p, 0, 100.0);
  std::vector<double> row(static_cast<std::size_t>(s.spatial_width())), trow(static_cast<std::size_t>(s.temporal_width()));
  std::size_t k = 0;
  std::vector<double> flag, duration;
  std::vector<int> phrase;
  for (int i = 0; i < 600; ++i) {
    for (; k < n.size() && n.onset_s[k] <= s.next_time(); ++k) s.note_on(n.onset_s[k], n.pitch[k], 90);
    s.next(row.data(), trow.data());
    flag.push_back(row[sp::kPhraseEndFlag]);
    duration.push_back(row[sp::kPhraseDuration]);
    phrase.push_back(s.phrase());
  }
  const double last = 3.0, moment = last + 2.0 * 0.5;
  for (int i = 0; i < 600; ++i) {
    const double t = i / 100.0;
    const bool in = t >= moment - 1e-9 && t - moment <= 2.0 * p.flag_dt_s;
    EXPECT_EQ(flag[static_cast<std::size_t>(i)], in ? 1.0 : 0.0) << t;
    EXPECT_EQ(phrase[static_cast<std::size_t>(i)], t >= moment - 1e-9 ? 1 : 0) << t;
    EXPECT_NEAR(duration[static_cast<std::size_t>(i)], std::min(t, moment), 1e-9) << t;
  }
}

TEST(CausalFeatures, FramesBeforeTheFirstNoteAreSilent) {
  NoteArrays n;
  n.push_back(1.0, 1.5, 60, 100, 0);
  const MusicParams p = causal(1);
  const auto f = mm::music::extract_causal_features(n, 0, p, 10.0, 20);
  for (Eigen::Index i = 0; i < 10; ++i) {
    for (Eigen::Index c = 0; c < f.spatial.cols(); ++c) {
      const bool capped = c == sp::kPitchMaxToMin || c == sp::kLoudnessMaxToMin;
      EXPECT_EQ(f.spatial(i, c), capped ? p.missing_peak_cap_s : 0.0) << i << " " << c;
    }
    for (Eigen::Index c = 0; c < f.temporal.cols(); ++c)
      EXPECT_EQ(f.temporal(i, c), c < mm::music::kTemporalInputs ? p.missing_peak_cap_s : 0.0) << i << " " << c;
  }
  // At frame 10 (t = 1 s, the onset) the latest fine sample is 0.5 ms before it; at 11 the note sounds.
  EXPECT_EQ(f.spatial(10, sp::kLoudness + 9), 0.0);
  EXPECT_GT(f.spatial(11, sp::kLoudness + 9), 0.0);
}

TEST(CausalFeatures, RunningNormalisationUsesOnlyTheFramesSoFar) {
  const NoteArrays n = random_track(5);
  const auto raw = mm::music::extract_causal_features(n, 0, causal(0, 0), 30.0, 400);
  const auto norm = mm::music::extract_causal_features(n, 0, causal(0, 1), 30.0, 400);
  const Eigen::Index first = 9;  // the first note is at 0.3 s: frame 9
  for (Eigen::Index c : {sp::kPitch + 9, sp::kLoudnessMean + 2, sp::kDensity + 1}) {
    for (Eigen::Index i : {first + 1, Eigen::Index{100}, Eigen::Index{399}}) {
      const auto seen = raw.spatial.col(c).segment(first, i - first + 1).array();
      const double mean = seen.mean(), sd = std::sqrt((seen - mean).square().mean());
      const double expect = sd > 1e-9 * std::max(1.0, std::abs(mean)) ? (raw.spatial(i, c) - mean) / sd : raw.spatial(i, c) - mean;
      EXPECT_NEAR(norm.spatial(i, c), expect, 1e-9) << "column " << c << " frame " << i;
    }
  }
  EXPECT_EQ(norm.spatial.row(3), raw.spatial.row(3));  // silent frames are left as they are
}

TEST(CausalFeatures, NoteCuesDescribeTheLatestGroupWithoutLookingAhead) {
  NoteArrays n;
  n.push_back(1.0, 1.4, 60, 64, 0);
  n.push_back(1.5, 1.9, 67, 127, 0);  // a leap up, louder
  n.push_back(1.5, 1.9, 64, 127, 0);  // a chord of two
  n.push_back(3.0, 3.4, 55, 64, 0);
  const MusicParams p = causal(1);
  const auto f = mm::music::extract_causal_features(n, 0, p, 100.0, 400);
  const auto cue = [&](Eigen::Index i, int c) { return f.spatial(i, mm::music::kSpatialInputs + c); };
  const Eigen::Index i = 170;  // t = 1.7: the chord at 1.5 is the latest group
  EXPECT_NEAR(cue(i, cu::kOffset), 0.2, 1e-12);
  EXPECT_NEAR(cue(i, cu::kIntervalFromPrev), 7.0, 1e-12);
  EXPECT_EQ(cue(i, cu::kIntervalToNext), 0.0);
  EXPECT_EQ(cue(i, cu::kLoudnessOverNext), 0.0);
  EXPECT_NEAR(cue(i, cu::kLoudnessRise), 2.0 - 64.0 / 127.0, 1e-12);
  EXPECT_NEAR(cue(i, cu::kIoiBefore), 0.5, 1e-12);
  EXPECT_NEAR(cue(i, cu::kGapAfter), 0.2, 1e-12);  // the gap so far, not the 1.5 s to come
  EXPECT_EQ(cue(i, cu::kChordSize), 2.0);
  EXPECT_NEAR(cue(i, cu::kRegister), (67.0 - 63.5) / 12.0, 1e-12);  // against the groups so far
  EXPECT_EQ(cue(i, cu::kDensity), 1.0);  // two groups within 2 s, per second
  // The same frame's cue columns are in the temporal inputs too.
  EXPECT_EQ(f.temporal.row(i).tail(f.temporal.cols() - mm::music::kTemporalInputs),
            f.spatial.row(i).tail(f.spatial.cols() - mm::music::kSpatialInputs));
}

TEST(CausalFeatures, EventsOutOfOrderOrForFramesAlreadyComputedAreRefusedByField) {
  mm::music::CausalMusic s(causal(0), 0, 10.0);
  std::vector<double> row(static_cast<std::size_t>(s.spatial_width())), trow(static_cast<std::size_t>(s.temporal_width()));
  s.note_on(0.05, 60, 100);
  s.next(row.data(), trow.data());  // frame 0 at t = 0
  s.next(row.data(), trow.data());  // frame 1 at t = 0.1
  auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const mm::core::Error& e) {
      return e.where().field;
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(field_of([&] { s.note_on(0.1, 60, 100); }), "t_s");   // at the last computed frame
  EXPECT_EQ(field_of([&] { s.note_on(0.02, 60, 100); }), "t_s");  // back in time
  EXPECT_EQ(field_of([&] { s.note_on(0.2, 128, 100); }), "pitch");
  EXPECT_EQ(field_of([&] { s.note_on(0.2, 60, 0); }), "velocity");
  EXPECT_EQ(field_of([&] { s.note_off(std::numeric_limits<double>::quiet_NaN(), 60); }), "t_s");
  s.note_off(0.2, 61);
  EXPECT_EQ(s.stray_offs(), 1);
  NoteArrays before_zero;
  before_zero.push_back(-0.5, 0.5, 60, 100, 0);
  EXPECT_EQ(field_of([&] { mm::music::extract_causal_features(before_zero, 0, causal(0), 60.0, -1); }), "notes[0]");
}
