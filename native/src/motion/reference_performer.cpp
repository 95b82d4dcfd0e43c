#include "midimotion/motion/reference_performer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/math.h"
#include "midimotion/core/rng.h"

namespace midimotion::motion {

namespace {

constexpr double kGroupTolerance_s = 0.02;
constexpr std::size_t kContextGroups = 8;
constexpr double kPedalBefore_s = 0.05, kPedalAfter_s = 0.3;  // a press this close marks the group

struct Group {
  double on;
  double top;       // highest pitch
  double loudness;  // sum of velocity / 127
  double strength = 0.0;  // metric strength of the onset on notes.meter (core/meter.h)
  bool pedal = false;     // a pedal press follows the onset closely (notes.pedal, core/pedal.h)
};

std::vector<Group> groups_of(const core::NoteArrays& notes) {
  const std::size_t n = notes.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return notes.onset_s[a] < notes.onset_s[b]; });
  std::vector<Group> g;
  for (std::size_t k : order) {
    const double on = notes.onset_s[k];
    if (!std::isfinite(on) || !(notes.offset_s[k] >= on)) {
      core::Location where;
      where.field = "notes[" + std::to_string(k) + "]";
      throw core::Error(core::ErrorKind::kInvalidArgument,
                        "onset and offset must be finite with offset >= onset", where);
    }
    if (g.empty() || on - g.back().on > kGroupTolerance_s)
      g.push_back({on, static_cast<double>(notes.pitch[k]), notes.velocity[k] / 127.0});
    else {
      g.back().top = std::max<double>(g.back().top, notes.pitch[k]);
      g.back().loudness += notes.velocity[k] / 127.0;
    }
  }
  if (!notes.meter.empty()) {
    notes.meter.validate("notes.meter");
    for (Group& x : g) x.strength = core::metric_position(notes.meter, x.on).strength;
  }
  if (!notes.pedal.empty()) {
    notes.pedal.validate("notes.pedal");
    for (Group& x : g) {
      const double d = notes.pedal.to_nearest_press(x.on, 1e9);
      x.pedal = d > -kPedalBefore_s && d < kPedalAfter_s;
    }
  }
  return g;
}

struct Call {
  double time;
  double score;
  double pitch;
  double loudness;
  double density;  // onset groups per second within +- 1 s
};

// Mean of g[k - n .. k - 1] of `f` (n = min(k, kContextGroups)); `fallback` when k = 0.
template <class F>
double recent_mean(const std::vector<Group>& g, std::size_t k, F f, double fallback) {
  const std::size_t n = std::min(k, kContextGroups);
  if (n == 0) return fallback;
  double sum = 0.0;
  for (std::size_t j = k - n; j < k; ++j) sum += f(j);
  return sum / static_cast<double>(n);
}

double density_around(const std::vector<Group>& g, std::size_t k) {
  std::size_t count = 0;
  for (std::size_t j = k; j-- > 0 && g[k].on - g[j].on <= 1.0;) ++count;
  for (std::size_t j = k; j < g.size() && g[j].on - g[k].on <= 1.0; ++j) ++count;
  return static_cast<double>(count) / 2.0;
}

std::vector<Call> scored_calls(const std::vector<Group>& g, const PerformerHabits& h) {
  std::vector<Call> calls;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const bool has_prev = k > 0, has_next = k + 1 < g.size();
    const double prev_l = has_prev ? g[k - 1].loudness : 0.0;
    const double prev_p = has_prev ? g[k - 1].top : g[k].top;
    const bool accent = g[k].loudness - prev_l >= h.accent_threshold &&
                        (!has_next || g[k].loudness >= g[k + 1].loudness);
    const bool leap = has_prev && g[k].top - prev_p >= h.leap_semitones &&
                      (!has_next || g[k].top >= g[k + 1].top);
    const double context_l = recent_mean(g, k, [&](std::size_t j) { return g[j].loudness; }, 0.0);
    const bool context_accent = g[k].loudness - context_l >= h.accent_threshold &&
                                (!has_next || g[k].loudness >= g[k + 1].loudness);
    const bool leap_down = has_prev && prev_p - g[k].top >= h.leap_semitones &&
                           (!has_next || g[k].top <= g[k + 1].top);
    bool phrase_end = !has_next;
    if (has_next && k > 0) {
      const double ioi = recent_mean(g, k, [&](std::size_t j) { return g[j + 1].on - g[j].on; }, 0.0);
      phrase_end = g[k + 1].on - g[k].on >= h.gap_factor * ioi;
    }
    const double score = h.loudness_accent_weight * (accent ? 1.0 : 0.0) +
                         h.pitch_leap_weight * (leap ? 1.0 : 0.0) + h.onset_weight +
                         h.context_accent_weight * (context_accent ? 1.0 : 0.0) +
                         h.leap_down_weight * (leap_down ? 1.0 : 0.0) +
                         h.phrase_end_weight * (phrase_end ? 1.0 : 0.0) +
                         h.metric_weight * g[k].strength + h.pedal_weight * (g[k].pedal ? 1.0 : 0.0);
    if (score >= h.peak_threshold)
      calls.push_back({g[k].on, score, g[k].top, g[k].loudness, density_around(g, k)});
  }
  // Thin: of two calls closer than min_interval_s the higher score stays.
  std::vector<Call> kept;
  for (const Call& c : calls) {
    if (!kept.empty() && c.time - kept.back().time < h.min_interval_s) {
      if (c.score > kept.back().score) kept.back() = c;
      continue;
    }
    kept.push_back(c);
  }
  return kept;
}

// Half-cosine ease through (time, point) pairs; rests at the ends.
void ease(const std::vector<double>& times, const std::vector<core::Vec3>& pts, const std::vector<double>& at,
          core::Positions& out) {
  out.resize(static_cast<Eigen::Index>(at.size()), 3);
  std::size_t k = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double t = at[i];
    while (k + 1 < times.size() && times[k + 1] <= t) ++k;
    core::Vec3 p;
    if (t <= times.front()) p = pts.front();
    else if (k + 1 >= times.size()) p = pts.back();
    else {
      const double u = (t - times[k]) / (times[k + 1] - times[k]);
      const double w = 0.5 * (1.0 - std::cos(core::kPi * u));
      p = (1.0 - w) * pts[k] + w * pts[k + 1];
    }
    out.row(static_cast<Eigen::Index>(i)) = p.transpose();
  }
}

// The argument checks made before the notes are read, in the order their errors are reported.
void check_take_arguments(double fps, Eigen::Index frames, double offset_s) {
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  if (!(offset_s >= 0) || !std::isfinite(offset_s))
    core::throw_invalid_argument("PerformerHabits", "offset_s", "must be finite and >= 0");
  if (frames < -1) core::throw_invalid_argument("PerformerHabits", "frames", "must be -1 (cover the music) or >= 0");
}

// The checked frame count; frames = -1 covers offset_s + the music + 1 s.
Eigen::Index covering_frames(const core::NoteArrays& notes, double fps, Eigen::Index frames, double offset_s) {
  double last_off = 0.0;
  for (double o : notes.offset_s) last_off = std::max(last_off, o);
  core::Location where;
  where.field = "frames";
  if (frames == -1) {
    core::check_duration(offset_s + last_off + 1.0, core::ErrorKind::kInvalidArgument, where);
    frames = static_cast<Eigen::Index>(std::ceil((offset_s + last_off + 1.0) * fps));
  }
  core::check_frame_count(frames, core::ErrorKind::kInvalidArgument, where);
  return frames;
}

// Music time of each frame (take time - offset_s).
std::vector<double> music_times(Eigen::Index frames, double fps, double offset_s) {
  std::vector<double> at(static_cast<std::size_t>(frames));
  for (Eigen::Index i = 0; i < frames; ++i)
    at[static_cast<std::size_t>(i)] = static_cast<double>(i) / fps - offset_s;  // music time
  return at;
}

struct Peak {
  double time;
  double reach;  // d, metres
  double theta;  // axis, radians from straight up towards the hand's side
};

// Step 3 and the reach and axis of step 4: one hand's kept calls, moved by
// the timing error, sorted by time. The random draws happen for every call,
// in order, so one skipped peak does not shift the others' draws.
std::vector<Peak> jittered_peaks(const std::vector<Call>& calls, const PerformerHabits& h, core::Rng& rng) {
  std::vector<Peak> peaks;
  for (const Call& c : calls) {
    const double u = rng.uniform();
    const double jitter = rng.normal() * h.timing_jitter_s;
    const double reach_noise = rng.normal() * h.spatial_jitter_m;
    if (u < h.skip_probability) continue;
    const double oct = (c.pitch - 60.0) / 12.0;
    const double d = std::max(0.05, h.reach_m + h.register_reach_m * oct +
                                        h.loudness_reach_m * std::min(c.loudness, 1.5) +
                                        h.density_reach_m * std::min(c.density, 16.0) + reach_noise);
    const double theta = (h.direction_deg + h.register_direction_deg * oct) * core::kPi / 180.0;
    peaks.push_back({c.time + jitter, d, theta});
  }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.time < b.time; });
  return peaks;
}

struct Point {
  double time;
  core::Vec3 point;
};

// p pulled inside 0.95 arm_length_m of the shoulder.
core::Vec3 within_reach(core::Vec3 p, const core::Vec3& shoulder, double arm_length_m) {
  const core::Vec3 d = p - shoulder;
  const double lim = 0.95 * arm_length_m;
  return d.norm() > lim ? core::Vec3(shoulder + d * (lim / d.norm())) : p;
}

// End of step 3 and step 4: the peaks re-thinned to min_interval_s / 2 and
// placed, swinging out-up, in-down, out-up... about the rest point (side
// s = +1 left, -1 right).
std::vector<Point> placed_peaks(const std::vector<Peak>& peaks, const PerformerHabits& h, double s,
                                const core::Vec3& rest) {
  const core::Vec3 shoulder(s * 0.18, 0.0, 0.0);
  std::vector<Point> thin;
  for (const Peak& p : peaks) {
    if (!thin.empty() && p.time - thin.back().time < 0.5 * h.min_interval_s) continue;
    const double sign = (thin.size() % 2 == 0) ? 1.0 : -1.0;  // out-up, in-down, out-up...
    const core::Vec3 pt = rest + sign * p.reach * core::Vec3(s * std::sin(p.theta), std::cos(p.theta), 0.0) +
                          core::Vec3(0.0, 0.0, h.forward_m);
    thin.push_back({p.time, within_reach(pt, shoulder, h.arm_length_m)});
  }
  return thin;
}

// Control points: rest, peak, rest at midpoints, ..., peak, rest (only rest
// without peaks). Appends the peak times to `record`.
void control_points(const std::vector<Point>& thin, const core::Vec3& rest, std::vector<double>& times,
                    std::vector<core::Vec3>& pts, std::vector<double>& record) {
  if (thin.empty()) {
    times = {0.0};
    pts = {rest};
    return;
  }
  const double lead = thin.size() > 1 ? std::min(1.0, 0.5 * (thin[1].time - thin[0].time)) : 0.5;
  times.push_back(thin.front().time - lead);
  pts.push_back(rest);
  for (std::size_t q = 0; q < thin.size(); ++q) {
    if (q > 0) {
      times.push_back(0.5 * (thin[q - 1].time + thin[q].time));
      pts.push_back(rest);
    }
    times.push_back(thin[q].time);
    pts.push_back(thin[q].point);
    record.push_back(thin[q].time);
  }
  const double tail = thin.size() > 1 ? std::min(1.0, 0.5 * (thin[thin.size() - 1].time -
                                                             thin[thin.size() - 2].time))
                                      : 0.5;
  times.push_back(thin.back().time + tail);
  pts.push_back(rest);
}

// Steps 3-5 for one hand (side_index 0 left, 1 right): its peaks and its positions at `at`.
void perform_hand(int side_index, const std::vector<Call>& calls, const PerformerHabits& h, core::Rng& rng,
                  const std::vector<double>& at, Performance& perf) {
  const double s = side_index == 0 ? 1.0 : -1.0;
  const core::Vec3 rest(s * 0.25, -0.20, 0.30);
  const std::vector<Point> thin = placed_peaks(jittered_peaks(calls, h, rng), h, s, rest);
  std::vector<double> times;
  std::vector<core::Vec3> pts;
  control_points(thin, rest, times, pts, side_index == 0 ? perf.left_peaks_s : perf.right_peaks_s);
  ease(times, pts, at, side_index == 0 ? perf.take.left : perf.take.right);
}

}  // namespace

void PerformerHabits::validate() const {
  auto finite = [](double x) { return std::isfinite(x); };
  if (!(loudness_accent_weight >= 0) || !finite(loudness_accent_weight))
    core::throw_invalid_argument("PerformerHabits", "loudness_accent_weight", "must be >= 0");
  if (!(pitch_leap_weight >= 0) || !finite(pitch_leap_weight))
    core::throw_invalid_argument("PerformerHabits", "pitch_leap_weight", "must be >= 0");
  if (!(onset_weight >= 0) || !finite(onset_weight))
    core::throw_invalid_argument("PerformerHabits", "onset_weight", "must be >= 0");
  if (!(accent_threshold > 0) || !finite(accent_threshold))
    core::throw_invalid_argument("PerformerHabits", "accent_threshold", "must be > 0");
  if (!(leap_semitones > 0) || !finite(leap_semitones))
    core::throw_invalid_argument("PerformerHabits", "leap_semitones", "must be > 0");
  if (!(peak_threshold > 0) || !finite(peak_threshold))
    core::throw_invalid_argument("PerformerHabits", "peak_threshold", "must be > 0");
  if (!(min_interval_s >= 0) || !finite(min_interval_s))
    core::throw_invalid_argument("PerformerHabits", "min_interval_s", "must be >= 0");
  if (!(timing_jitter_s >= 0) || !finite(timing_jitter_s))
    core::throw_invalid_argument("PerformerHabits", "timing_jitter_s", "must be >= 0");
  if (!(skip_probability >= 0 && skip_probability < 1))
    core::throw_invalid_argument("PerformerHabits", "skip_probability", "must be in [0, 1)");
  if (!(reach_m > 0) || !finite(reach_m)) core::throw_invalid_argument("PerformerHabits", "reach_m", "must be > 0");
  if (!finite(register_reach_m)) core::throw_invalid_argument("PerformerHabits", "register_reach_m", "must be finite");
  if (!finite(loudness_reach_m)) core::throw_invalid_argument("PerformerHabits", "loudness_reach_m", "must be finite");
  if (!(spatial_jitter_m >= 0) || !finite(spatial_jitter_m))
    core::throw_invalid_argument("PerformerHabits", "spatial_jitter_m", "must be >= 0");
  if (!finite(direction_deg)) core::throw_invalid_argument("PerformerHabits", "direction_deg", "must be finite");
  if (!finite(register_direction_deg))
    core::throw_invalid_argument("PerformerHabits", "register_direction_deg", "must be finite");
  if (!finite(forward_m)) core::throw_invalid_argument("PerformerHabits", "forward_m", "must be finite");
  if (!(arm_length_m > 0.3) || !finite(arm_length_m))
    core::throw_invalid_argument("PerformerHabits", "arm_length_m", "must be > 0.3");
  if (!(context_accent_weight >= 0) || !finite(context_accent_weight))
    core::throw_invalid_argument("PerformerHabits", "context_accent_weight", "must be >= 0");
  if (!(leap_down_weight >= 0) || !finite(leap_down_weight))
    core::throw_invalid_argument("PerformerHabits", "leap_down_weight", "must be >= 0");
  if (!(phrase_end_weight >= 0) || !finite(phrase_end_weight))
    core::throw_invalid_argument("PerformerHabits", "phrase_end_weight", "must be >= 0");
  if (!(gap_factor > 1) || !finite(gap_factor))
    core::throw_invalid_argument("PerformerHabits", "gap_factor", "must be > 1");
  if (!finite(density_reach_m)) core::throw_invalid_argument("PerformerHabits", "density_reach_m", "must be finite");
  if (!(metric_weight >= 0) || !finite(metric_weight))
    core::throw_invalid_argument("PerformerHabits", "metric_weight", "must be >= 0");
  if (!(pedal_weight >= 0) || !finite(pedal_weight))
    core::throw_invalid_argument("PerformerHabits", "pedal_weight", "must be >= 0");
}

ReferencePerformer::ReferencePerformer(PerformerHabits habits) : habits_(habits) { habits_.validate(); }

std::vector<double> ReferencePerformer::calls(const core::NoteArrays& notes) const {
  std::vector<double> out;
  for (const Call& c : scored_calls(groups_of(notes), habits_)) out.push_back(c.time);
  return out;
}

Performance ReferencePerformer::perform(const core::NoteArrays& notes, int program, std::uint64_t seed,
                                        double fps, Eigen::Index frames, double offset_s) const {
  const PerformerHabits& h = habits_;
  check_take_arguments(fps, frames, offset_s);
  const std::vector<Call> calls = scored_calls(groups_of(notes), h);
  frames = covering_frames(notes, fps, frames, offset_s);

  Performance perf;
  for (const Call& c : calls) perf.called_s.push_back(c.time);
  core::Rng rng(seed);
  const std::vector<double> at = music_times(frames, fps, offset_s);
  for (int side_index = 0; side_index < 2; ++side_index) perform_hand(side_index, calls, h, rng, at, perf);
  perf.take.fps = fps;
  perf.take.start_s = 0.0;
  perf.take.left_arm_length = h.arm_length_m;
  perf.take.right_arm_length = h.arm_length_m;
  perf.take.source = "SYNTHETIC reference performer (seed " + std::to_string(seed) + ", program " +
                     std::to_string(program) + ")";
  return perf;
}

}  // namespace midimotion::motion
