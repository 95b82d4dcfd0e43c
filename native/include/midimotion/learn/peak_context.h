// The neighbours' columns of the peak model's second stage
// (LearnParams::peak_context 1; issue 10).
//
// A performer's peaks are not independent: one who has just moved on an
// accent does not move again on the next onset 0.1 s later, and of two
// candidates close together the stronger wins. The first stage of trees
// sees one onset group's cues only; the second sees, beside the same
// inputs, the first stage's outputs at the neighbouring groups.
//
// Decisions [D]:
// - Columns, per group (times ascending, one output p per group): its own
//   p, then for each window w of kContextWindows_s the largest p of the
//   groups before it within w (t - w <= t' < t) and of those after it
//   (t < t' <= t + w); 0 where there is none. 7 columns.
// - The groups are the onset frames (learn::onset_frames), at frame / fps
//   seconds, in training and in generation alike.
// - Training (learn/train.h): the second stage learns from out-of-fold
//   first-stage outputs, each piece's from trees trained on the other
//   pieces (one piece: each half of its rows from the other half), so that
//   it learns how much the first stage's outputs on new music are worth;
//   generation uses the first stage trained on everything.
#pragma once

#include <array>
#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::learn {

inline constexpr std::array<double, 3> kContextWindows_s = {0.2, 0.4, 0.8};
inline constexpr int kPeakContextInputs = 1 + 2 * static_cast<int>(kContextWindows_s.size());

// times_s ascending (seconds), p one entry per time; throws
// core::Error(kInvalidArgument, field "p") when the lengths differ.
core::RowMatrix peak_context_columns(const std::vector<double>& times_s, const core::Vector& p);

}  // namespace midimotion::learn
