#include "midimotion/core/pedal.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "midimotion/core/error.h"

namespace midimotion::core {

void Pedal::push_back(double down, double up) {
  down_s.push_back(down);
  up_s.push_back(up);
}

Pedal Pedal::shifted(double start_s) const {
  Pedal p = *this;
  for (double& t : p.down_s) t -= start_s;
  for (double& t : p.up_s) t -= start_s;
  return p;
}

bool Pedal::held_at(double t_s) const {
  const auto k = std::upper_bound(down_s.begin(), down_s.end(), t_s) - down_s.begin();
  return k > 0 && t_s < up_s[static_cast<std::size_t>(k - 1)];
}

double Pedal::to_nearest_press(double t_s, double none) const {
  if (down_s.empty()) return none;
  const auto k = static_cast<std::size_t>(std::lower_bound(down_s.begin(), down_s.end(), t_s) - down_s.begin());
  double best = k < down_s.size() ? down_s[k] - t_s : none;
  if (k > 0 && (k == down_s.size() || t_s - down_s[k - 1] < best)) best = down_s[k - 1] - t_s;
  return best;
}

void Pedal::validate(const char* field) const {
  if (up_s.size() != down_s.size()) {
    Location where;
    where.field = field;
    throw Error(ErrorKind::kInvalidArgument, "down_s and up_s must have the same length", where);
  }
  auto bad = [field](std::size_t k, const std::string& rule) {
    Location where;
    where.field = std::string(field) + "[" + std::to_string(k) + "]";
    throw Error(ErrorKind::kInvalidArgument, rule, where);
  };
  for (std::size_t k = 0; k < down_s.size(); ++k) {
    if (!std::isfinite(down_s[k]) || !std::isfinite(up_s[k])) bad(k, "down_s and up_s must be finite");
    if (!(up_s[k] > down_s[k])) bad(k, "up_s must be after down_s");
    if (k > 0 && !(down_s[k] >= up_s[k - 1])) bad(k, "intervals must be sorted and disjoint");
  }
}

}  // namespace midimotion::core
