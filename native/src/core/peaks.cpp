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

// Runs of equal samples reduced to the alternating turning points.
std::vector<Turn> turning_points(const double* x, Eigen::Index n) {
  struct Run { double v; Eigen::Index first, last; };
  std::vector<Run> runs;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!runs.empty() && x[i] == runs.back().v) runs.back().last = i;
    else runs.push_back({x[i], i, i});
  }
  std::vector<Turn> out;
  const std::size_t r = runs.size();
  if (r < 2) return out;
  for (std::size_t k = 0; k < r; ++k) {
    const double v = runs[k].v;
    const double pos = 0.5 * static_cast<double>(runs[k].first + runs[k].last);
    if (k == 0 || k + 1 == r) {
      const double nb = (k == 0) ? runs[1].v : runs[r - 2].v;
      out.push_back({v, pos, v > nb, true});
      continue;
    }
    const double a = runs[k - 1].v, b = runs[k + 1].v;
    if (v > a && v > b) out.push_back({v, pos, true, false});
    else if (v < a && v < b) out.push_back({v, pos, false, false});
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
