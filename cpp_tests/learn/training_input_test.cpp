// The training input built from the analysis' per-frame arrays: column
// order, hands without valid frames, and restriction to frames.
#include "midimotion/learn/training_input.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "midimotion/core/error.h"
#include "test_util.h"

namespace midimotion::learn {
namespace {

struct Columns {
  core::Vector mu_m, sigma_m, mu_v, sigma_v, peak;
  std::vector<std::uint8_t> valid;
  explicit Columns(Eigen::Index n) : mu_m(n), sigma_m(n), mu_v(n), sigma_v(n), peak(n), valid(n, 1) {
    for (Eigen::Index i = 0; i < n; ++i) {
      mu_m(i) = 0.2 + i;
      sigma_m(i) = 0.01 * i;
      mu_v(i) = 0.003 * i;
      sigma_v(i) = 0.0004 * i;
      peak(i) = i % 2 ? 0.5 : 0.0;
    }
  }
  HandTargetColumns view() const { return {mu_m, sigma_m, mu_v, sigma_v, peak, valid}; }
};

TEST(TrainingInput, PacksTheColumnsInTargetColumnOrder) {
  Columns c(6);
  c.valid[0] = 0;
  const HandTargetData d = hand_target_data(c.view(), 6);
  ASSERT_EQ(d.targets.rows(), 6);
  ASSERT_EQ(d.targets.cols(), 5);
  EXPECT_EQ(d.valid, c.valid);
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_EQ(d.targets(i, kMuM), c.mu_m(i));
    EXPECT_EQ(d.targets(i, kSigmaM), c.sigma_m(i));
    EXPECT_EQ(d.targets(i, kMuV), c.mu_v(i));
    EXPECT_EQ(d.targets(i, kSigmaV), c.sigma_v(i));
    EXPECT_EQ(d.targets(i, kPeak), c.peak(i));
  }
}

TEST(TrainingInput, AHandWithoutValidFramesIsEmpty) {
  Columns c(4);
  c.valid.assign(4, 0);
  const HandTargetData none = hand_target_data(c.view(), 4);
  EXPECT_EQ(none.targets.rows(), 0);
  EXPECT_TRUE(none.valid.empty());
  Columns other(4);
  EXPECT_TRUE(hand_target_data(other.view(), 5).valid.empty());  // not the piece's frames
}

TEST(TrainingInput, ColumnsOfAnotherLengthNameTheField) {
  Columns c(4);
  c.mu_v.resize(3);
  try {
    hand_target_data(c.view(), 4);
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.where().field, "mu_v");
  }
}

TEST(TrainingInput, KeepFramesClearsValidAndEmptiesAHandLeftWithout) {
  Columns c(4);
  c.valid = {1, 1, 0, 1};
  PieceData p;
  p.spatial = core::RowMatrix::Ones(4, 2);
  p.temporal = core::RowMatrix::Zero(4, 3);
  p.left = hand_target_data(c.view(), 4);
  c.valid = {0, 1, 0, 1};
  p.right = hand_target_data(c.view(), 4);
  const PieceData k = keep_frames(p, {1, 0, 1, 0});
  EXPECT_EQ(k.spatial, p.spatial);
  EXPECT_EQ(k.temporal, p.temporal);
  EXPECT_EQ(k.left.valid, (std::vector<std::uint8_t>{1, 0, 0, 0}));
  EXPECT_EQ(k.left.targets, p.left.targets);
  EXPECT_TRUE(k.right.valid.empty());  // its valid frames 1 and 3 are both masked
  EXPECT_THROW(keep_frames(p, {1, 0}), core::Error);
  EXPECT_TRUE(keep_frames(HandTargetData{}, {1, 0}).valid.empty());  // nothing to restrict
}

TEST(TrainingInput, OnsetFramesRoundEachTimeToItsFrameOnceInsideTheGrid) {
  // 10 fps, 5 frames: 0.04 -> 0, 0.06 and 0.14 -> 1 (once), 0.25 -> 3 (half
  // up, as std::round), -0.2 and 0.5 outside.
  const std::vector<Eigen::Index> expected = {0, 1, 3};
  EXPECT_EQ(onset_frames({-0.2, 0.04, 0.06, 0.14, 0.25, 0.5}, 10.0, 5), expected);
  EXPECT_TRUE(onset_frames({}, 10.0, 5).empty());
  for (const std::vector<double>& bad : {std::vector<double>{0.3, 0.2}, std::vector<double>{0.1, NAN}}) {
    const core::Error e = testing::thrown_error([&] { onset_frames(bad, 10.0, 5); });
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.where().field, "onsets_s");
  }
}

TEST(TrainingInput, OnsetPeakTargetsCountEachPeakOnceAtItsNearestGroup) {
  // 10 fps, 20 frames; groups at 0.5, 0.6, 1.2 and 1.9 s (frames 5, 6, 12, 19).
  // Take A: 0.56 and 0.58 are nearest the group at 0.6 (once for the take);
  // 1.35 is 0.15 s from 1.2, beyond dt. Take B: 0.45 -> the group at 0.5;
  // 1.9 -> the group at 1.9, which only take B covers.
  const std::vector<double> groups{0.5, 0.6, 1.2, 1.9};
  std::vector<int> covering(20, 2);
  covering[19] = 1;
  const core::Vector t = onset_peak_targets(groups, 10.0, 20, {{0.56, 0.58, 1.35}, {0.45, 1.9}}, covering, 0.1);
  ASSERT_EQ(t.size(), 4);
  EXPECT_DOUBLE_EQ(t(0), 0.5);
  EXPECT_DOUBLE_EQ(t(1), 0.5);
  EXPECT_DOUBLE_EQ(t(2), 0.0);
  EXPECT_DOUBLE_EQ(t(3), 1.0);
  // A peak half-way between two groups counts for the earlier.
  const core::Vector tie = onset_peak_targets({0.5, 1.0}, 4.0, 8, {{0.75}}, std::vector<int>(8, 1), 0.3);
  EXPECT_DOUBLE_EQ(tie(0), 1.0);
  EXPECT_DOUBLE_EQ(tie(1), 0.0);
  // No onset group at all (a piece without notes): no targets.
  EXPECT_EQ(onset_peak_targets({}, 10.0, 20, {{0.5}}, std::vector<int>(20, 1), 0.1).size(), 0);
  // No take covers the frame: 0.
  EXPECT_DOUBLE_EQ(onset_peak_targets({0.5}, 10.0, 20, {{0.5}}, std::vector<int>(20, 0), 0.1)(0), 0.0);
  const core::Error e = testing::thrown_error([&] { onset_peak_targets(groups, 10.0, 20, {}, {1, 2}, 0.1); });
  EXPECT_EQ(e.where().field, "takes_covering");
}

TEST(TrainingInput, KeepFramesKeepsTheOnsetFrames) {
  Columns c(4);
  PieceData pd;
  pd.spatial = core::RowMatrix::Zero(4, 2);
  pd.temporal = core::RowMatrix::Zero(4, 2);
  pd.left = hand_target_data(c.view(), 4);
  pd.onset_frames = {1, 3};
  EXPECT_EQ(keep_frames(pd, {1, 1, 0, 0}).onset_frames, pd.onset_frames);
}

}  // namespace
}  // namespace midimotion::learn
