// Training all networks of a model (SPEC 4) from per-piece music features
// and motion targets, the networks in parallel threads.
#pragma once

#include <array>
#include <vector>

#include "midimotion/core/params.h"
#include "midimotion/core/progress.h"
#include "midimotion/learn/model.h"

namespace midimotion::learn {

// A frame at a performer's peak: its target peak(t) (the fraction of
// covering takes with a peak within +-dt) is at least this. The rows of
// LearnParams::amplitude_rows 1, and the frames the held-out check scores
// the oscillation size on (midimotion.training.AT_PEAK).
inline constexpr double kAtPeak = 0.5;

// Motion targets of one hand on a piece's frame grid (SPEC 2), columns
// mu_m, sigma_m, mu_v, sigma_v (metres, metres^2) and peak ([0, 1]).
struct HandTargetData {
  core::RowMatrix targets;        // frames x 5, or 0 rows when the hand has no takes
  std::vector<std::uint8_t> valid;  // frames entries; nonzero = use this frame
  // The peak target of each of PieceData::onset_frames under
  // LearnParams::peak_targets 1 ([0, 1]; training_input.h,
  // onset_peak_targets); empty when not made.
  core::Vector onset_peak;
};

struct PieceData {
  core::RowMatrix spatial;   // frames x 41
  core::RowMatrix temporal;  // frames x 22
  HandTargetData left, right;
  // The frames of the music's onset groups (training_input.h, onset_frames):
  // ascending, each once, in [0, frames). The peak model's rows when
  // LearnParams::peak_rows is 1; unused otherwise.
  std::vector<Eigen::Index> onset_frames;
};

struct HandMotionStats {
  double arm_length = 0.0, v_max = 0.0, a_max = 0.0;
  core::Vec3 centre = core::Vec3::Zero();
  double depth_mean_rad = 0.0, depth_sd_rad = 0.0;  // motion/analysis.h, HandStats
};

struct MotionStats {
  int window_frames = 0;
  HandMotionStats left, right;
};

// Trains the peak model (the temporal network) and the spatial network of
// each hand that has valid frames (with learn.peak_rows 1 [D, issue 10], the peak model only on
// the valid frames of PieceData::onset_frames: whether the performer peaks
// at an onset group, learned from the groups themselves, not from every
// frame between them; with learn.peak_model 1 as boosted regression trees,
// learn/trees.h, on the same standardised rows, their rounds counted in
// progress as max_iterations steps; with learn.amplitude_rows 1 the spatial
// network only on the valid frames whose target peak(t) is at least 1/2,
// every valid frame when none is), each network from its own seed derived from learn.seed, on
// learn.threads threads (0 = hardware). The result does not depend on the
// thread count. progress(step, total, error) is called from worker threads
// (one call at a time) with step = iterations done over all networks and
// total = their sum of iteration limits; returning false cancels all and
// throws Error(kCancelled). Throws kInvalidArgument on inconsistent shapes
// or parameters (peak_rows 1 with music.causal: live inputs have no whole
// file to find the groups in), kInvalidData when no hand has a valid frame or
// (peak_rows 1) a hand with valid frames has none at an onset group.
Model train(const std::vector<PieceData>& pieces, const MotionStats& stats,
            const core::MusicParams& music, const core::MotionParams& motion,
            const core::LearnParams& learn, const core::ProgressFn& progress = {});

// The column of the targets matrix of each output.
enum TargetColumn : int { kMuM = 0, kSigmaM = 1, kMuV = 2, kSigmaV = 3, kPeak = 4 };

}  // namespace midimotion::learn
