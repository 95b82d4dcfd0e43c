#include "smf_timing.h"

#include "midimotion/core/limits.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace midimotion::io::detail {

Timing::Timing(const Division& division, const TempoChange* tempos, std::size_t count) {
  if (division.smpte) {
    smpte_ = true;
    ticks_per_second_ = division.frames_per_second() * division.ticks_per_frame;
    if (!(ticks_per_second_ > 0.0)) ticks_per_second_ = 1.0;
    return;
  }
  const int tpq = division.ticks_per_quarter > 0 ? division.ticks_per_quarter : 1;
  denom_ = static_cast<double>(tpq) * 1e6;
  start_tick_.reserve(count + 1);
  us_.reserve(count + 1);
  base_.reserve(count + 1);
  start_tick_.push_back(0);
  us_.push_back(500000);  // 120 bpm until the first tempo event
  base_.push_back(0);
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t t = std::max<std::int64_t>(tempos[i].tick, 0);
    const std::int64_t us = tempos[i].us_per_quarter;
    if (t == start_tick_.back()) {  // same tick: the later event wins
      us_.back() = us;
      continue;
    }
    const Wide b = base_.back() + static_cast<Wide>(t - start_tick_.back()) * us_.back();
    start_tick_.push_back(t);
    us_.push_back(us);
    base_.push_back(b);
  }
}

std::size_t Timing::find(std::int64_t tick) const {
  // Last segment starting at or before tick.
  auto it = std::upper_bound(start_tick_.begin(), start_tick_.end(), tick);
  return it == start_tick_.begin() ? 0 : static_cast<std::size_t>(it - start_tick_.begin()) - 1;
}

double Timing::from_segment(std::size_t k, std::int64_t tick) const {
  const Wide num = base_[k] + static_cast<Wide>(tick - start_tick_[k]) * us_[k];
  return static_cast<double>(num) / denom_;
}

double Timing::seconds(std::int64_t tick) const {
  if (smpte_) return static_cast<double>(tick) / ticks_per_second_;
  return from_segment(find(tick), tick);
}

void Timing::seconds(const std::int64_t* ticks, double* out, std::size_t n) const {
  if (smpte_) {
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(ticks[i]) / ticks_per_second_;
    return;
  }
  const std::size_t segments = start_tick_.size();
  if (segments == 1) {
    const std::int64_t us = us_[0];
    for (std::size_t i = 0; i < n; ++i)
      out[i] = static_cast<double>(static_cast<Wide>(ticks[i]) * us) / denom_;
    return;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t t = ticks[i];
    if (t < start_tick_[k]) {
      k = find(t);
    } else {
      // Follow ascending ticks a few segments, then jump.
      int steps = 0;
      while (k + 1 < segments && start_tick_[k + 1] <= t) {
        if (++steps > 8) {
          k = find(t);
          break;
        }
        ++k;
      }
    }
    out[i] = from_segment(k, t);
  }
}

std::int64_t Timing::tick(double seconds) const {
  if (!std::isfinite(seconds) || seconds <= 0.0) return 0;
  // Saturated far beyond any file (the writer refuses gaps a delta time cannot hold).
  constexpr std::int64_t kFar = std::int64_t{1} << 62;
  if (smpte_) return core::saturating_round(seconds * ticks_per_second_, 0, kFar);
  // Segment whose start time is at or before `seconds`.
  std::size_t k = 0;
  for (std::size_t j = 1; j < start_tick_.size(); ++j) {
    if (static_cast<double>(base_[j]) / denom_ <= seconds) k = j; else break;
  }
  const double rest = seconds - static_cast<double>(base_[k]) / denom_;
  const double ticks = rest * denom_ / static_cast<double>(us_[k]);
  return start_tick_[k] + core::saturating_round(ticks, 0, kFar);
}

}  // namespace midimotion::io::detail
