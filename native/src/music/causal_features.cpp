#include "midimotion/music/causal_features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/peaks.h"

namespace midimotion::music {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// CDF of the centred triangular kernel of half width h at x.
double tri_cdf(double x, double h) {
  if (x <= -h) return 0.0;
  if (x >= h) return 1.0;
  const double h2 = 2.0 * h * h;
  if (x <= 0.0) return (x + h) * (x + h) / h2;
  return 1.0 - (h - x) * (h - x) / h2;
}

struct HeldNote {
  double on = 0.0, off = std::numeric_limits<double>::infinity(), amp = 0.0;
  int pitch = 0;
};

// One onset group as known so far (see the header).
struct Group {
  double on = 0.0, top = 0.0, lambda = 0.0;
  int size = 0;
  double mean_ioi = 0.0;  // mean inter-onset interval of the groups up to this one (0 for the first)
};

// A sampled series kept over the recent history, indexed by absolute fine cell.
struct History {
  long first = 0;          // absolute cell of x[0]
  std::vector<double> x;
  long end() const { return first + static_cast<long>(x.size()); }  // next cell
  // The sample of `cell`, clamped to the cells kept (callers stay within them).
  double at(long cell) const { return x[static_cast<std::size_t>(std::clamp(cell, first, end() - 1) - first)]; }
  void drop_before(long cell) {
    if (cell - first < static_cast<long>(x.size() / 2) || cell <= first) return;  // amortised
    x.erase(x.begin(), x.begin() + (cell - first));
    first = cell;
  }
};

// Extrema of one series as found so far: position (absolute cell) -> first found time.
struct FoundExtrema {
  std::map<double, double> maxima, minima;
  std::vector<double> max_s, min_s;  // the current frame's, times in seconds, increasing
  double max_found = -1.0, min_found = -1.0;  // first-found time of the latest found of each
  std::vector<double> all_max_s, all_min_s;   // every extremum ever found (Features::record)
};

// The fine cell holding the latest midpoint at or before x seconds.
long cell_at_or_before(double x) { return static_cast<long>(std::floor(x * kFineRate_hz - 0.5)); }
double cell_time(double cell) { return (cell + 0.5) / kFineRate_hz; }

}  // namespace

struct CausalMusic::Impl {
  core::MusicParams params;
  core::Meter meter;
  double log_kappa = 0.0;
  bool sustained = false;
  double last_event = 0.0;
  // Notes and groups.
  std::vector<double> onsets;   // every note's onset, in order
  std::vector<HeldNote> sounding;  // held, or released after the last fine cell computed
  std::vector<Group> groups;
  std::vector<std::pair<double, double>> steps;  // contour r: (time, value from then on)
  // Fine series.
  History pitch, loud;
  FoundExtrema pitch_x, loud_x;
  // Phrases.
  int phrase = 0;               // phrases ended so far
  std::size_t phrase_first = 0; // first group of the phrase in progress
  std::size_t ended_group = std::numeric_limits<std::size_t>::max();  // group whose phrase ended
  double ended_at = -1.0, ended_start = 0.0;
  std::vector<std::pair<double, double>> phrases;  // ended (start, end moment)
  // Running normalisation (Welford), per column of the thesis's inputs.
  long normalised = 0;
  std::vector<double> mean, m2;
  double contour_now = 0.0, loudness_now = 0.0;

  double contour_value(double s) const;
  double loudness_value(double s) const;
  void compute_cells(long last);
  void find(History& h, double prominence, double t, FoundExtrema& out) const;
  void update_phrases(double t, double* row);
  void normalise(double* spatial_row, double* temporal_row);
  void compute(double t, double* spatial_row, double* temporal_row);
};

namespace {

// r(x): the value of the last step at or before x (the first step's before it).
double held_contour(const std::vector<std::pair<double, double>>& steps, double x, std::size_t* k_out) {
  auto it = std::upper_bound(steps.begin(), steps.end(), x,
                             [](double v, const std::pair<double, double>& s) { return v < s.first; });
  const std::size_t k = static_cast<std::size_t>(it - steps.begin());
  if (k_out) *k_out = k;
  return k == 0 ? steps.front().second : steps[k - 1].second;
}

}  // namespace

double CausalMusic::Impl::contour_value(double s) const {
  if (steps.empty()) return 0.0;
  const double w = params.contour_smoothing_s;
  if (!(w > 0.0)) return held_contour(steps, s, nullptr);
  const double h = 0.5 * w;
  std::size_t k = 0;
  double v = held_contour(steps, s - w, &k);  // r(s - w); steps k.. lie after s - w
  double before = v;
  for (; k < steps.size() && steps[k].first <= s; ++k) {
    v += (steps[k].second - before) * tri_cdf((s - h) - steps[k].first, h);
    before = steps[k].second;
  }
  return v;
}

double CausalMusic::Impl::loudness_value(double s) const {
  double sum = 0.0;
  for (const HeldNote& n : sounding)
    if (n.on <= s && s < n.off) sum += log_kappa == 0.0 ? n.amp : n.amp * std::exp(log_kappa * (s - n.on));
  return sum;
}

// Fine cells up to `last` (absolute), then what is no longer needed is dropped.
void CausalMusic::Impl::compute_cells(long last) {
  for (long c = pitch.end(); c <= last; ++c) {
    const double s = cell_time(static_cast<double>(c));
    pitch.x.push_back(contour_value(s));
    loud.x.push_back(loudness_value(s));
  }
  const double now = cell_time(static_cast<double>(last));
  sounding.erase(std::remove_if(sounding.begin(), sounding.end(), [now](const HeldNote& n) { return n.off <= now; }),
                 sounding.end());
  const long keep = last - static_cast<long>(kCausalHistory_s * kFineRate_hz);
  pitch.drop_before(keep);
  loud.drop_before(keep);
  // Contour steps before the smoothing window: keep the last of them (r there).
  const double oldest = now - params.contour_smoothing_s;
  std::size_t k = 0;
  while (k + 1 < steps.size() && steps[k + 1].first <= oldest) ++k;
  if (k > 64) steps.erase(steps.begin(), steps.begin() + static_cast<long>(k));
}

// The extrema of the kept history ending at t; new ones are found at t.
void CausalMusic::Impl::find(History& h, double prominence, double t, FoundExtrema& out) const {
  const long last = h.end() - 1;
  const long from = std::max(h.first, last + 1 - static_cast<long>(kCausalHistory_s * kFineRate_hz));
  const double* x = h.x.data() + (from - h.first);
  const core::ExtremaResult e = core::find_extrema(x, last + 1 - from, prominence);
  auto update = [&](const std::vector<core::Extremum>& found, std::map<double, double>& seen,
                    std::vector<double>& times, double& latest, std::vector<double>& all) {
    times.clear();
    latest = -1.0;
    for (const core::Extremum& x : found) {
      const double cell = static_cast<double>(from) + x.position;
      auto [it, fresh] = seen.emplace(cell, t);
      if (fresh) all.push_back(cell_time(cell));
      times.push_back(cell_time(cell));
      latest = std::max(latest, it->second);
    }
    while (!seen.empty() && seen.begin()->first < static_cast<double>(from)) seen.erase(seen.begin());
  };
  update(e.maxima, out.maxima, out.max_s, out.max_found, out.all_max_s);
  update(e.minima, out.minima, out.min_s, out.min_found, out.all_min_s);
}

namespace {

// The first fine cell whose midpoint is at or after x seconds.
long cell_at_or_after(double x) { return static_cast<long>(std::ceil(x * kFineRate_hz - 0.5)); }

// Mean and variance of the samples of cells [c0, c1).
void window_mean_var(const History& h, long c0, long c1, double& mean, double& var) {
  if (c1 <= c0) {
    mean = h.at(c0);
    var = 0.0;
    return;
  }
  const double ref = h.at(c0);
  double s1 = 0.0, s2 = 0.0;
  for (long c = c0; c < c1; ++c) {
    const double d = h.at(c) - ref;
    s1 += d;
    s2 += d * d;
  }
  const double n = static_cast<double>(c1 - c0);
  mean = ref + s1 / n;
  var = std::max(0.0, s2 / n - (s1 / n) * (s1 / n));
}

}  // namespace

CausalMusic::CausalMusic(const core::MusicParams& params, int program, double fps, core::Meter meter)
    : fps_(fps), impl_(std::make_unique<Impl>()) {
  params.validate();
  core::Location where;
  where.field = "fps";
  core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  meter.validate("meter");
  Impl& m = *impl_;
  m.params = params;
  m.meter = std::move(meter);
  m.sustained = is_sustained(program, params);
  m.log_kappa = m.sustained ? 0.0 : std::log(params.kappa);
  // The history before time 0 is silence: the window and a second more.
  const long start = -static_cast<long>(std::ceil((params.window_s + 1.0) * kFineRate_hz));
  m.pitch.first = m.loud.first = start;
  m.mean.assign(kSpatialInputs + kTemporalInputs, 0.0);
  m.m2.assign(kSpatialInputs + kTemporalInputs, 0.0);
}

CausalMusic::~CausalMusic() = default;
CausalMusic::CausalMusic(CausalMusic&&) noexcept = default;
CausalMusic& CausalMusic::operator=(CausalMusic&&) noexcept = default;

double CausalMusic::next_time() const { return static_cast<double>(frame_) / fps_; }

int CausalMusic::spatial_width() const { return kSpatialInputs + impl_->params.spatial_cue_inputs(); }
int CausalMusic::temporal_width() const { return kTemporalInputs + impl_->params.temporal_cue_inputs(); }
std::size_t CausalMusic::groups() const { return impl_->groups.size(); }
int CausalMusic::phrase() const { return impl_->phrase; }
double CausalMusic::contour() const { return impl_->contour_now; }
double CausalMusic::loudness() const { return impl_->loudness_now; }

namespace {

void check_event_time(double t, double last_event, double last_frame_time, bool any_frame) {
  if (!std::isfinite(t) || t < 0.0) core::throw_invalid_argument("t_s", "must be a finite music time >= 0");
  if (t < last_event)
    core::throw_invalid_argument("t_s", "events must come in time order (" + std::to_string(t) + " s after " +
                                            std::to_string(last_event) + " s)");
  if (any_frame && !(t > last_frame_time))
    core::throw_invalid_argument("t_s", "the event at " + std::to_string(t) +
                                            " s is not after the last computed frame (" +
                                            std::to_string(last_frame_time) + " s)");
}

}  // namespace

void CausalMusic::note_on(double t_s, int pitch, int velocity) {
  Impl& m = *impl_;
  check_event_time(t_s, m.last_event, static_cast<double>(frame_ - 1) / fps_, frame_ > 0);
  if (pitch < 0 || pitch > 127) core::throw_invalid_argument("pitch", "must be 0..127");
  if (velocity < 1 || velocity > 127) core::throw_invalid_argument("velocity", "must be 1..127");
  m.last_event = t_s;
  const double amp = velocity / 127.0;
  m.onsets.push_back(t_s);
  m.sounding.push_back({t_s, std::numeric_limits<double>::infinity(), amp, pitch});
  const bool first_note = m.groups.empty();
  if (first_note || t_s - m.groups.back().on > kChordTolerance_s) {
    Group g;
    g.on = t_s;
    g.top = pitch;
    if (!first_note) {
      const Group& first = m.groups.front();
      g.mean_ioi = (t_s - first.on) / static_cast<double>(m.groups.size());
    }
    m.groups.push_back(g);
    m.steps.emplace_back(t_s, pitch);
  } else if (pitch > m.groups.back().top) {
    m.groups.back().top = pitch;
    m.steps.back().second = pitch;  // one step per group, at its first onset
  }
  m.groups.back().lambda += amp;
  m.groups.back().size += 1;
  if (first_note) std::fill(m.pitch.x.begin(), m.pitch.x.end(), static_cast<double>(pitch));
}

void CausalMusic::note_off(double t_s, int pitch) {
  Impl& m = *impl_;
  check_event_time(t_s, m.last_event, static_cast<double>(frame_ - 1) / fps_, frame_ > 0);
  if (pitch < 0 || pitch > 127) core::throw_invalid_argument("pitch", "must be 0..127");
  m.last_event = t_s;
  for (HeldNote& n : m.sounding)
    if (n.pitch == pitch && std::isinf(n.off)) {
      n.off = t_s;
      return;
    }
  ++stray_offs_;
}

namespace {

using Row = double*;

// Inputs 1-20: the latest fine samples at or before 10 times across W.
void window_samples(const History& pitch, const History& loud, const core::MusicParams& p, double t, Row row) {
  for (int k = 0; k < kWindowSamples; ++k) {
    const double d = p.window_s * static_cast<double>(kWindowSamples - 1 - k) / static_cast<double>(kWindowSamples - 1);
    const long c = cell_at_or_before(t - d);
    row[spatial::kPitch + k] = pitch.at(c);
    row[spatial::kLoudness + k] = loud.at(c);
  }
}

// Inputs 21-23: onsets per second in W1, W2, W3 (every onset known is at or before t).
void onset_density(const std::vector<double>& on, const core::MusicParams& p, double t, Row row) {
  auto before = [&](double x) { return static_cast<double>(std::lower_bound(on.begin(), on.end(), x) - on.begin()); };
  const double tw = p.window_s, t2 = p.split2_s, t3 = p.split3_s;
  row[spatial::kDensity + 0] = (before(t - t2) - before(t - tw)) / (tw - t2);
  row[spatial::kDensity + 1] = (before(t - t3) - before(t - t2)) / (t2 - t3);
  row[spatial::kDensity + 2] = (static_cast<double>(on.size()) - before(t - t3)) / t3;
}

// Inputs 24-35 on the fine samples of W1 = [t-T_W, t-T_2), W2, W3 = [t-T_3, t].
void window_statistics(const History& pitch, const History& loud, const core::MusicParams& p, double t, Row row) {
  // W3 ends with the latest cell computed (its midpoint at or before t).
  const long edges[4] = {cell_at_or_after(t - p.window_s), cell_at_or_after(t - p.split2_s),
                         cell_at_or_after(t - p.split3_s), pitch.end()};
  for (int w = 0; w < 3; ++w) {
    double m = 0.0, v = 0.0;
    const long c0 = std::min(edges[w], edges[3]), c1 = std::min(edges[w + 1], edges[3]);
    window_mean_var(pitch, c0, c1, m, v);
    row[spatial::kPitchMean + w] = m;
    row[spatial::kPitchVar + w] = v;
    window_mean_var(loud, c0, c1, m, v);
    row[spatial::kLoudnessMean + w] = m;
    row[spatial::kLoudnessVar + w] = v;
  }
}

// Flag: the latest found maximum or minimum within 2 dt of being found.
double found_flag(const FoundExtrema& x, double t, double dt) {
  const bool in_max = x.max_found >= 0.0 && t - x.max_found <= 2.0 * dt;
  const bool in_min = x.min_found >= 0.0 && t - x.min_found <= 2.0 * dt;
  if (in_max && (!in_min || x.max_found >= x.min_found)) return 1.0;
  return in_min ? -1.0 : 0.0;
}

// The latest found maximum with a found minimum after it, to that minimum.
double found_max_to_min(const FoundExtrema& x, double cap) {
  for (std::size_t k = x.max_s.size(); k-- > 0;) {
    auto it = std::upper_bound(x.min_s.begin(), x.min_s.end(), x.max_s[k]);
    if (it != x.min_s.end()) return std::min(cap, *it - x.max_s[k]);
  }
  return cap;
}

// Inputs 36-39 and the temporal inputs from the found extrema.
void extremum_inputs(const FoundExtrema& px, const FoundExtrema& lx, const core::MusicParams& p, double t, Row row,
                     Row trow) {
  const double cap = p.missing_peak_cap_s;
  row[spatial::kPitchFlag] = found_flag(px, t, p.flag_dt_s);
  row[spatial::kLoudnessFlag] = found_flag(lx, t, p.flag_dt_s);
  row[spatial::kPitchMaxToMin] = found_max_to_min(px, cap);
  row[spatial::kLoudnessMaxToMin] = found_max_to_min(lx, cap);
  for (int which = 0; which < 2; ++which) {
    const std::vector<double>& mx = which == 0 ? px.max_s : lx.max_s;
    const int since = which == 0 ? temporal::kSincePitchMax : temporal::kSinceLoudnessMax;
    const int until = which == 0 ? temporal::kUntilPitchMax : temporal::kUntilLoudnessMax;
    const long k = static_cast<long>(mx.size()) - 1;
    for (int j = 0; j < kPeakHistory; ++j)
      trow[since + j] = k - j >= 0 ? std::min(cap, t - mx[static_cast<std::size_t>(k - j)]) : cap;
    trow[until] = cap;
  }
}

// The note-level cues of the latest onset group k (header: causal cues).
void note_cues(const std::vector<Group>& g, double t, Row c) {
  const std::size_t k = g.size() - 1;
  const Group& x = g[k];
  const std::size_t n = std::min<std::size_t>(k, cues::kContextGroups);
  double lambda_ctx = 0.0, ioi_ctx = 0.0, top_sum = 0.0;
  for (std::size_t j = k - n; j < k; ++j) {
    lambda_ctx += g[j].lambda;
    ioi_ctx += g[j + 1].on - g[j].on;
  }
  for (const Group& y : g) top_sum += y.top;
  const double since = t - x.on, gap = std::min(cues::kIoiCap_s, since);
  c[cues::kOffset] = std::min(since, cues::kOffsetCap_s);
  c[cues::kProximity] = std::max(0.0, 1.0 - since / cues::kProximityWidth_s);
  c[cues::kLoudnessRise] = x.lambda - (k ? g[k - 1].lambda : 0.0);
  c[cues::kLoudnessContext] = x.lambda - (n ? lambda_ctx / static_cast<double>(n) : 0.0);
  c[cues::kLoudnessOverNext] = 0.0;
  c[cues::kIntervalFromPrev] = k ? std::clamp(x.top - g[k - 1].top, -cues::kIntervalCap, cues::kIntervalCap) : 0.0;
  c[cues::kIntervalToNext] = 0.0;
  c[cues::kIoiBefore] = k ? std::min(cues::kIoiCap_s, x.on - g[k - 1].on) : cues::kIoiCap_s;
  c[cues::kGapAfter] = gap;
  const double local = n ? ioi_ctx / static_cast<double>(n) : 0.0;
  c[cues::kGapRatio] = local > 0.0 ? std::clamp(std::log2(std::max(gap, 1e-3) / local), -cues::kRatioCap, cues::kRatioCap) : 0.0;
  c[cues::kChordSize] = std::min<double>(x.size, cues::kChordCap);
  c[cues::kRegister] = (x.top - top_sum / static_cast<double>(g.size())) / 12.0;
  std::size_t in = 0;
  for (std::size_t j = k + 1; j-- > 0 && g[j].on >= x.on - 2.0 * cues::kDensityHalf_s;) ++in;
  c[cues::kDensity] = static_cast<double>(in) / (2.0 * cues::kDensityHalf_s);
}

void metric_cues(const core::Meter& meter, double onset, Row c) {
  const core::MetricPosition p = core::metric_position(meter, onset);
  for (int j = 0; j < core::kMetricCueInputs; ++j) c[j] = 0.0;
  if (!p.known) return;
  c[metric::kBeatPhase] = p.beat_phase;
  c[metric::kBarCos] = std::cos(kTwoPi * p.bar_phase);
  c[metric::kBarSin] = std::sin(kTwoPi * p.bar_phase);
  c[metric::kStrength] = p.strength;
}

// Standardises x by the running mean and sd of its column (Welford, this value included).
double running_standardise(double x, long n, double& mean, double& m2) {
  const double d = x - mean;
  mean += d / static_cast<double>(n);
  m2 += d * (x - mean);
  const double sd = std::sqrt(m2 / static_cast<double>(n));
  const double centred = x - mean;
  return sd > 1e-9 * std::max(1.0, std::abs(mean)) ? centred / sd : centred;
}

}  // namespace

// Inputs 40-41 and the phrase index: a phrase ends when the gap after its
// last group exceeds phrase_factor times the mean interval up to that group.
void CausalMusic::Impl::update_phrases(double t, double* row) {
  Impl& m = *this;
  const auto& g = m.groups;
  const std::size_t k = g.size() - 1;
  const double dt = m.params.flag_dt_s;
  if (m.ended_group != std::numeric_limits<std::size_t>::max() && k > m.ended_group) {
    m.phrase_first = m.ended_group + 1;  // the next phrase began with the next group
    m.ended_group = std::numeric_limits<std::size_t>::max();
  }
  const double moment = g[k].on + m.params.phrase_factor * g[k].mean_ioi;
  if (m.ended_group != k && g[k].mean_ioi > 0.0 && t >= moment) {
    m.ended_group = k;
    m.ended_at = moment;
    m.ended_start = g[m.phrase_first].on;
    m.phrases.emplace_back(m.ended_start, moment);
    ++m.phrase;
  }
  const bool ended = m.ended_group == k;
  row[spatial::kPhraseEndFlag] = (m.ended_at >= 0.0 && t >= m.ended_at && t - m.ended_at <= 2.0 * dt) ? 1.0 : 0.0;
  row[spatial::kPhraseDuration] = ended ? m.ended_at - m.ended_start : t - g[m.phrase_first].on;
}

void CausalMusic::Impl::normalise(double* srow, double* trow) {
  ++normalised;
  for (int c = 0; c < kSpatialInputs; ++c) srow[c] = running_standardise(srow[c], normalised, mean[c], m2[c]);
  for (int c = 0; c < kTemporalInputs; ++c) {
    const std::size_t j = static_cast<std::size_t>(kSpatialInputs + c);
    trow[c] = running_standardise(trow[c], normalised, mean[j], m2[j]);
  }
}

void CausalMusic::Impl::compute(double t, double* srow, double* trow) {
  compute_cells(cell_at_or_before(t));
  const long now = pitch.end() - 1;
  contour_now = pitch.at(now);
  loudness_now = loud.at(now);
  const int cue_width = params.spatial_cue_inputs();  // the same for both: no pedal cues with causal
  std::fill(srow, srow + kSpatialInputs + cue_width, 0.0);
  std::fill(trow, trow + kTemporalInputs + cue_width, params.missing_peak_cap_s);
  std::fill(trow + kTemporalInputs, trow + kTemporalInputs + cue_width, 0.0);
  if (groups.empty()) {  // silent: 0, the cap for inputs 38/39 and the temporal inputs
    srow[spatial::kPitchMaxToMin] = srow[spatial::kLoudnessMaxToMin] = params.missing_peak_cap_s;
    return;
  }
  find(pitch, params.pitch_prominence, t, pitch_x);
  find(loud, params.loudness_prominence, t, loud_x);
  window_samples(pitch, loud, params, t, srow);
  onset_density(onsets, params, t, srow);
  window_statistics(pitch, loud, params, t, srow);
  extremum_inputs(pitch_x, loud_x, params, t, srow, trow);
  update_phrases(t, srow);
  if (params.piece_normalise) normalise(srow, trow);
  double* cue = srow + kSpatialInputs;
  if (params.note_cues) note_cues(groups, t, cue);
  if (params.metric_cues) metric_cues(meter, groups.back().on, cue + (params.note_cues ? core::kNoteCueInputs : 0));
  std::copy(cue, cue + cue_width, trow + kTemporalInputs);
}

void CausalMusic::next(double* spatial_row, double* temporal_row) {
  impl_->compute(next_time(), spatial_row, temporal_row);
  ++frame_;
}

void CausalMusic::record(Features& out) const {
  const Impl& m = *impl_;
  out.sustained = m.sustained;
  out.pitch_maxima_s = m.pitch_x.all_max_s;
  out.pitch_minima_s = m.pitch_x.all_min_s;
  out.loudness_maxima_s = m.loud_x.all_max_s;
  out.loudness_minima_s = m.loud_x.all_min_s;
  for (auto* v : {&out.pitch_maxima_s, &out.pitch_minima_s, &out.loudness_maxima_s, &out.loudness_minima_s})
    std::sort(v->begin(), v->end());
  out.phrases = m.phrases;
  if (!m.groups.empty()) {
    const bool open = m.ended_group != m.groups.size() - 1;
    if (open) out.phrases.emplace_back(m.groups[m.phrase_first].on, std::max(next_time() - 1.0 / fps_, m.groups.back().on));
  }
  out.phrase_end_s.clear();
  for (const auto& p : out.phrases) out.phrase_end_s.push_back(p.second);
}

std::vector<NoteEvent> note_events(const core::NoteArrays& notes) {
  const std::size_t n = notes.size();
  if (notes.offset_s.size() != n || notes.pitch.size() != n || notes.velocity.size() != n)
    core::throw_invalid_argument("notes", "onset_s, offset_s, pitch and velocity must have the same length");
  std::vector<NoteEvent> ev;
  ev.reserve(2 * notes.size());
  for (std::size_t i = 0; i < notes.size(); ++i) {
    const double a = notes.onset_s[i], b = notes.offset_s[i];
    if (!std::isfinite(a) || !std::isfinite(b) || !(b >= a) || a < 0.0)
      core::throw_invalid_argument("notes[" + std::to_string(i) + "]",
                                   "onset and offset must be finite with 0 <= onset <= offset");
    ev.push_back({a, 0, i});
    ev.push_back({b, 1, i});
  }
  std::sort(ev.begin(), ev.end(), [&](const NoteEvent& x, const NoteEvent& y) {
    if (x.time != y.time) return x.time < y.time;
    if (x.type != y.type) return x.type < y.type;
    if (notes.pitch[x.note] != notes.pitch[y.note]) return notes.pitch[x.note] < notes.pitch[y.note];
    return x.note < y.note;
  });
  return ev;
}

Features extract_causal_features(const core::NoteArrays& notes, int program, const core::MusicParams& params,
                                 double fps, Eigen::Index frames) {
  const std::vector<NoteEvent> ev = note_events(notes);
  CausalMusic stream(params, program, fps, notes.meter);
  frames = feature_frames(notes, fps, frames);
  Features f;
  f.fps = fps;
  f.spatial.resize(frames, stream.spatial_width());
  f.temporal.resize(frames, stream.temporal_width());
  f.contour.resize(frames);
  f.loudness.resize(frames);
  std::size_t e = 0;
  for (Eigen::Index i = 0; i < frames; ++i) {
    const double t = stream.next_time();
    for (; e < ev.size() && ev[e].time <= t; ++e) {
      const std::size_t k = ev[e].note;
      if (ev[e].type == 0) stream.note_on(ev[e].time, notes.pitch[k], notes.velocity[k]);
      else stream.note_off(ev[e].time, notes.pitch[k]);
    }
    stream.next(f.spatial.row(i).data(), f.temporal.row(i).data());
    f.contour[i] = stream.contour();
    f.loudness[i] = stream.loudness();
  }
  stream.record(f);
  if (notes.empty()) f.warnings.push_back({"the track has no notes: every feature is 0 or the cap", {}});
  return f;
}

}  // namespace midimotion::music
