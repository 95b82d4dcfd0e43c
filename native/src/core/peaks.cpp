#include "midimotion/core/peaks.h"

#include <algorithm>
#include <limits>

namespace midimotion::core {

namespace {

struct Turn {
  double value;
  double position;
  bool is_max;    // higher than its neighbours (or, at an end, than its one neighbour)
  bool boundary;  // touches an end of the series: a barrier/base, never reported
};

// Runs of equal samples reduced to the alternating turning points, in one
// streaming pass (no per-sample storage).
std::vector<Turn> turning_points(const double* x, Eigen::Index n) {
  std::vector<Turn> out;
  if (n == 0) return out;
  // The previous run's value, and the current run [first, i) with value v.
  bool have_prev = false;
  double prev = 0.0;
  double v = x[0];
  Eigen::Index first = 0;
  bool first_run = true;
  for (Eigen::Index i = 1; i <= n; ++i) {
    if (i < n && x[i] == v) continue;
    const double pos = 0.5 * static_cast<double>(first + (i - 1));
    if (i == n) {  // the last run
      if (have_prev) out.push_back({v, pos, v > prev, true});
      break;
    }
    const double next = x[i];
    if (first_run) {
      out.push_back({v, pos, v > next, true});
      first_run = false;
    } else if (v > prev && v > next) {
      out.push_back({v, pos, true, false});
    } else if (v < prev && v < next) {
      out.push_back({v, pos, false, false});
    }
    have_prev = true;
    prev = v;
    v = next;
    first = i;
  }
  return out;
}

// For each turn that is a maximum, the base on the side the scan comes from:
// the lowest value between it and the nearest strictly higher value before it
// in scan order (or the start of the scan). Entries of non-maxima are unused.
template <class Index>
void bases(const std::vector<Turn>& t, Index order, std::vector<double>& base) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Item { double height; double min_after; };
  std::vector<Item> stack;
  double prefix_min = inf;
  const std::size_t n = t.size();
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = order(s);
    const Turn& u = t[i];
    if (!u.is_max) {
      if (!stack.empty()) stack.back().min_after = std::min(stack.back().min_after, u.value);
      prefix_min = std::min(prefix_min, u.value);
      continue;
    }
    double acc = inf;
    while (!stack.empty() && stack.back().height <= u.value) {
      acc = std::min(acc, stack.back().min_after);
      stack.pop_back();
    }
    if (!stack.empty()) {
      stack.back().min_after = std::min(stack.back().min_after, acc);
      base[i] = stack.back().min_after;
    } else {
      base[i] = prefix_min;  // no higher sample before it: the base is the lowest one
    }
    stack.push_back({u.value, inf});
    prefix_min = std::min(prefix_min, u.value);
  }
}

std::vector<Extremum> maxima(const std::vector<Turn>& t, double min_prominence) {
  const std::size_t n = t.size();
  std::vector<double> left(n, 0.0), right(n, 0.0);
  bases(t, [](std::size_t s) { return s; }, left);
  bases(t, [n](std::size_t s) { return n - 1 - s; }, right);
  std::vector<Extremum> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!t[i].is_max || t[i].boundary) continue;
    const double prom = t[i].value - std::max(left[i], right[i]);
    if (prom >= min_prominence) out.push_back({t[i].position, t[i].value, prom});
  }
  return out;
}

}  // namespace

ExtremaResult find_extrema(const double* x, Eigen::Index n, double min_prominence) {
  ExtremaResult res;
  std::vector<Turn> t = turning_points(x, n);
  if (t.empty()) return res;
  res.maxima = maxima(t, min_prominence);
  for (auto& u : t) {
    u.value = -u.value;
    u.is_max = !u.is_max;
  }
  res.minima = maxima(t, min_prominence);
  for (auto& e : res.minima) e.value = -e.value;
  return res;
}

}  // namespace midimotion::core
