#include "signals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/music/features.h"

namespace midimotion::music::detail {

double Track::last_offset() const {
  double m = 0.0;
  for (double o : off) m = std::max(m, o);
  return m;
}

Track make_track(const core::NoteArrays& notes) {
  const std::size_t n = notes.size();
  if (notes.offset_s.size() != n || notes.pitch.size() != n || notes.velocity.size() != n)
    core::throw_invalid_argument("notes", "onset_s, offset_s, pitch and velocity must have the same length");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = 0; i < n; ++i) {
    const double a = notes.onset_s[i], b = notes.offset_s[i];
    if (!std::isfinite(a) || !std::isfinite(b) || !(b >= a))
      core::throw_invalid_argument("notes[" + std::to_string(i) + "]",
                                   "onset and offset must be finite with offset >= onset");
    if (notes.pitch[i] > 127 || notes.velocity[i] < 1 || notes.velocity[i] > 127)
      core::throw_invalid_argument("notes[" + std::to_string(i) + "]", "pitch must be 0..127 and velocity 1..127");
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (notes.onset_s[a] != notes.onset_s[b]) return notes.onset_s[a] < notes.onset_s[b];
    return notes.pitch[a] < notes.pitch[b];
  });
  Track tr;
  tr.on.reserve(n);
  tr.off.reserve(n);
  tr.amp.reserve(n);
  tr.pitch.reserve(n);
  for (std::size_t k : order) {
    tr.on.push_back(notes.onset_s[k]);
    tr.off.push_back(notes.offset_s[k]);
    tr.amp.push_back(notes.velocity[k] / 127.0);
    tr.pitch.push_back(notes.pitch[k]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (tr.group_on.empty() || tr.on[i] - tr.group_on.back() > kChordTolerance_s) {
      tr.group_on.push_back(tr.on[i]);
      tr.group_pitch.push_back(tr.pitch[i]);
      tr.group_last_off.push_back(tr.off[i]);
    } else {
      tr.group_pitch.back() = std::max<double>(tr.group_pitch.back(), tr.pitch[i]);
      tr.group_last_off.back() = std::max(tr.group_last_off.back(), tr.off[i]);
    }
  }
  tr.events.reserve(2 * n);
  for (std::size_t j = 0; j < n; ++j) {
    tr.events.push_back({tr.on[j], 0, j});
    tr.events.push_back({tr.off[j], 1, j});
  }
  std::sort(tr.events.begin(), tr.events.end(), [](const Track::Event& a, const Track::Event& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.type != b.type) return a.type < b.type;
    return a.note < b.note;
  });
  return tr;
}

namespace {
// CDF of the centred triangular kernel of half width h at x.
inline double tri_cdf(double x, double h) {
  if (x <= -h) return 0.0;
  if (x >= h) return 1.0;
  const double h2 = 2.0 * h * h;
  if (x <= 0.0) return (x + h) * (x + h) / h2;
  return 1.0 - (h - x) * (h - x) / h2;
}
}  // namespace

void contour_at(const Track& tr, double width_s, Times t, std::size_t n, double* out) {
  const std::size_t g = tr.group_on.size();
  if (g == 0) {
    std::fill(out, out + n, 0.0);
    return;
  }
  const double h = 0.5 * width_s;
  const auto& gon = tr.group_on;
  const auto& gv = tr.group_pitch;
  std::size_t lo = 0, hi = 0;  // lo: first group with on > t - h; hi: first with on >= t + h
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t[i];
    while (lo < g && gon[lo] <= ti - h) ++lo;
    while (hi < g && gon[hi] < ti + h) ++hi;
    double v = gv[lo == 0 ? 0 : lo - 1];  // r(t - h)
    for (std::size_t k = std::max<std::size_t>(lo, 1); k < hi; ++k)
      v += (gv[k] - gv[k - 1]) * tri_cdf(ti - gon[k], h);
    out[i] = v;
  }
}

void loudness_at(const Track& tr, double kappa, Times t, std::size_t n, double* out) {
  const std::size_t m = tr.on.size();
  if (m == 0 || n == 0) {
    std::fill(out, out + n, 0.0);
    return;
  }
  const auto& ev = tr.events;
  const double lk = std::log(kappa);
  // S = sum of the held notes' loudness at time `cur`; decays by kappa^dt.
  double s = 0.0, cur = std::min(t[0], ev[0].time);
  long active = 0;
  double last_gap = std::numeric_limits<double>::quiet_NaN(), last_factor = 1.0;
  auto decay = [&](double to) {
    const double gap = to - cur;
    if (lk != 0.0 && gap != 0.0 && s != 0.0) {
      if (!(std::abs(gap - last_gap) <= 1e-13)) {
        last_gap = gap;
        last_factor = std::exp(lk * gap);
      }
      s *= last_factor;
    }
    cur = to;
  };
  std::size_t e = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = t[i];
    while (e < ev.size() && ev[e].time <= ti) {
      decay(ev[e].time);
      const std::size_t j = ev[e].note;
      if (ev[e].type == 0) {
        s += tr.amp[j];
        ++active;
      } else {
        s -= tr.amp[j] * (lk == 0.0 ? 1.0 : std::exp(lk * (ev[e].time - tr.on[j])));
        if (--active == 0) s = 0.0;  // no drift once nothing sounds
      }
      ++e;
    }
    decay(ti);
    out[i] = active > 0 ? std::max(0.0, s) : 0.0;
  }
}

void FineSeries::set_reference() {
  double sum = 0.0;
  for (double v : x) sum += v;
  ref = x.empty() ? 0.0 : sum / static_cast<double>(x.size());
}

void RunningIntegral::at(double tau, double& i1, double& i2) {
  const std::size_t n = s_.x.size();
  const double dt = 1.0 / s_.rate;
  double u = (tau - s_.t0) * s_.rate;
  if (!(u > 0.0)) u = 0.0;
  if (u > static_cast<double>(n)) u = static_cast<double>(n);
  const auto k = static_cast<std::size_t>(u);
  while (k_ < k) {
    const double d = s_.x[k_] - s_.ref;
    a1_ += d * dt;
    a2_ += d * d * dt;
    ++k_;
  }
  i1 = a1_;
  i2 = a2_;
  if (k_ < n) {
    const double frac = (u - static_cast<double>(k_)) * dt;
    const double d = s_.x[k_] - s_.ref;
    i1 += frac * d;
    i2 += frac * d * d;
  }
}

}  // namespace midimotion::music::detail
