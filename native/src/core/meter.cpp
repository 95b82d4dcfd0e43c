#include "midimotion/core/meter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::core {

void Meter::push_back(double t_s, int beat, int beats) {
  beat_s.push_back(t_s);
  beat_in_bar.push_back(static_cast<std::uint8_t>(beat));
  beats_in_bar.push_back(static_cast<std::uint8_t>(beats));
}

Meter Meter::shifted(double start_s) const {
  Meter m = *this;
  for (double& t : m.beat_s) t -= start_s;
  return m;
}

void Meter::validate(const char* field) const {
  auto bad = [field](std::size_t k, const std::string& rule) {
    Location where;
    where.field = std::string(field) + "[" + std::to_string(k) + "]";
    throw Error(ErrorKind::kInvalidArgument, rule, where);
  };
  if (beat_in_bar.size() != beat_s.size() || beats_in_bar.size() != beat_s.size()) {
    Location where;
    where.field = field;
    throw Error(ErrorKind::kInvalidArgument,
                "beat_s, beat_in_bar and beats_in_bar must have the same length", where);
  }
  for (std::size_t k = 0; k < beat_s.size(); ++k) {
    if (!std::isfinite(beat_s[k])) bad(k, "beat_s must be finite");
    if (k > 0 && !(beat_s[k] > beat_s[k - 1])) bad(k, "beat_s must be strictly increasing");
    if (beats_in_bar[k] < 1) bad(k, "beats_in_bar must be 1..255");
    if (beat_in_bar[k] >= beats_in_bar[k]) bad(k, "beat_in_bar must be below beats_in_bar");
  }
}

double beat_strength(int beat, int beats) {
  if (beat == 0) return 1.0;
  const bool compound = beats > 3 && beats % 3 == 0;
  if (compound ? beat % 3 == 0 : (beats >= 4 && beats % 2 == 0 && beat == beats / 2)) return 0.5;
  return 0.25;
}

MetricPosition metric_position(const Meter& meter, double t_s) {
  MetricPosition p;
  const auto& b = meter.beat_s;
  const auto k = static_cast<long>(std::upper_bound(b.begin(), b.end(), t_s) - b.begin()) - 1;
  if (k < 0 || k + 1 >= static_cast<long>(b.size())) return p;
  const auto i = static_cast<std::size_t>(k);
  const double frac = std::clamp((t_s - b[i]) / (b[i + 1] - b[i]), 0.0, 1.0);
  p.known = true;
  p.beat_phase = frac < 0.5 ? frac : frac - 1.0;
  p.bar_phase = (meter.beat_in_bar[i] + frac) / meter.beats_in_bar[i];
  if (p.bar_phase >= 1.0) p.bar_phase = 0.0;
  constexpr double kTolerance = 0.125;  // beats
  if (frac <= kTolerance) {
    p.strength = beat_strength(meter.beat_in_bar[i], meter.beats_in_bar[i]);
  } else if (frac >= 1.0 - kTolerance) {
    p.strength = beat_strength(meter.beat_in_bar[i + 1], meter.beats_in_bar[i + 1]);
  } else if (std::abs(frac - 0.5) <= kTolerance) {
    p.strength = 0.125;
  }
  return p;
}

}  // namespace midimotion::core
