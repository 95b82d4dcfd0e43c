// The training input of train() (train.h) built from the motion analysis'
// per-frame arrays, and its restriction to some frames (held-out folds), so
// that the targets go from the analysis to the networks without leaving
// native memory.
//
// Decisions [D] taken here:
// - A hand with no valid frame on a piece, or whose valid mask does not have
//   one entry per frame of the piece, gets empty targets (0 rows, no valid
//   entries): train() skips it on that piece, as it skips a hand without
//   takes.
// - Restricting to frames keeps a frame valid only where it was valid and
//   the mask is nonzero; a hand left without a valid frame becomes empty as
//   above.
#pragma once

#include <cstdint>
#include <vector>

#include "midimotion/core/types.h"
#include "midimotion/learn/train.h"

namespace midimotion::learn {

// The per-frame targets of one hand on a piece's grid (SPEC 2): metres,
// metres^2 and [0, 1] as in HandTargetData; valid nonzero where a take
// covers the frame.
struct HandTargetColumns {
  const core::Vector& mu_m;
  const core::Vector& sigma_m;
  const core::Vector& mu_v;
  const core::Vector& sigma_v;
  const core::Vector& peak;
  const std::vector<std::uint8_t>& valid;
};

// The columns as frames x 5 targets in TargetColumn order (or empty, see
// [D]). Throws core::Error(kInvalidArgument) naming the field when a
// column's length differs from valid's.
HandTargetData hand_target_data(const HandTargetColumns& columns, Eigen::Index frames);

// `hand` with valid cleared where keep is 0 (see [D]). Throws
// core::Error(kInvalidArgument, field "mask") unless keep has one entry per
// frame of a non-empty hand.
HandTargetData keep_frames(const HandTargetData& hand, const std::vector<std::uint8_t>& keep);

// Both hands of `piece` restricted to `keep` (one entry per frame); the
// onset frames stay.
PieceData keep_frames(const PieceData& piece, const std::vector<std::uint8_t>& keep);

// The frame of each onset time (seconds, ascending; music::Features::
// onset_groups_s) on a grid of `frames` frames at `fps`: round(t fps), those
// inside [0, frames), each once [D: two groups on one frame share it].
// Throws core::Error(kInvalidArgument, field "onsets_s") for a non-finite or
// descending time.
std::vector<Eigen::Index> onset_frames(const std::vector<double>& onsets_s, double fps, Eigen::Index frames);

// The peak target of each frame of onset_frames(onsets_s, fps, frames)
// under LearnParams::peak_targets 1. Decisions [D]:
// - Each motion peak of each take (peak_times_s[k], music seconds) counts
//   once, for the onset group nearest to it (the earlier at a tie), when it
//   lies within dt_s of that group's onset; a take counts once per group.
// - The target is the count over the takes covering the group's frame
//   (takes_covering, one entry per frame), at most 1; 0 where none covers.
// So, unlike peak(t) at the frame, a peak between two close groups raises
// one of them, not both: the trees learn which onset the performer moves on.
// Throws core::Error(kInvalidArgument) naming "takes_covering" when it does
// not have one entry per frame, as onset_frames for the onsets.
core::Vector onset_peak_targets(const std::vector<double>& onsets_s, double fps, Eigen::Index frames,
                                const std::vector<std::vector<double>>& peak_times_s,
                                const std::vector<int>& takes_covering, double dt_s);

}  // namespace midimotion::learn
