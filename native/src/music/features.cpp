#include "midimotion/music/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "midimotion/core/limits.h"
#include "midimotion/core/peaks.h"
#include "midimotion/music/causal_features.h"
#include "signals.h"

namespace midimotion::music {

using detail::FineSeries;
using detail::Track;

bool program_sustains(int p) {
  return (p >= 16 && p <= 23) ||  // organ
         (p >= 40 && p <= 44) ||  // bowed and tremolo strings (not pizzicato, harp, timpani)
         (p >= 48 && p <= 54) ||  // ensembles and voices (not orchestra hit)
         (p >= 56 && p <= 95);    // brass, reed, pipe, synth lead, synth pad
}

bool is_sustained(int program, const core::MusicParams& params) {
  switch (static_cast<core::Sustain>(params.sustain)) {
    case core::Sustain::kDecaying: return false;
    case core::Sustain::kNonDecaying: return true;
    case core::Sustain::kAuto: break;
  }
  return program_sustains(program);
}

namespace {

double effective_kappa(int program, const core::MusicParams& params) {
  return is_sustained(program, params) ? 1.0 : params.kappa;
}

// Index of the last element <= t, or -1.
inline long last_at_or_before(const std::vector<double>& v, double t) {
  return static_cast<long>(std::upper_bound(v.begin(), v.end(), t) - v.begin()) - 1;
}

// +1 / -1 / 0 flag of SPEC 3 (nearer one wins; tie gives +1).
double extremum_flag(const std::vector<double>& maxima, const std::vector<double>& minima, double t,
                     double dt) {
  auto nearest = [t](const std::vector<double>& v) {
    double best = std::numeric_limits<double>::infinity();
    const long k = last_at_or_before(v, t);
    if (k >= 0) best = t - v[static_cast<std::size_t>(k)];
    if (k + 1 < static_cast<long>(v.size())) best = std::min(best, v[static_cast<std::size_t>(k + 1)] - t);
    return best;
  };
  const double dmax = nearest(maxima), dmin = nearest(minima);
  const bool in_max = dmax <= dt, in_min = dmin <= dt;
  if (in_max && (!in_min || dmax <= dmin)) return 1.0;
  if (in_min) return -1.0;
  return 0.0;
}

// Input 38/39: most recent maximum at or before t to the minimum after it.
double max_to_min(const std::vector<double>& maxima, const std::vector<double>& minima, double t,
                  double cap) {
  const long k = last_at_or_before(maxima, t);
  if (k < 0) return cap;
  const double m = maxima[static_cast<std::size_t>(k)];
  auto it = std::upper_bound(minima.begin(), minima.end(), m);
  if (it == minima.end()) return cap;
  return std::min(cap, *it - m);
}

std::vector<double> times_of(const std::vector<core::Extremum>& e, const FineSeries& s) {
  std::vector<double> out;
  out.reserve(e.size());
  for (const auto& x : e) out.push_back(s.time_of(x.position));
  return out;
}

struct Phrasing {
  std::vector<double> start, end;
};

Phrasing phrases_of(const Track& tr, double factor) {
  Phrasing ph;
  const std::size_t g = tr.group_on.size();
  if (g == 0) return ph;
  double mean_ioi = 0.0;
  if (g >= 2) mean_ioi = (tr.group_on[g - 1] - tr.group_on[0]) / static_cast<double>(g - 1);
  std::size_t first = 0;
  for (std::size_t k = 0; k < g; ++k) {
    const bool last = k + 1 == g;
    const bool breaks = !last && (tr.group_on[k + 1] - tr.group_on[k]) > factor * mean_ioi;
    if (last || breaks) {
      double end = tr.group_last_off[k];
      if (!last) end = std::min(end, tr.group_on[k + 1]);
      ph.start.push_back(tr.group_on[first]);
      ph.end.push_back(end);
      first = k + 1;
    }
  }
  return ph;
}

// ---- note-level cues (MusicParams::note_cues; see features.h) ----

struct GroupCues {
  std::array<double, cues::kGroupColumns> c;  // columns kLoudnessRise .. kDensity
};

std::vector<GroupCues> group_cues(const Track& tr) {
  const std::size_t g = tr.group_on.size();
  std::vector<double> lambda(g, 0.0), size(g, 0.0);
  for (std::size_t i = 0, k = 0; i < tr.on.size(); ++i) {
    while (k + 1 < g && tr.on[i] >= tr.group_on[k + 1]) ++k;
    lambda[k] += tr.amp[i];
    size[k] += 1.0;
  }
  double mean_top = 0.0;
  for (double p : tr.group_pitch) mean_top += p;
  mean_top /= static_cast<double>(g);
  auto recent = [&](std::size_t k, auto f) {  // mean of f(j), j in [k - n, k), n = min(k, context)
    const std::size_t n = std::min<std::size_t>(k, cues::kContextGroups);
    double sum = 0.0;
    for (std::size_t j = k - n; j < k; ++j) sum += f(j);
    return n ? sum / static_cast<double>(n) : 0.0;
  };
  std::vector<GroupCues> out(g);
  for (std::size_t k = 0; k < g; ++k) {
    const bool prev = k > 0, next = k + 1 < g;
    auto& c = out[k].c;
    const double on = tr.group_on[k], top = tr.group_pitch[k];
    c[0] = lambda[k] - (prev ? lambda[k - 1] : 0.0);
    c[1] = lambda[k] - recent(k, [&](std::size_t j) { return lambda[j]; });
    c[2] = lambda[k] - (next ? lambda[k + 1] : 0.0);
    c[3] = prev ? std::clamp(top - tr.group_pitch[k - 1], -cues::kIntervalCap, cues::kIntervalCap) : 0.0;
    c[4] = next ? std::clamp(tr.group_pitch[k + 1] - top, -cues::kIntervalCap, cues::kIntervalCap) : 0.0;
    c[5] = prev ? std::min(cues::kIoiCap_s, on - tr.group_on[k - 1]) : cues::kIoiCap_s;
    c[6] = next ? std::min(cues::kIoiCap_s, tr.group_on[k + 1] - on) : cues::kIoiCap_s;
    const double local = recent(k, [&](std::size_t j) { return tr.group_on[j + 1] - tr.group_on[j]; });
    c[7] = local > 0.0 ? std::clamp(std::log2(std::max(c[6], 1e-3) / local), -cues::kRatioCap, cues::kRatioCap)
                       : 0.0;
    c[8] = std::min(size[k], cues::kChordCap);
    c[9] = (top - mean_top) / 12.0;
    const auto lo = std::lower_bound(tr.group_on.begin(), tr.group_on.end(), on - cues::kDensityHalf_s);
    const auto hi = std::upper_bound(tr.group_on.begin(), tr.group_on.end(), on + cues::kDensityHalf_s);
    c[10] = static_cast<double>(hi - lo) / (2.0 * cues::kDensityHalf_s);
  }
  return out;
}

// MusicParams::piece_normalise: every column standardised over the frames.
void standardise_columns(core::RowMatrix& m) {
  const Eigen::Index n = m.rows();
  if (n == 0) return;
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    auto col = m.col(c);
    const double mean = col.mean();
    const double sd = std::sqrt((col.array() - mean).square().mean());
    col.array() -= mean;
    if (sd > 1e-9 * std::max(1.0, std::abs(mean))) col /= sd;
  }
}

// Index of the onset group nearest to t (at an exact midpoint the earlier).
std::size_t nearest_group(const std::vector<double>& gon, double t) {
  long k = last_at_or_before(gon, t);
  if (k < 0 || (k + 1 < static_cast<long>(gon.size()) &&
                gon[static_cast<std::size_t>(k + 1)] - t < t - gon[static_cast<std::size_t>(k)]))
    ++k;  // the next group is nearer (or there is none before t)
  return static_cast<std::size_t>(k);
}

void append_columns(const core::RowMatrix& cue, core::RowMatrix& m) {
  const Eigen::Index w = m.cols();
  m.conservativeResize(Eigen::NoChange, w + cue.cols());
  m.rightCols(cue.cols()) = cue;
}

void append_columns(const core::RowMatrix& cue, Features& f) {
  append_columns(cue, f.spatial);
  append_columns(cue, f.temporal);
}

// The pedal cues of frames without a known pedal: never held, no press.
core::RowMatrix no_pedal(Eigen::Index n) {
  core::RowMatrix cue(n, core::kPedalCueInputs);
  cue.col(pedal::kHeld).setZero();
  cue.col(pedal::kPressOffset).setConstant(pedal::kPressCap_s);
  return cue;
}

// Appends the kNoteCueInputs columns to both input matrices.
void append_note_cues(const Track& tr, const std::vector<double>& times, Features& f) {
  const Eigen::Index n = f.spatial.rows();
  core::RowMatrix cue(n, core::kNoteCueInputs);
  const std::vector<GroupCues> gc = group_cues(tr);
  const auto& gon = tr.group_on;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = times[static_cast<std::size_t>(i)];
    const std::size_t g = nearest_group(gon, t);
    const double d = t - gon[g];
    cue(i, cues::kOffset) = std::clamp(d, -cues::kOffsetCap_s, cues::kOffsetCap_s);
    cue(i, cues::kProximity) = std::max(0.0, 1.0 - std::abs(d) / cues::kProximityWidth_s);
    for (int c = 0; c < cues::kGroupColumns; ++c) cue(i, cues::kLoudnessRise + c) = gc[g].c[static_cast<std::size_t>(c)];
  }
  append_columns(cue, f);
}

// Appends the kMetricCueInputs columns (MusicParams::metric_cues).
void append_metric_cues(const Track& tr, const core::Meter& meter, const std::vector<double>& times,
                        Features& f) {
  const Eigen::Index n = f.spatial.rows();
  core::RowMatrix cue = core::RowMatrix::Zero(n, core::kMetricCueInputs);
  const auto& gon = tr.group_on;
  std::vector<core::MetricPosition> at(gon.size());
  for (std::size_t g = 0; g < gon.size(); ++g) at[g] = core::metric_position(meter, gon[g]);
  for (Eigen::Index i = 0; i < n && !gon.empty(); ++i) {
    const core::MetricPosition& p = at[nearest_group(gon, times[static_cast<std::size_t>(i)])];
    if (!p.known) continue;
    const double angle = 6.283185307179586 * p.bar_phase;  // 2 pi
    cue(i, metric::kBeatPhase) = p.beat_phase;
    cue(i, metric::kBarCos) = std::cos(angle);
    cue(i, metric::kBarSin) = std::sin(angle);
    cue(i, metric::kStrength) = p.strength;
  }
  append_columns(cue, f);
}

// Appends the kPedalCueInputs columns (MusicParams::pedal_cues) to the temporal inputs.
void append_pedal_cues(const Track& tr, const core::Pedal& pedal, const std::vector<double>& times, Features& f) {
  const Eigen::Index n = f.temporal.rows();
  core::RowMatrix cue = no_pedal(n);
  const auto& gon = tr.group_on;
  core::RowMatrix at = no_pedal(static_cast<Eigen::Index>(gon.size()));  // per group
  for (std::size_t g = 0; g < gon.size(); ++g) {
    const auto k = static_cast<Eigen::Index>(g);
    at(k, pedal::kHeld) = pedal.held_at(gon[g]) ? 1.0 : 0.0;
    at(k, pedal::kPressOffset) =
        std::clamp(pedal.to_nearest_press(gon[g], pedal::kPressCap_s), -pedal::kPressCap_s, pedal::kPressCap_s);
  }
  for (Eigen::Index i = 0; i < n && !gon.empty(); ++i)
    cue.row(i) = at.row(static_cast<Eigen::Index>(nearest_group(gon, times[static_cast<std::size_t>(i)])));
  append_columns(cue, f.temporal);
}

// Appends the cue columns MusicParams asks for (note, metric, then pedal cues).
void append_cues(const Track& tr, const core::NoteArrays& notes, const core::MusicParams& params,
                 const std::vector<double>& times, Features& f) {
  if (params.note_cues) append_note_cues(tr, times, f);
  if (params.metric_cues) append_metric_cues(tr, notes.meter, times, f);
  if (params.pedal_cues) append_pedal_cues(tr, notes.pedal, times, f);
}

// The argument checks made before the notes are read, in the order their errors are reported.
void check_arguments(const core::NoteArrays& notes, const core::MusicParams& params, double fps,
                     Eigen::Index frames) {
  params.validate();
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  if (frames < -1) core::throw_invalid_argument("frames", "must be -1 (cover the notes) or >= 0");
  notes.meter.validate("notes.meter");
  notes.pedal.validate("notes.pedal");
}

// Features of n frames with every spatial input 0 and every temporal input the cap.
Features blank_features(int program, const core::MusicParams& params, double fps, Eigen::Index n) {
  Features f;
  f.fps = fps;
  f.sustained = is_sustained(program, params);
  f.spatial.setZero(n, kSpatialInputs);
  f.temporal.setConstant(n, kTemporalInputs, params.missing_peak_cap_s);
  f.contour.setZero(n);
  f.loudness.setZero(n);
  return f;
}

// A track without notes: every feature 0 or the cap, with a warning.
void fill_silent_track(const core::MusicParams& params, Features& f) {
  const Eigen::Index n = f.spatial.rows();
  f.warnings.push_back({"the track has no notes: every feature is 0 or the cap", {}});
  if (n > 0) f.spatial.col(spatial::kPhraseDuration).setZero();
  for (int c = spatial::kPitchMaxToMin; c <= spatial::kLoudnessMaxToMin; ++c)
    f.spatial.col(c).setConstant(params.missing_peak_cap_s);
  if (params.spatial_cue_inputs() > 0) append_columns(core::RowMatrix::Zero(n, params.spatial_cue_inputs()), f);
  if (params.pedal_cues) append_columns(no_pedal(n), f.temporal);
}

std::vector<double> frame_times(Eigen::Index n, double fps) {
  std::vector<double> times(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) times[static_cast<std::size_t>(i)] = static_cast<double>(i) / fps;
  return times;
}

// Contour (pf) and loudness (lf) at kFineRate_hz over a span that does not
// depend on fps beyond the last frame.
void sample_fine_series(const Track& tr, const core::MusicParams& params, double kappa, double last_frame,
                        FineSeries& pf, FineSeries& lf) {
  const double start = std::min(0.0, tr.on.front()) - params.window_s - 1.0;
  const double stop = std::max(last_frame, tr.last_offset()) + 1.0;
  const double j0 = std::floor(start * kFineRate_hz);
  const auto count = static_cast<std::size_t>(std::ceil(stop * kFineRate_hz) - j0);
  detail::Times ft;
  ft.first = (j0 + 0.5) / kFineRate_hz;
  ft.step = 1.0 / kFineRate_hz;
  for (FineSeries* s : {&pf, &lf}) {
    s->t0 = j0 / kFineRate_hz;
    s->rate = kFineRate_hz;
    s->x.resize(count);
  }
  detail::contour_at(tr, params.contour_smoothing_s, ft, count, pf.x.data());
  detail::loudness_at(tr, kappa, ft, count, lf.x.data());
  pf.set_reference();
  lf.set_reference();
}

// Contour and loudness maxima and minima (seconds) on the fine series.
void find_peaks(const FineSeries& pf, const FineSeries& lf, const core::MusicParams& params, Features& f) {
  const auto pe = core::find_extrema(pf.x.data(), static_cast<Eigen::Index>(pf.x.size()),
                                     params.pitch_prominence);
  const auto le = core::find_extrema(lf.x.data(), static_cast<Eigen::Index>(lf.x.size()),
                                     params.loudness_prominence);
  f.pitch_maxima_s = times_of(pe.maxima, pf);
  f.pitch_minima_s = times_of(pe.minima, pf);
  f.loudness_maxima_s = times_of(le.maxima, lf);
  f.loudness_minima_s = times_of(le.minima, lf);
}

void record_phrases(const Phrasing& ph, Features& f) {
  f.phrase_end_s = ph.end;
  for (std::size_t k = 0; k < ph.start.size(); ++k) f.phrases.emplace_back(ph.start[k], ph.end[k]);
}

// Inputs 1-20: p and L at 10 evenly spaced times across W, oldest first;
// the last (at t) is also Features::contour and ::loudness.
void sample_windows(const Track& tr, const core::MusicParams& params, double kappa,
                    const std::vector<double>& times, Features& f) {
  const Eigen::Index n = f.spatial.rows();
  std::vector<double> shifted(times.size()), p(times.size()), l(times.size());
  for (int k = 0; k < kWindowSamples; ++k) {
    const double d = params.window_s * static_cast<double>(kWindowSamples - 1 - k) /
                     static_cast<double>(kWindowSamples - 1);
    for (std::size_t i = 0; i < times.size(); ++i) shifted[i] = times[i] - d;
    detail::contour_at(tr, params.contour_smoothing_s, {shifted.data()}, shifted.size(), p.data());
    detail::loudness_at(tr, kappa, {shifted.data()}, shifted.size(), l.data());
    for (Eigen::Index i = 0; i < n; ++i) {
      f.spatial(i, spatial::kPitch + k) = p[static_cast<std::size_t>(i)];
      f.spatial(i, spatial::kLoudness + k) = l[static_cast<std::size_t>(i)];
    }
  }
  f.contour = f.spatial.col(spatial::kPitch + kWindowSamples - 1);
  f.loudness = f.spatial.col(spatial::kLoudness + kWindowSamples - 1);
}

using InputRow = core::RowMatrix::RowXpr;

// Inputs 21-23: onsets per second in W1, W2, W3.
void onset_density(const std::vector<double>& onsets, const core::MusicParams& params, double t,
                   InputRow row) {
  auto count_before = [&](double x) {  // onsets < x
    return static_cast<double>(std::lower_bound(onsets.begin(), onsets.end(), x) - onsets.begin());
  };
  auto count_at_or_before = [&](double x) {
    return static_cast<double>(std::upper_bound(onsets.begin(), onsets.end(), x) - onsets.begin());
  };
  const double tw = params.window_s, t2 = params.split2_s, t3 = params.split3_s;
  row(spatial::kDensity + 0) = (count_before(t - t2) - count_before(t - tw)) / (tw - t2);
  row(spatial::kDensity + 1) = (count_before(t - t3) - count_before(t - t2)) / (t2 - t3);
  row(spatial::kDensity + 2) = (count_at_or_before(t) - count_before(t - t3)) / t3;
}

// Running integrals of the contour and loudness at the four window edges
// t - T_W, t - T_2, t - T_3, t; they only move forward with t.
struct WindowSums {
  WindowSums(const FineSeries& pf_, const FineSeries& lf_, const core::MusicParams& params)
      : pf(pf_), lf(lf_), edges{params.window_s, params.split2_s, params.split3_s, 0.0},
        pcur(4, detail::RunningIntegral(pf_)), lcur(4, detail::RunningIntegral(lf_)) {}
  const FineSeries& pf;
  const FineSeries& lf;
  const double edges[4];
  std::vector<detail::RunningIntegral> pcur, lcur;
};

// Inputs 24-35: contour and loudness means and variances over W1, W2, W3.
void window_means_and_variances(WindowSums& ws, double t, InputRow row) {
  double p1[4], p2[4], l1[4], l2[4];
  for (int e = 0; e < 4; ++e) {
    ws.pcur[static_cast<std::size_t>(e)].at(t - ws.edges[e], p1[e], p2[e]);
    ws.lcur[static_cast<std::size_t>(e)].at(t - ws.edges[e], l1[e], l2[e]);
  }
  for (int w = 0; w < 3; ++w) {
    const double len = ws.edges[w] - ws.edges[w + 1];
    double m, v;
    detail::window_stats(ws.pf, len, p1[w], p2[w], p1[w + 1], p2[w + 1], m, v);
    row(spatial::kPitchMean + w) = m;
    row(spatial::kPitchVar + w) = v;
    detail::window_stats(ws.lf, len, l1[w], l2[w], l1[w + 1], l2[w + 1], m, v);
    row(spatial::kLoudnessMean + w) = m;
    row(spatial::kLoudnessVar + w) = v;
  }
}

// Inputs 36-39: extremum flags and maximum-to-minimum times.
void extremum_inputs(const Features& f, double t, double dt, double cap, InputRow row) {
  row(spatial::kPitchFlag) = extremum_flag(f.pitch_maxima_s, f.pitch_minima_s, t, dt);
  row(spatial::kLoudnessFlag) = extremum_flag(f.loudness_maxima_s, f.loudness_minima_s, t, dt);
  row(spatial::kPitchMaxToMin) = max_to_min(f.pitch_maxima_s, f.pitch_minima_s, t, cap);
  row(spatial::kLoudnessMaxToMin) = max_to_min(f.loudness_maxima_s, f.loudness_minima_s, t, cap);
}

// Inputs 40-41: phrase-end flag and the duration of the phrase that owns t.
void phrase_inputs(const Phrasing& ph, double t, double dt, InputRow row) {
  const long k = last_at_or_before(ph.end, t + dt);  // latest end <= t + dt
  bool flag = k >= 0 && ph.end[static_cast<std::size_t>(k)] >= t - dt;
  row(spatial::kPhraseEndFlag) = flag ? 1.0 : 0.0;
  long p = last_at_or_before(ph.start, t);
  if (p < 0) p = 0;
  row(spatial::kPhraseDuration) = ph.end[static_cast<std::size_t>(p)] - ph.start[static_cast<std::size_t>(p)];
}

// Temporal inputs: times since the recent maxima and until the next, capped.
void temporal_inputs(const Features& f, double t, double cap, InputRow trow) {
  for (int which = 0; which < 2; ++which) {
    const auto& mx = which == 0 ? f.pitch_maxima_s : f.loudness_maxima_s;
    const int since = which == 0 ? temporal::kSincePitchMax : temporal::kSinceLoudnessMax;
    const int until = which == 0 ? temporal::kUntilPitchMax : temporal::kUntilLoudnessMax;
    const long k = last_at_or_before(mx, t);
    for (int j = 0; j < kPeakHistory; ++j) {
      const long q = k - j;
      trow(since + j) = q >= 0 ? std::min(cap, t - mx[static_cast<std::size_t>(q)]) : cap;
    }
    trow(until) = (k + 1 < static_cast<long>(mx.size()))
                      ? std::min(cap, mx[static_cast<std::size_t>(k + 1)] - t)
                      : cap;
  }
}

// Inputs 21-41 and the temporal inputs, in one forward sweep over the frames.
void sweep_frames(const Track& tr, const core::MusicParams& params, const FineSeries& pf, const FineSeries& lf,
                  const Phrasing& ph, const std::vector<double>& times, Features& f) {
  const double cap = params.missing_peak_cap_s;
  const double dt = params.flag_dt_s;
  const std::vector<double>& onsets = tr.on;  // sorted
  WindowSums ws(pf, lf, params);
  for (Eigen::Index i = 0; i < f.spatial.rows(); ++i) {
    const double t = times[static_cast<std::size_t>(i)];
    onset_density(onsets, params, t, f.spatial.row(i));
    window_means_and_variances(ws, t, f.spatial.row(i));
    extremum_inputs(f, t, dt, cap, f.spatial.row(i));
    phrase_inputs(ph, t, dt, f.spatial.row(i));
    temporal_inputs(f, t, cap, f.temporal.row(i));
  }
}

}  // namespace

std::vector<double> pitch_contour_at(const core::NoteArrays& notes, const core::MusicParams& params,
                                     const std::vector<double>& times_s) {
  params.validate();
  if (!std::is_sorted(times_s.begin(), times_s.end())) core::throw_invalid_argument("times_s", "must be sorted");
  const Track tr = detail::make_track(notes);
  std::vector<double> out(times_s.size());
  detail::contour_at(tr, params.contour_smoothing_s, {times_s.data()}, times_s.size(), out.data());
  return out;
}

std::vector<double> loudness_at(const core::NoteArrays& notes, int program,
                                const core::MusicParams& params, const std::vector<double>& times_s) {
  params.validate();
  if (!std::is_sorted(times_s.begin(), times_s.end())) core::throw_invalid_argument("times_s", "must be sorted");
  const Track tr = detail::make_track(notes);
  std::vector<double> out(times_s.size());
  detail::loudness_at(tr, effective_kappa(program, params), {times_s.data()}, times_s.size(), out.data());
  return out;
}

Eigen::Index covered_frames(const core::NoteArrays& notes, double fps) {
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  double last = 0.0;
  for (double o : notes.offset_s) last = std::max(last, o);
  where.field = "notes.offset_s";
  core::check_duration(last, core::ErrorKind::kInvalidArgument, where);
  return notes.size() ? static_cast<Eigen::Index>(std::ceil(last * fps - 1e-9)) + 1 : 0;
}

Eigen::Index feature_frames(const core::NoteArrays& notes, double fps, Eigen::Index frames) {
  if (frames < -1) core::throw_invalid_argument("frames", "must be -1 (cover the notes) or >= 0");
  if (frames == -1) frames = covered_frames(notes, fps);
  core::Location where;
  where.field = "frames";
  core::check_frame_count(frames, core::ErrorKind::kInvalidArgument, where);
  return frames;
}

Features extract_features(const core::NoteArrays& notes, int program,
                          const core::MusicParams& params, double fps, Eigen::Index frames) {
  check_arguments(notes, params, fps, frames);
  if (params.causal) {
    Features f = extract_causal_features(notes, program, params, fps, frames);
    f.onset_groups_s = detail::make_track(notes).group_on;
    return f;
  }
  const Track tr = detail::make_track(notes);
  covered_frames(notes, fps);  // whatever `frames` says: the fine series run to the last offset
  const Eigen::Index n = feature_frames(notes, fps, frames);
  Features f = blank_features(program, params, fps, n);
  f.onset_groups_s = tr.group_on;
  if (tr.empty()) {
    fill_silent_track(params, f);
    return f;
  }
  const double kappa = effective_kappa(program, params);
  const std::vector<double> times = frame_times(n, fps);
  FineSeries pf, lf;
  sample_fine_series(tr, params, kappa, n > 0 ? times.back() : 0.0, pf, lf);
  find_peaks(pf, lf, params, f);
  const Phrasing ph = phrases_of(tr, params.phrase_factor);
  record_phrases(ph, f);
  if (n > 0) {
    sample_windows(tr, params, kappa, times, f);
    sweep_frames(tr, params, pf, lf, ph, times, f);
    if (params.piece_normalise) {
      standardise_columns(f.spatial);
      standardise_columns(f.temporal);
    }
  }
  append_cues(tr, notes, params, times, f);
  return f;
}

const std::array<const char*, kSpatialInputs>& spatial_names() {
  static const std::array<const char*, kSpatialInputs> names = {
      "pitch_w0", "pitch_w1", "pitch_w2", "pitch_w3", "pitch_w4",
      "pitch_w5", "pitch_w6", "pitch_w7", "pitch_w8", "pitch_w9",
      "loudness_w0", "loudness_w1", "loudness_w2", "loudness_w3", "loudness_w4",
      "loudness_w5", "loudness_w6", "loudness_w7", "loudness_w8", "loudness_w9",
      "density_1", "density_2", "density_3",
      "pitch_mean_1", "pitch_mean_2", "pitch_mean_3",
      "pitch_var_1", "pitch_var_2", "pitch_var_3",
      "loudness_mean_1", "loudness_mean_2", "loudness_mean_3",
      "loudness_var_1", "loudness_var_2", "loudness_var_3",
      "pitch_peak_flag", "loudness_peak_flag",
      "pitch_max_to_min_s", "loudness_max_to_min_s",
      "phrase_end_flag", "phrase_duration_s"};
  return names;
}

const std::array<const char*, core::kNoteCueInputs>& cue_names() {
  static const std::array<const char*, core::kNoteCueInputs> names = {
      "cue_onset_offset_s", "cue_onset_proximity", "cue_loudness_rise", "cue_loudness_over_context",
      "cue_loudness_over_next", "cue_interval_from_prev", "cue_interval_to_next", "cue_ioi_before_s",
      "cue_gap_after_s", "cue_gap_ratio_log2", "cue_chord_size", "cue_register_oct", "cue_density"};
  return names;
}

const std::array<const char*, core::kMetricCueInputs>& metric_cue_names() {
  static const std::array<const char*, core::kMetricCueInputs> names = {
      "cue_beat_phase", "cue_bar_phase_cos", "cue_bar_phase_sin", "cue_metric_strength"};
  return names;
}

const std::array<const char*, core::kPedalCueInputs>& pedal_cue_names() {
  static const std::array<const char*, core::kPedalCueInputs> names = {"cue_pedal_held", "cue_pedal_press_s"};
  return names;
}

const std::array<const char*, kTemporalInputs>& temporal_names() {
  static const std::array<const char*, kTemporalInputs> names = {
      "since_pitch_max_1_s", "since_pitch_max_2_s", "since_pitch_max_3_s",
      "since_pitch_max_4_s", "since_pitch_max_5_s", "since_pitch_max_6_s",
      "since_pitch_max_7_s", "since_pitch_max_8_s", "since_pitch_max_9_s",
      "since_pitch_max_10_s", "until_pitch_max_s",
      "since_loudness_max_1_s", "since_loudness_max_2_s", "since_loudness_max_3_s",
      "since_loudness_max_4_s", "since_loudness_max_5_s", "since_loudness_max_6_s",
      "since_loudness_max_7_s", "since_loudness_max_8_s", "since_loudness_max_9_s",
      "since_loudness_max_10_s", "until_loudness_max_s"};
  return names;
}

std::vector<double> Features::times() const {
  std::vector<double> t(static_cast<std::size_t>(frames()));
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / fps;
  return t;
}

}  // namespace midimotion::music
