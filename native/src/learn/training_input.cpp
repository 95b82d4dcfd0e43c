#include "midimotion/learn/training_input.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::learn {

namespace {

bool any_valid(const std::vector<std::uint8_t>& valid) {
  return std::any_of(valid.begin(), valid.end(), [](std::uint8_t v) { return v != 0; });
}

}  // namespace

HandTargetData hand_target_data(const HandTargetColumns& c, Eigen::Index frames) {
  HandTargetData out;
  const auto n = static_cast<Eigen::Index>(c.valid.size());
  const core::Vector* columns[5] = {&c.mu_m, &c.sigma_m, &c.mu_v, &c.sigma_v, &c.peak};
  const char* names[5] = {"mu_m", "sigma_m", "mu_v", "sigma_v", "peak"};
  static_assert(kMuM == 0 && kSigmaM == 1 && kMuV == 2 && kSigmaV == 3 && kPeak == 4, "column order");
  for (int k = 0; k < 5; ++k)
    if (columns[k]->size() != n)
      throw core::Error(core::ErrorKind::kInvalidArgument, "must have one entry per frame (as valid)",
                        core::Location{{}, -1, -1, names[k]});
  if (n != frames || !any_valid(c.valid)) return out;
  out.targets.resize(n, 5);
  for (int k = 0; k < 5; ++k) out.targets.col(k) = *columns[k];
  out.valid = c.valid;
  return out;
}

HandTargetData keep_frames(const HandTargetData& hand, const std::vector<std::uint8_t>& keep) {
  if (hand.valid.empty()) return hand;
  if (keep.size() != hand.valid.size())
    throw core::Error(core::ErrorKind::kInvalidArgument,
                      "must have one entry per frame (" + std::to_string(hand.valid.size()) + ")",
                      core::Location{{}, -1, -1, "mask"});
  HandTargetData out = hand;
  for (std::size_t i = 0; i < keep.size(); ++i) out.valid[i] = (hand.valid[i] != 0 && keep[i] != 0) ? 1 : 0;
  if (!any_valid(out.valid)) return {};
  return out;
}

PieceData keep_frames(const PieceData& piece, const std::vector<std::uint8_t>& keep) {
  PieceData out;
  out.spatial = piece.spatial;
  out.temporal = piece.temporal;
  out.left = keep_frames(piece.left, keep);
  out.right = keep_frames(piece.right, keep);
  out.onset_frames = piece.onset_frames;
  return out;
}

std::vector<Eigen::Index> onset_frames(const std::vector<double>& onsets_s, double fps, Eigen::Index frames) {
  std::vector<Eigen::Index> out;
  for (std::size_t k = 0; k < onsets_s.size(); ++k) {
    const double t = onsets_s[k];
    if (!std::isfinite(t) || (k > 0 && t < onsets_s[k - 1]))
      throw core::Error(core::ErrorKind::kInvalidArgument,
                        "must be finite and ascending (entry " + std::to_string(k) + ")",
                        core::Location{{}, -1, -1, "onsets_s"});
    const double x = std::round(t * fps);
    if (x < 0.0 || x >= static_cast<double>(frames)) continue;
    const auto i = static_cast<Eigen::Index>(x);
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

core::Vector onset_peak_targets(const std::vector<double>& onsets_s, double fps, Eigen::Index frames,
                                const std::vector<std::vector<double>>& peak_times_s,
                                const std::vector<int>& takes_covering, double dt_s) {
  const std::vector<Eigen::Index> at = onset_frames(onsets_s, fps, frames);
  if (static_cast<Eigen::Index>(takes_covering.size()) != frames)
    throw core::Error(core::ErrorKind::kInvalidArgument,
                      "must have one entry per frame (" + std::to_string(frames) + ")",
                      core::Location{{}, -1, -1, "takes_covering"});
  core::Vector count = core::Vector::Zero(static_cast<Eigen::Index>(at.size()));
  if (onsets_s.empty()) return count;
  std::vector<std::size_t> hit;  // the entries of `at` one take's peaks reach
  for (const std::vector<double>& take : peak_times_s) {
    hit.clear();
    for (const double t : take) {
      const auto next = std::lower_bound(onsets_s.begin(), onsets_s.end(), t);
      auto g = next;  // the nearest group; the earlier at a tie
      if (next == onsets_s.end() || (next != onsets_s.begin() && t - *(next - 1) <= *next - t)) g = next - 1;
      if (g == onsets_s.end() || !(std::abs(*g - t) <= dt_s)) continue;
      const double x = std::round(*g * fps);  // its frame, as onset_frames rounds it
      if (x < 0.0 || x >= static_cast<double>(frames)) continue;
      const auto frame = static_cast<Eigen::Index>(x);
      const auto a = std::lower_bound(at.begin(), at.end(), frame);
      if (a != at.end() && *a == frame) hit.push_back(static_cast<std::size_t>(a - at.begin()));
    }
    std::sort(hit.begin(), hit.end());
    hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
    for (const std::size_t k : hit) count(static_cast<Eigen::Index>(k)) += 1.0;
  }
  for (Eigen::Index k = 0; k < count.size(); ++k) {
    const int n = takes_covering[static_cast<std::size_t>(at[static_cast<std::size_t>(k)])];
    count(k) = n > 0 ? std::min(1.0, count(k) / n) : 0.0;
  }
  return count;
}

}  // namespace midimotion::learn
