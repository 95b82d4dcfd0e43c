#include "midimotion/learn/model.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <vector>
#include <nlohmann/json.hpp>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"
#include "midimotion/learn/peak_context.h"
#include "midimotion/learn/train.h"
#include "midimotion/learn/trees.h"
#include "test_util.h"

namespace midimotion::learn {
namespace {

using json = nlohmann::json;

// Two small made-up pieces whose targets depend on the features, so that
// training has something to learn; the right hand has no takes in piece 1.
std::vector<PieceData> made_up_pieces() {
  core::Rng rng(4);
  std::vector<PieceData> pieces(2);
  for (int p = 0; p < 2; ++p) {
    const Eigen::Index n = 300 + 50 * p;
    PieceData& pd = pieces[p];
    pd.spatial.resize(n, kSpatialInputs);
    pd.temporal.resize(n, kTemporalInputs);
    for (Eigen::Index i = 0; i < pd.spatial.size(); ++i) pd.spatial.data()[i] = rng.normal();
    for (Eigen::Index i = 0; i < pd.temporal.size(); ++i) pd.temporal.data()[i] = rng.uniform(0, 8);
    pd.spatial.col(5).setConstant(3.0);  // a constant input: scale 1
    for (int h = 0; h < 2; ++h) {
      HandTargetData& ht = h == 0 ? pd.left : pd.right;
      if (h == 1 && p == 1) continue;
      ht.targets.resize(n, 5);
      ht.valid.assign(n, 1);
      for (Eigen::Index i = 0; i < n; ++i) {
        ht.targets(i, kMuM) = 0.2 + 0.05 * std::tanh(pd.spatial(i, 0));
        ht.targets(i, kSigmaM) = 0.01 * (1 + std::tanh(pd.spatial(i, 1)));
        ht.targets(i, kMuV) = 0.002 * (1 + std::tanh(pd.spatial(i, 2)));
        ht.targets(i, kSigmaV) = 0.0;  // one take: no variation
        ht.targets(i, kPeak) = pd.temporal(i, 0) < 1.0 ? 0.75 : 0.0;
      }
      for (Eigen::Index i = 0; i < 40; ++i) ht.valid[i] = 0;  // trimmed start
    }
  }
  return pieces;
}

MotionStats made_up_stats() {
  MotionStats s;
  s.window_frames = 24;
  s.left = {0.55, 1.5, 20.0, core::Vec3(0.2, -0.3, 0.25)};
  s.right = {0.56, 1.4, 19.0, core::Vec3(-0.2, -0.3, 0.25)};
  return s;
}

core::LearnParams quick(int threads = 1) {
  core::LearnParams p;
  p.max_iterations = 40;
  p.threads = threads;
  p.seed = 17;
  return p;
}

Model trained_model(int threads = 1) {
  return train(made_up_pieces(), made_up_stats(), {}, {}, quick(threads));
}

TEST(Train, TrainsEveryHandWithFramesAndRecordsEverything) {
  const Model m = trained_model();
  EXPECT_TRUE(m.left.trained);
  EXPECT_TRUE(m.right.trained);
  EXPECT_EQ(m.report.left.temporal.rows, 260 + 310);
  EXPECT_EQ(m.report.right.spatial.rows, 260);
  EXPECT_EQ(m.report.frames, 650);
  EXPECT_EQ(m.report.pieces, 2);
  EXPECT_EQ(m.window_frames, 24);
  EXPECT_DOUBLE_EQ(m.left.arm_length, 0.55);
  EXPECT_DOUBLE_EQ(m.right.v_max, 1.4);
  EXPECT_EQ(m.left.centre, core::Vec3(0.2, -0.3, 0.25));
  EXPECT_LT(m.report.left.spatial.final_error, m.report.left.spatial.initial_error);
  EXPECT_LT(m.report.left.temporal.final_error, m.report.left.temporal.initial_error);
  EXPECT_EQ(m.report.left.temporal.iterations, 40);
  EXPECT_EQ(m.report.left.temporal.stop_reason, "max_iterations");
  // Standardisation: constant column keeps scale 1; target scale 1.25 x max,
  // and 1 for an all-zero target.
  EXPECT_EQ(m.left.spatial_norm.scale[5], 1.0);
  EXPECT_DOUBLE_EQ(m.left.spatial_norm.mean[5], 3.0);
  EXPECT_EQ(m.left.target_scale[kSigmaV], 1.0);
  EXPECT_GT(m.left.target_scale[kMuM], 1.25 * 0.2);
  EXPECT_LT(m.left.target_scale[kMuM], 1.25 * 0.25);
}

TEST(Train, PredictionsAreInTargetUnits) {
  const Model m = trained_model();
  const auto pieces = made_up_pieces();
  const Prediction p = m.predict(0, pieces[0].spatial, pieces[0].temporal);
  ASSERT_EQ(p.mu_m.size(), 300);
  EXPECT_GT(p.mu_m.minCoeff(), 0.0);
  EXPECT_LT(p.mu_m.maxCoeff(), m.left.target_scale[kMuM]);
  EXPECT_NEAR(p.mu_m.mean(), 0.2, 0.03);
  EXPECT_GE(p.peak.minCoeff(), 0.0);
  EXPECT_LE(p.peak.maxCoeff(), 1.0);
  EXPECT_THROW(m.predict(2, pieces[0].spatial, pieces[0].temporal), core::Error);
  EXPECT_THROW(m.predict(0, pieces[0].temporal, pieces[0].temporal), core::Error);
  Model untrained = m;
  untrained.right.trained = false;
  EXPECT_THROW(untrained.predict(1, pieces[0].spatial, pieces[0].temporal), core::Error);
}

TEST(Train, SameSeedSameModelBitForBitAlsoAcrossThreadCounts) {
  const std::string one = model_to_json(trained_model(1));
  const Model m2 = trained_model(2);
  EXPECT_EQ(m2.report.threads, 2);
  Model a = trained_model(1), b = m2;
  EXPECT_EQ(a.left.spatial.pack(), b.left.spatial.pack());
  EXPECT_EQ(a.right.temporal.pack(), b.right.temporal.pack());
  // Identical apart from timings and the thread count.
  for (Model* m : {&a, &b}) {
    m->report.threads = 0;
    m->learn.threads = 0;
    m->report.seconds = 0;
    for (HandReport* h : {&m->report.left, &m->report.right}) h->temporal.seconds = h->spatial.seconds = 0;
  }
  EXPECT_TRUE(model_to_json(a) == model_to_json(b));
  core::LearnParams other = quick();
  other.seed = 18;
  const Model c = train(made_up_pieces(), made_up_stats(), {}, {}, other);
  EXPECT_NE(c.left.spatial.pack(), a.left.spatial.pack());
}

TEST(Train, ProgressCountsAllNetworksAndCancelThrows) {
  long last = 0, total = 0;
  int calls = 0;
  train(made_up_pieces(), made_up_stats(), {}, {}, quick(2), [&](long step, long tot, double err) {
    EXPECT_TRUE(std::isfinite(err));
    last = std::max(last, step);
    total = tot;
    ++calls;
    return true;
  });
  EXPECT_EQ(total, 4 * 40);
  EXPECT_EQ(last, 4 * 40);
  EXPECT_EQ(calls, 4 * 40);
  try {
    train(made_up_pieces(), made_up_stats(), {}, {}, quick(2), [&](long step, long, double) { return step < 5; });
    FAIL() << "expected kCancelled";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kCancelled);
  }
}

TEST(Train, RefusesUnusableData) {
  auto pieces = made_up_pieces();
  for (auto& p : pieces) {
    std::fill(p.left.valid.begin(), p.left.valid.end(), 0);
    std::fill(p.right.valid.begin(), p.right.valid.end(), 0);
  }
  EXPECT_THROW(train(pieces, made_up_stats(), {}, {}, quick()), core::Error);
  pieces = made_up_pieces();
  pieces[0].temporal.conservativeResize(Eigen::NoChange, 21);
  EXPECT_THROW(train(pieces, made_up_stats(), {}, {}, quick()), core::Error);
  pieces = made_up_pieces();
  pieces[0].left.valid.pop_back();
  EXPECT_THROW(train(pieces, made_up_stats(), {}, {}, quick()), core::Error);
  core::LearnParams bad = quick();
  bad.hidden_units = 0;
  EXPECT_THROW(train(made_up_pieces(), made_up_stats(), {}, {}, bad), core::Error);
}

// Every 7th frame an onset group, some of them in the trimmed start.
std::vector<PieceData> pieces_with_onsets() {
  auto pieces = made_up_pieces();
  for (auto& pd : pieces)
    for (Eigen::Index i = 0; i < pd.spatial.rows(); i += 7) pd.onset_frames.push_back(i);
  return pieces;
}

// `pieces` with only the usable frames where keep(hand targets, frame) holds
// still usable; rows[h] counts them per hand.
std::vector<PieceData> usable_only_where(const std::vector<PieceData>& pieces,
                                         const std::function<bool(const HandTargetData&, Eigen::Index)>& keep,
                                         std::array<long, 2>& rows) {
  auto out = pieces;
  for (auto& pd : out)
    for (int h = 0; h < 2; ++h) {
      HandTargetData& ht = h == 0 ? pd.left : pd.right;
      for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(ht.valid.size()); ++i) {
        ht.valid[i] = ht.valid[i] && keep(ht, i);
        rows[h] += ht.valid[i];
      }
    }
  return out;
}

TEST(Train, PeakRowsOneTrainsTheTemporalNetworkOnTheUsableOnsetFramesOnly) {
  const auto pieces = pieces_with_onsets();
  core::LearnParams lp = quick();
  lp.peak_rows = 1;
  const Model onsets = train(pieces, made_up_stats(), {}, {}, lp);
  // The reference: every-frame training on examples whose only usable frames
  // are the usable onset frames gives the same temporal network, bit for bit.
  std::array<long, 2> rows{0, 0};
  const auto reduced =
      usable_only_where(pieces, [](const HandTargetData&, Eigen::Index i) { return i % 7 == 0; }, rows);
  const Model reference = train(reduced, made_up_stats(), {}, {}, quick());
  const Model every_frame = train(pieces, made_up_stats(), {}, {}, quick());
  for (int h = 0; h < 2; ++h) {
    EXPECT_EQ(onsets.hand(h).temporal.w1, reference.hand(h).temporal.w1);
    EXPECT_EQ(onsets.hand(h).temporal.w2, reference.hand(h).temporal.w2);
    EXPECT_EQ(onsets.hand(h).temporal_norm.mean, reference.hand(h).temporal_norm.mean);
    // The spatial network still learns from every usable frame.
    EXPECT_EQ(onsets.hand(h).spatial.w1, every_frame.hand(h).spatial.w1);
  }
  EXPECT_EQ(onsets.report.left.temporal.rows, rows[0]);
  EXPECT_EQ(onsets.report.right.temporal.rows, rows[1]);
  EXPECT_EQ(onsets.report.left.spatial.rows, 260 + 310);
  EXPECT_EQ(onsets.learn.peak_rows, 1);
}

TEST(Train, AmplitudeRowsOneTrainsTheSpatialNetworkOnThePeakFramesOnly) {
  // made_up_pieces: target peak(t) 0.75 where temporal column 0 < 1 (about
  // one frame in eight), 0 elsewhere.
  const auto pieces = made_up_pieces();
  core::LearnParams lp = quick();
  lp.amplitude_rows = 1;
  const Model at_peaks = train(pieces, made_up_stats(), {}, {}, lp);
  // The reference: every-frame training on examples whose only usable frames
  // are those with target peak(t) >= 1/2 gives the same spatial network,
  // standardisation and target scales, bit for bit.
  std::array<long, 2> rows{0, 0};
  const auto reduced = usable_only_where(
      pieces, [](const HandTargetData& ht, Eigen::Index i) { return ht.targets(i, kPeak) >= 0.5; }, rows);
  ASSERT_GT(rows[0], 20);
  ASSERT_LT(rows[0], 570 / 4);
  const Model reference = train(reduced, made_up_stats(), {}, {}, quick());
  const Model every_frame = train(pieces, made_up_stats(), {}, {}, quick());
  for (int h = 0; h < 2; ++h) {
    EXPECT_EQ(at_peaks.hand(h).spatial.w1, reference.hand(h).spatial.w1);
    EXPECT_EQ(at_peaks.hand(h).spatial.w2, reference.hand(h).spatial.w2);
    EXPECT_EQ(at_peaks.hand(h).spatial_norm.mean, reference.hand(h).spatial_norm.mean);
    EXPECT_EQ(at_peaks.hand(h).target_scale, reference.hand(h).target_scale);
    // The peak model still learns from every usable frame.
    EXPECT_EQ(at_peaks.hand(h).temporal.w1, every_frame.hand(h).temporal.w1);
  }
  EXPECT_EQ(at_peaks.report.left.spatial.rows, rows[0]);
  EXPECT_EQ(at_peaks.report.right.spatial.rows, rows[1]);
  EXPECT_EQ(at_peaks.report.left.temporal.rows, 260 + 310);
  // The hand's usable frames are all of them, whichever rows a network takes.
  EXPECT_EQ(at_peaks.report.left.usable_frames, 260 + 310);
  EXPECT_EQ(at_peaks.report.right.usable_frames, every_frame.report.right.spatial.rows);
  EXPECT_EQ(at_peaks.learn.amplitude_rows, 1);
  // A hand without a frame at a peak learns from every usable frame.
  auto no_peaks = pieces;
  for (auto& pd : no_peaks)
    for (HandTargetData* ht : {&pd.left, &pd.right})
      if (ht->targets.rows() > 0) ht->targets.col(kPeak).setZero();
  const Model flat = train(no_peaks, made_up_stats(), {}, {}, lp);
  const Model flat_every = train(no_peaks, made_up_stats(), {}, {}, quick());
  EXPECT_EQ(flat.left.spatial.w1, flat_every.left.spatial.w1);
  EXPECT_EQ(flat.report.left.spatial.rows, 260 + 310);
}

// The error train() throws.
core::Error train_error(const std::vector<PieceData>& pieces, const core::MusicParams& music,
                        const core::LearnParams& learn) {
  return testing::thrown_error([&] { train(pieces, made_up_stats(), music, {}, learn); });
}

TEST(Train, PeakRowsOneRefusesCausalInputsBadOnsetFramesAndNoOnsetOnAUsableFrame) {
  core::LearnParams lp = quick();
  lp.peak_rows = 1;
  core::MusicParams causal;
  causal.causal = 1;
  core::Error e = train_error(pieces_with_onsets(), causal, lp);
  EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
  EXPECT_EQ(e.where().field, "learn.peak_rows");
  for (const std::vector<Eigen::Index>& bad : {std::vector<Eigen::Index>{5, 3}, std::vector<Eigen::Index>{1000},
                                               std::vector<Eigen::Index>{4, 4}}) {
    auto pieces = pieces_with_onsets();
    pieces[1].onset_frames = bad;
    e = train_error(pieces, {}, lp);
    EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidArgument);
    EXPECT_EQ(e.where().field, "pieces[1].onset_frames");
  }
  auto trimmed = made_up_pieces();
  for (auto& pd : trimmed) pd.onset_frames = {0, 10, 39};  // all in the trimmed start
  e = train_error(trimmed, {}, lp);
  EXPECT_EQ(e.kind(), core::ErrorKind::kInvalidData);
  EXPECT_EQ(e.where().field, "left");
  lp.peak_rows = 2;
  EXPECT_EQ(train_error(pieces_with_onsets(), {}, lp).where().field, "LearnParams.peak_rows");
}

TEST(Train, PeakTargetsOneTrainsOnEachHandsOnsetPeakTargets) {
  // The reference: the same onset rows with the frames' peak(t) replaced by
  // the onset targets gives the same temporal network, bit for bit.
  auto pieces = pieces_with_onsets();
  auto replaced = pieces;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (int h = 0; h < 2; ++h) {
      HandTargetData& ht = h == 0 ? pieces[p].left : pieces[p].right;
      HandTargetData& ref = h == 0 ? replaced[p].left : replaced[p].right;
      if (ht.valid.empty()) continue;
      ht.onset_peak.resize(static_cast<Eigen::Index>(pieces[p].onset_frames.size()));
      for (Eigen::Index k = 0; k < ht.onset_peak.size(); ++k) {
        ht.onset_peak(k) = (k % 3 == 0) ? 0.25 * static_cast<double>(h + 1) : 0.0;
        ref.targets(pieces[p].onset_frames[static_cast<std::size_t>(k)], kPeak) = ht.onset_peak(k);
      }
    }
  core::LearnParams lp = quick();
  lp.peak_rows = 1;
  const Model reference = train(replaced, made_up_stats(), {}, {}, lp);
  lp.peak_targets = 1;
  const Model m = train(pieces, made_up_stats(), {}, {}, lp);
  for (int h = 0; h < 2; ++h) {
    EXPECT_EQ(m.hand(h).temporal.w1, reference.hand(h).temporal.w1);
    EXPECT_EQ(m.hand(h).temporal.w2, reference.hand(h).temporal.w2);
    EXPECT_EQ(m.hand(h).spatial.w1, reference.hand(h).spatial.w1);  // peak(t) is not a spatial target
  }
  EXPECT_EQ(m.learn.peak_targets, 1);
  // Refused: a hand without its onset targets, a non-finite one, and
  // peak_targets 1 without onset rows.
  auto missing = pieces;
  missing[1].left.onset_peak.resize(0);
  EXPECT_EQ(train_error(missing, {}, lp).where().field, "pieces[1].left.onset_peak");
  auto nan = pieces;
  nan[0].right.onset_peak(7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(train_error(nan, {}, lp).where().field, "pieces[0].right.onset_peak");
  lp.peak_rows = 0;
  EXPECT_EQ(train_error(pieces, {}, lp).where().field, "LearnParams.peak_targets");
}

core::LearnParams with_trees() {
  core::LearnParams lp = quick();
  lp.peak_model = 1;
  lp.tree_rounds = 30;
  return lp;
}

TEST(Train, PeakModelOneBoostsTreesOnTheTemporalRowsAndPredictsWithThem) {
  const auto pieces = made_up_pieces();
  long last = 0, total = 0;
  const Model m = train(pieces, made_up_stats(), {}, {}, with_trees(), [&](long step, long all, double) {
    last = step, total = all;
    return true;
  });
  EXPECT_EQ(last, total);  // the trees count as the network's iterations would
  // The reference: the same trees boosted directly on the left hand's
  // usable rows, standardised, and its targets.
  core::RowMatrix x(260 + 310, kTemporalInputs);
  core::Vector t(x.rows());
  Eigen::Index r = 0;
  for (const PieceData& pd : pieces)
    for (Eigen::Index i = 0; i < pd.temporal.rows(); ++i)
      if (pd.left.valid[static_cast<std::size_t>(i)]) x.row(r) = pd.temporal.row(i), t(r++) = pd.left.targets(i, kPeak);
  TreeOptions o;
  o.rounds = 30;
  const TreeEnsemble ref = boost_trees(Standardisation::fit(x).apply(x), t, o);
  const TreeEnsemble& got = m.left.temporal_trees;
  ASSERT_EQ(got.trees.size(), 30u);
  EXPECT_EQ(got.base, ref.base);
  for (std::size_t k = 0; k < 30; ++k) {
    EXPECT_EQ(got.trees[k].feature, ref.trees[k].feature);
    EXPECT_EQ(got.trees[k].value, ref.trees[k].value);
  }
  const Prediction p = m.predict(0, pieces[0].spatial, pieces[0].temporal);
  const core::Vector expected = ref.evaluate(m.left.temporal_norm.apply(pieces[0].temporal)).cwiseMax(0.0).cwiseMin(1.0);
  EXPECT_EQ(p.peak, expected);
  EXPECT_EQ(m.report.left.temporal.iterations, 30);
  EXPECT_EQ(m.report.left.temporal.rows, 260 + 310);
  EXPECT_EQ(m.report.left.temporal.stop_reason, "max_iterations");
  EXPECT_LT(m.report.left.temporal.final_error, m.report.left.temporal.initial_error);
  // The targets step at temporal input 0 < 1: the trees find it.
  EXPECT_EQ(got.trees[0].feature[0], 0);
}

core::LearnParams with_context() {  // trees that fit the few onset rows closely
  core::LearnParams lp = with_trees();
  lp.peak_rows = 1;
  lp.peak_context = 1;
  lp.tree_shrinkage = 0.3;
  lp.tree_min_leaf = 5;
  return lp;
}

// Onset targets with a refractory habit: a peak where temporal input 0 is
// below 4 (half the onsets), unless the previous onset (7 frames, 0.117 s,
// before) had one: something the first stage, which sees one onset's
// inputs, cannot know.
std::vector<PieceData> refractory_pieces() {
  auto pieces = pieces_with_onsets();
  for (PieceData& pd : pieces)
    for (HandTargetData* ht : {&pd.left, &pd.right}) {
      if (ht->valid.empty()) continue;
      bool before = false;
      for (const Eigen::Index i : pd.onset_frames) {
        const bool cue = pd.temporal(i, 0) < 4.0;
        ht->targets(i, kPeak) = cue && !before ? 0.75 : 0.0;
        before = cue;
      }
    }
  return pieces;
}

TEST(Train, PeakContextOneAddsASecondStageThatSeesTheFirstAtTheNeighbours) {
  const auto pieces = refractory_pieces();
  const std::vector<PieceData> first_piece{pieces[0]};  // one piece: each half's outputs from the other
  const Model m = train(first_piece, made_up_stats(), {}, {}, with_context());
  const TreeEnsemble& second = m.left.temporal_context;
  EXPECT_EQ(second.inputs, kTemporalInputs + kPeakContextInputs);
  EXPECT_EQ(second.trees.size(), 30u);
  // On the other piece, onset_peaks is the second stage on the standardised
  // inputs and the context columns of the first stage's outputs.
  const PieceData& pd = pieces[1];
  std::vector<Eigen::Index> frames;
  std::vector<double> times;
  for (const Eigen::Index i : pd.onset_frames)
    if (pd.left.valid[static_cast<std::size_t>(i)]) {
      frames.push_back(i);
      times.push_back(static_cast<double>(i) / 60.0);
    }
  core::RowMatrix rows(static_cast<Eigen::Index>(frames.size()), kTemporalInputs);
  core::Vector target(rows.rows());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    rows.row(static_cast<Eigen::Index>(k)) = pd.temporal.row(frames[k]);
    target(static_cast<Eigen::Index>(k)) = pd.left.targets(frames[k], kPeak);
  }
  const core::RowMatrix xt = m.left.temporal_norm.apply(rows);
  const core::Vector first = m.left.temporal_trees.evaluate(xt).cwiseMax(0.0).cwiseMin(1.0);
  core::RowMatrix x2(xt.rows(), xt.cols() + kPeakContextInputs);
  x2 << xt, peak_context_columns(times, first);
  const core::Vector want = second.evaluate(x2).cwiseMax(0.0).cwiseMin(1.0);
  EXPECT_EQ(m.onset_peaks(0, pd.temporal, frames, 60.0), want);
  // The habit depends on the previous onset: on the piece it did not see,
  // the second stage follows it better than the first.
  EXPECT_LT((want - target).squaredNorm(), 0.8 * (first - target).squaredNorm());
  // Without the context the same call gives the same first stage alone.
  core::LearnParams lp = with_context();
  lp.peak_context = 0;
  const Model one = train(first_piece, made_up_stats(), {}, {}, lp);
  EXPECT_EQ(one.left.temporal_trees.trees[0].value, m.left.temporal_trees.trees[0].value);
  EXPECT_EQ(one.onset_peaks(0, pd.temporal, frames, 60.0), first);
  // Refused: without trees at onset rows, and frames out of order.
  lp = with_context();
  lp.peak_model = 0;
  EXPECT_EQ(train_error(pieces, {}, lp).where().field, "LearnParams.peak_context");
  EXPECT_EQ(testing::thrown_error([&] { m.onset_peaks(0, pd.temporal, {7, 0}, 60.0); }).where().field, "frames");
}

// ---- JSON ------------------------------------------------------------------

TEST(ModelJson, RoundTripIsExact) {
  const Model m = trained_model();
  const std::string text = model_to_json(m);
  const Model back = model_from_json(text, "model.json");
  EXPECT_TRUE(model_to_json(back) == text);
  EXPECT_EQ(back.left.spatial.w1, m.left.spatial.w1);  // every bit
  EXPECT_EQ(back.right.temporal_norm.scale, m.right.temporal_norm.scale);
  EXPECT_EQ(back.learn.seed, 17u);
  EXPECT_EQ(back.report.left.usable_frames, 260 + 310);
  json doc = json::parse(text);
  EXPECT_EQ(doc["format"], "midimotion-model");
  EXPECT_EQ(doc["version"], 1);
  // A file written before the report kept the usable frames reads -1 (unknown).
  doc["report"]["left"].erase("usable_frames");
  EXPECT_EQ(model_from_json(doc.dump(), "old.json").report.left.usable_frames, -1);
}

// The text of the small thesis model most JSON tests edit.
const std::string& thesis_text() {
  static const std::string text = model_to_json(trained_model());
  return text;
}

// Loads `base` (the thesis model's text) after `edit` and expects an error of
// `kind` naming `field`.
void expect_refused(const std::function<void(json&)>& edit, const std::string& field,
                    core::ErrorKind kind = core::ErrorKind::kCorrupt, const std::string& base = thesis_text()) {
  json doc = json::parse(base);
  edit(doc);
  try {
    model_from_json(doc.dump(), "edited.json");
    ADD_FAILURE() << "accepted a model with a bad " << field;
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, field) << e.what();
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(e.where().path, "edited.json");
  }
}

TEST(ModelJson, TreesRoundTripExactlyAndBadNodesNameTheirPath) {
  const Model m = train(made_up_pieces(), made_up_stats(), {}, {}, with_trees());
  const std::string text = model_to_json(m);
  const Model back = model_from_json(text, "trees.json");
  EXPECT_EQ(model_to_json(back), text);
  EXPECT_EQ(back.predict(1, made_up_pieces()[0].spatial, made_up_pieces()[0].temporal).peak,
            m.predict(1, made_up_pieces()[0].spatial, made_up_pieces()[0].temporal).peak);
  auto refused = [&](const std::function<void(json&)>& edit, const std::string& field) {
    expect_refused(edit, field, core::ErrorKind::kCorrupt, text);
  };
  const std::string tree0 = "hands.left.temporal.trees[0]";
  refused([](json& d) { d["hands"]["left"]["temporal"]["trees"][0]["left"][0] = 0; }, tree0 + ".left[0]");
  refused([](json& d) { d["hands"]["left"]["temporal"]["trees"][0]["right"][0] = 99; }, tree0 + ".right[0]");
  refused([](json& d) { d["hands"]["left"]["temporal"]["trees"][0]["feature"][0] = 22; }, tree0 + ".feature[0]");
  refused([](json& d) { d["hands"]["left"]["temporal"]["trees"][0]["value"].erase(0); }, tree0 + ".value");
  refused([](json& d) { d["hands"]["left"]["temporal"]["trees"] = json::array(); }, "hands.left.temporal.trees");
  refused([](json& d) { d["hands"]["left"]["temporal"]["base"] = "x"; }, "hands.left.temporal.base");
  refused([](json& d) { d["learn"]["peak_model"] = 0; }, "hands.left.temporal.base");  // trees are not a network
  Model no_trees = m;
  no_trees.left.temporal_trees = {};
  EXPECT_EQ(testing::thrown_error([&] { model_to_json(no_trees); }).where().field, "hands.left.temporal");
  EXPECT_EQ(testing::thrown_error([&] { no_trees.predict(0, made_up_pieces()[0].spatial, made_up_pieces()[0].temporal); })
                .where().field,
            "hands.left.temporal");
}

TEST(ModelJson, TheSecondStageRoundTripsAndIsRequiredExactlyWithPeakContext) {
  const auto pieces = pieces_with_onsets();
  const Model m = train(pieces, made_up_stats(), {}, {}, with_context());
  const std::string text = model_to_json(m);
  const Model back = model_from_json(text, "context.json");
  EXPECT_EQ(model_to_json(back), text);
  EXPECT_EQ(back.onset_peaks(1, pieces[0].temporal, pieces[0].onset_frames, 60.0),
            m.onset_peaks(1, pieces[0].temporal, pieces[0].onset_frames, 60.0));
  auto refused = [&](const std::function<void(json&)>& edit, const std::string& field) {
    expect_refused(edit, field, core::ErrorKind::kCorrupt, text);
  };
  refused([](json& d) { d["hands"]["left"]["temporal"].erase("context"); }, "hands.left.temporal.context");
  refused([](json& d) { d["hands"]["left"]["temporal"]["context"]["inputs"] = 22; },
          "hands.left.temporal.context.inputs");
  refused([](json& d) { d["learn"]["peak_context"] = 0; }, "hands.left.temporal.context");
  Model no_second = m;
  no_second.right.temporal_context = {};
  EXPECT_EQ(testing::thrown_error([&] { model_to_json(no_second); }).where().field, "hands.right.temporal");
  EXPECT_EQ(testing::thrown_error([&] { no_second.onset_peaks(1, pieces[0].temporal, {0}, 60.0); }).where().field,
            "hands.right.temporal");
}

TEST(ModelJson, SaveIsAtomicAndLoadReadsIt) {
  const Model m = trained_model();
  const auto dir = std::filesystem::temp_directory_path() / "midimotion_model_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "m.json").string();
  save_model(m, path);
  // Nothing but the model is left beside it (no temporary file).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  EXPECT_EQ(model_to_json(load_model(path)), model_to_json(m));
  EXPECT_THROW(save_model(m, (dir / "no_such_dir" / "m.json").string()), core::Error);
  EXPECT_THROW(load_model((dir / "missing.json").string()), core::Error);
  try {  // a folder is an I/O error naming it, not an empty "not JSON" text
    load_model(dir.string());
    ADD_FAILURE() << "a folder loaded";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kIo) << e.what();
    EXPECT_EQ(e.where().path, dir.string());
  }
  std::filesystem::remove_all(dir);
}


TEST(ModelJson, RefusesWrongFormatOrVersion) {
  EXPECT_THROW(model_from_json("not json", "x"), core::Error);
  try {
    model_from_json("{\"a\": [1, 2,, 3]}", "x");
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kNotFormat);
    EXPECT_GE(e.where().byte_offset, 10);
  }
  expect_refused([](json& d) { d["format"] = "midimotion-takes"; }, "format", core::ErrorKind::kNotFormat);
  expect_refused([](json& d) { d.erase("format"); }, "format", core::ErrorKind::kNotFormat);
  expect_refused([](json& d) { d["version"] = 2; }, "version", core::ErrorKind::kUnsupported);
  expect_refused([](json& d) { d["version"] = "1"; }, "version");
  expect_refused([](json& d) { d.erase("version"); }, "version");
}

TEST(ModelJson, RefusesMissingOrUnknownFields) {
  expect_refused([](json& d) { d.erase("music"); }, "music");
  expect_refused([](json& d) { d["motion"].erase("peak_dt_s"); }, "motion.peak_dt_s");
  expect_refused([](json& d) { d["learn"]["speed"] = 1; }, "learn.speed");
  expect_refused([](json& d) { d["hands"].erase("right"); }, "hands.right");
  expect_refused([](json& d) { d["hands"]["left"].erase("v_max"); }, "hands.left.v_max");
  expect_refused([](json& d) { d["hands"]["left"]["spatial"].erase("b2"); }, "hands.left.spatial.b2");
  expect_refused([](json& d) { d["hands"]["left"]["extra"] = 1; }, "hands.left.extra");
  expect_refused([](json& d) { d["report"]["left"]["temporal"].erase("rows"); }, "report.left.temporal.rows");
  expect_refused([](json& d) { d["surprise"] = true; }, "surprise");
}

TEST(ModelJson, FileWithoutTheLaterFieldsIsAThesisModel) {
  const Model m = trained_model();
  json doc = json::parse(model_to_json(m));
  doc["music"].erase("note_cues");
  doc["music"].erase("piece_normalise");
  doc["learn"].erase("preset");
  for (const char* f : {"peak_rows", "peak_model", "amplitude_rows", "tree_rounds", "tree_depth", "tree_shrinkage",
                        "tree_min_leaf"})
    doc["learn"].erase(f);
  const Model back = model_from_json(doc.dump(), "old.json");
  EXPECT_EQ(back.learn.peak_rows, 0);
  EXPECT_EQ(back.learn.peak_model, 0);
  EXPECT_EQ(back.learn.amplitude_rows, 0);
  EXPECT_EQ(back.learn.tree_rounds, core::LearnParams{}.tree_rounds);
  EXPECT_EQ(back.music.note_cues, 0);
  EXPECT_EQ(back.music.piece_normalise, 0);
  EXPECT_EQ(back.learn.preset, 0);
  EXPECT_EQ(back.left.spatial.w1, m.left.spatial.w1);
  expect_refused([](json& d) { d["music"]["note_cues"] = 2; }, "music.note_cues");
  expect_refused([](json& d) { d["learn"]["peak_rows"] = 2; }, "learn.peak_rows");
  expect_refused([](json& d) { d["learn"]["amplitude_rows"] = 2; }, "learn.amplitude_rows");
  Model onsets = m;
  onsets.learn.peak_rows = 1;
  EXPECT_EQ(model_from_json(model_to_json(onsets), "new.json").learn.peak_rows, 1);
}

TEST(Train, NoteCuesWidenBothNetworksAndTheModelChecksTheWidth) {
  core::MusicParams cues;
  cues.note_cues = 1;
  std::vector<PieceData> pieces = made_up_pieces();
  // Thesis-width inputs are refused under note_cues, naming the piece.
  try {
    train(pieces, made_up_stats(), cues, core::MotionParams{}, quick());
    ADD_FAILURE() << "accepted 41 columns with note_cues";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "pieces[0].spatial");
  }
  for (PieceData& pd : pieces) {
    for (core::RowMatrix* x : {&pd.spatial, &pd.temporal}) {
      core::RowMatrix wide(x->rows(), x->cols() + core::kNoteCueInputs);
      wide << *x, core::RowMatrix::Constant(x->rows(), core::kNoteCueInputs, 0.5);
      *x = wide;
    }
  }
  const Model m = train(pieces, made_up_stats(), cues, core::MotionParams{}, quick());
  EXPECT_EQ(m.left.temporal.inputs(), kTemporalInputs + core::kNoteCueInputs);
  EXPECT_EQ(m.left.spatial.inputs(), kSpatialInputs + core::kNoteCueInputs);
  const Model back = model_from_json(model_to_json(m), "cues.json");
  EXPECT_EQ(back.left.spatial.w1, m.left.spatial.w1);
  EXPECT_NO_THROW(back.predict(0, pieces[0].spatial, pieces[0].temporal));
  EXPECT_THROW(back.predict(0, pieces[0].spatial.leftCols(kSpatialInputs),
                            pieces[0].temporal.leftCols(kTemporalInputs)), core::Error);
}

TEST(ModelJson, RefusesWrongShapes) {
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["w1"].erase(3); }, "hands.left.spatial.w1");
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["w1"][3].erase(2); },
                 "hands.left.spatial.w1[3]");
  expect_refused([](json& d) { d["hands"]["right"]["temporal"]["mean"].push_back(0.0); },
                 "hands.right.temporal.mean");
  expect_refused([](json& d) { d["hands"]["left"]["centre"] = json::array({1, 2}); }, "hands.left.centre");
  expect_refused([](json& d) { d["hands"]["left"]["temporal"]["inputs"] = 23; }, "hands.left.temporal.inputs");
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["outputs"] = 3; }, "hands.left.spatial.outputs");
  expect_refused([](json& d) { d["learn"]["hidden_units"] = 7; }, "hands.left.temporal.hidden");
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["b1"] = 0.5; }, "hands.left.spatial.b1");
}

TEST(ModelJson, RefusesBadNumbers) {
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["w1"][3][2] = nullptr; },
                 "hands.left.spatial.w1[3][2]");
  expect_refused([](json& d) { d["hands"]["left"]["spatial"]["w1"][3][2] = "0.1"; },
                 "hands.left.spatial.w1[3][2]");
  expect_refused([](json& d) { d["hands"]["right"]["temporal"]["scale"][0] = 0.0; },
                 "hands.right.temporal.scale[0]");
  expect_refused([](json& d) { d["hands"]["right"]["target_scale"][1] = -1.0; }, "hands.right.target_scale[1]");
  expect_refused([](json& d) { d["hands"]["left"]["a_max"] = -2.0; }, "hands.left.a_max");
  expect_refused([](json& d) { d["music"]["kappa"] = 1.5; }, "music.kappa");
  expect_refused([](json& d) { d["learn"]["seed"] = -1; }, "learn.seed");
  expect_refused([](json& d) { d["learn"]["max_iterations"] = 2.5; }, "learn.max_iterations");
  expect_refused([](json& d) { d["window_frames"] = -4; }, "window_frames");
  expect_refused([](json& d) { d["motion"]["hump_windows"] = 2; }, "motion.hump_windows");
  expect_refused([](json& d) { d["report"]["left"]["usable_frames"] = -2; }, "report.left.usable_frames");
  expect_refused([](json& d) { d["hands"]["left"]["trained"] = 1; }, "hands.left.trained");
  expect_refused([](json& d) { d["report"]["right"]["spatial"]["stop_reason"] = "tired"; },
                 "report.right.spatial.stop_reason");
  // Non-finite numbers cannot be written either.
  Model m = trained_model();
  m.left.spatial.w1(3, 2) = std::nan("");
  try {
    model_to_json(m);
    ADD_FAILURE() << "wrote a NaN";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().field, "hands.left.spatial.w1[3][2]");
  }
}

TEST(ModelJson, UntrainedHandHasNoNetworks) {
  Model m = trained_model();
  m.right.trained = false;
  const std::string text = model_to_json(m);
  const Model back = model_from_json(text);
  EXPECT_FALSE(back.right.trained);
  json doc = json::parse(text);
  EXPECT_FALSE(doc["hands"]["right"].contains("spatial"));
  doc["hands"]["right"]["spatial"] = doc["hands"]["left"]["spatial"];
  EXPECT_THROW(model_from_json(doc.dump()), core::Error);
}

}  // namespace
}  // namespace midimotion::learn

namespace midimotion::learn {
namespace {

// A number beyond double's range inside the text (JSON's out_of_range, not a
// syntax error) is a core::Error naming the element it is in.
TEST(ModelJson, NumberOverflowIsACoreErrorWithItsJsonPath) {
  const std::string base = model_to_json(trained_model());
  json doc = json::parse(base);
  doc["hands"]["left"]["spatial"]["w1"][3][2] = 123456.0;
  std::string text = doc.dump();
  const auto at = text.find("123456.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "1e999");
  try {
    model_from_json(text, "overflow.json");
    ADD_FAILURE() << "accepted 1e999";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kCorrupt) << e.what();
    EXPECT_EQ(e.where().path, "overflow.json");
    EXPECT_EQ(e.where().field, "hands.left.spatial.w1[3][2]") << e.what();
  }
}

}  // namespace
}  // namespace midimotion::learn
