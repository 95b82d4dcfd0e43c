// The curves generation follows from a model: the networks' outputs per
// frame, or, for a model trained at onset groups, peak(t) at the onsets.
#include "midimotion/generate/model_generation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "midimotion/core/limits.h"
#include "midimotion/core/rng.h"
#include "midimotion/music/features.h"

namespace midimotion::generate {
namespace {

// A model with random networks on the thesis's inputs, both hands trained.
learn::Model random_model(int peak_rows) {
  learn::Model m;
  m.learn.peak_rows = peak_rows;
  m.motion.peak_dt_s = 0.1;
  core::Rng rng(9);
  for (int h = 0; h < 2; ++h) {
    learn::HandModel& hm = m.hand(h);
    hm.temporal = learn::Network(learn::kTemporalInputs, 4, 1);
    hm.spatial = learn::Network(learn::kSpatialInputs, 4, 4);
    hm.temporal.initialise(rng);
    hm.spatial.initialise(rng);
    hm.temporal_norm = {core::Vector::Zero(learn::kTemporalInputs), core::Vector::Ones(learn::kTemporalInputs)};
    hm.spatial_norm = {core::Vector::Zero(learn::kSpatialInputs), core::Vector::Ones(learn::kSpatialInputs)};
    hm.trained = true;
  }
  return m;
}

// Onsets at 0.5 s (a chord), 0.62 s (boxes overlapping), 1.3 s and 2.0 s, at 20 fps.
music::Features made_up_features() {
  core::NoteArrays n;
  n.push_back(0.5, 1.0, 60, 80, 0);
  n.push_back(0.5, 1.0, 64, 70, 0);
  n.push_back(0.62, 1.0, 67, 90, 0);
  n.push_back(1.3, 1.6, 72, 60, 0);
  n.push_back(2.0, 2.4, 65, 100, 0);
  return music::extract_features(n, 0, core::MusicParams{}, 20.0, -1);
}

TEST(PredictedCurves, EveryFrameModelGivesTheNetworksOutputs) {
  const learn::Model m = random_model(0);
  const music::Features f = made_up_features();
  const learn::Prediction raw = m.predict(1, f.spatial, f.temporal);
  const learn::Prediction p = predicted_curves(m, 1, f);
  EXPECT_EQ(p.peak, raw.peak);
  EXPECT_EQ(p.mu_v, raw.mu_v);
}

TEST(PredictedCurves, OnsetModelHoldsEachGroupsOutputAroundItsFrameAndIsZeroElsewhere) {
  const learn::Model m = random_model(1);
  const music::Features f = made_up_features();
  ASSERT_EQ(f.onset_groups_s, (std::vector<double>{0.5, 0.62, 1.3, 2.0}));
  const learn::Prediction raw = m.predict(0, f.spatial, f.temporal);
  const learn::Prediction p = predicted_curves(m, 0, f);
  // Worked out frame by frame: group g's value is the network at its frame
  // f_g = round(20 onset_g), held on f_g - 2 .. f_g + 2 (0.1 s at 20 fps: as
  // the targets mark a peak on a frame, also for 0.62 s, between frames 12
  // and 13); a frame near several takes the largest.
  int zeros = 0, held = 0;
  for (Eigen::Index i = 0; i < f.frames(); ++i) {
    double expected = 0.0;
    for (const double on : f.onset_groups_s) {
      const auto own = static_cast<Eigen::Index>(std::lround(on * 20.0));
      if (std::abs(i - own) <= 2) expected = std::max(expected, raw.peak(own));
    }
    EXPECT_DOUBLE_EQ(p.peak(i), expected) << "frame " << i;
    (expected == 0.0 ? zeros : held) += 1;
  }
  EXPECT_EQ(held, 5 + 5 + 5 + 5 - 3);  // frames 8..12, 10..14 (three shared), 24..28, 38..42
  EXPECT_GT(zeros, 0);
  EXPECT_EQ(p.mu_m, raw.mu_m);
  EXPECT_EQ(p.sigma_v, raw.sigma_v);
}

TEST(PredictedCurves, EachGroupHoldsAtLeastItsOwnFrameWhateverPeakDt) {
  learn::Model m = random_model(1);
  m.motion.peak_dt_s = 0.001;  // less than half a frame at 20 fps
  const music::Features f = made_up_features();
  const learn::Prediction raw = m.predict(0, f.spatial, f.temporal);
  const learn::Prediction p = predicted_curves(m, 0, f);
  for (Eigen::Index i = 0; i < f.frames(); ++i) {
    const bool own = i == 10 || i == 12 || i == 26 || i == 40;  // round(20 x 0.5, 0.62, 1.3, 2.0)
    EXPECT_EQ(p.peak(i), own ? raw.peak(i) : 0.0) << "frame " << i;
  }
}

TEST(GeneratedFrames, CoverTheNotesAsTheFeaturesDoUpToSixHoursAtSixtyFps) {
  core::NoteArrays n;
  n.push_back(0.5, 2.0, 60, 80, 0);
  // As extract_features covers the notes: ceil(2.0 * 20) + 1 frames.
  EXPECT_EQ(generated_frames(n, 20.0, -1), 41);
  EXPECT_EQ(generated_frames(n, 20.0, -1), music::extract_features(n, 0, core::MusicParams{}, 20.0, -1).frames());
  EXPECT_EQ(generated_frames(n, 20.0, 7), 7);
  // Music of 6 hours: every frame at 60 fps, refused at 61 fps (1,317,601
  // frames) before any feature is computed.
  core::NoteArrays longest;
  longest.push_back(0.0, core::kMaxDurationS, 60, 80, 0);
  EXPECT_EQ(generated_frames(longest, 60.0, -1), core::kMaxGeneratedFrames);
  try {
    generated_frames(longest, 61.0, -1);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "frames");
    EXPECT_NE(std::string(e.what()).find("1317601 frames"), std::string::npos) << e.what();
  }
  EXPECT_THROW(generated_frames(longest, 60.0, core::kMaxGeneratedFrames + 1), core::Error);
  try {  // past kMaxFrames too (21,600,001 frames): still the generation's own message
    generated_frames(longest, 1000.0, -1);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("21600001 frames of motion"), std::string::npos) << e.what();
  }
  // Notes that end past the duration limit: covering them is refused, and
  // so are offline features of any length (their fine series run to the
  // last offset); a causal stream of 100 frames reads only those frames.
  core::NoteArrays endless;
  endless.push_back(0.0, core::kMaxDurationS + 1.0, 60, 80, 0);
  EXPECT_THROW(generated_frames(endless, 60.0, -1), core::Error);
  EXPECT_EQ(generated_frames(endless, 60.0, 100), 100);
  try {
    music::extract_features(endless, 0, core::MusicParams{}, 60.0, 100);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "notes.offset_s");
  }
  core::MusicParams causal;
  causal.causal = 1;
  EXPECT_EQ(music::extract_features(endless, 0, causal, 60.0, 100).frames(), 100);
}

}  // namespace
}  // namespace midimotion::generate
