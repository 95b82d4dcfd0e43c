#include "midimotion/generate/generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/math.h"
#include "midimotion/core/rng.h"
#include "midimotion/generate/quartic.h"

namespace midimotion::generate {

namespace {

// Linear interpolation of a curve sampled at i / fps, held at the ends.
double at(const core::Vector& v, double fps, double t) {
  const double x = t * fps;
  if (!(x > 0.0)) return v[0];
  const Eigen::Index n = v.size();
  if (x >= static_cast<double>(n - 1)) return v[n - 1];
  const auto i = static_cast<Eigen::Index>(x);
  const double f = x - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

struct Hump {
  Eigen::Index lo, hi, top;
  double height;
};

// Humps of peak(t) separated by valleys at least `prominence` below the
// maxima on both sides (hysteresis scan).
std::vector<Hump> find_humps(const core::Vector& p, double prominence) {
  const Eigen::Index n = p.size();
  std::vector<Eigen::Index> maxima, valleys;
  bool seek_max = true;
  Eigen::Index imax = 0, imin = 0;
  for (Eigen::Index i = 1; i < n; ++i) {
    if (seek_max) {
      if (p[i] > p[imax]) {
        imax = i;
      } else {
        const double drop = p[imax] - p[i];
        if (drop > 0.0 && drop >= prominence) {
          maxima.push_back(imax);
          seek_max = false;
          imin = i;
        }
      }
    } else {
      if (p[i] < p[imin]) {
        imin = i;
      } else {
        const double rise = p[i] - p[imin];
        if (rise > 0.0 && rise >= prominence) {
          valleys.push_back(imin);
          seek_max = true;
          imax = i;
        }
      }
    }
  }
  if (seek_max) maxima.push_back(imax);
  std::vector<Hump> humps;
  for (std::size_t j = 0; j < maxima.size(); ++j) {
    Hump h;
    h.lo = j == 0 ? 0 : valleys[j - 1];
    h.hi = j < valleys.size() ? valleys[j] : n - 1;
    h.top = maxima[j];
    h.height = std::clamp(p[maxima[j]], 0.0, 1.0);
    if (h.height > 0.0) humps.push_back(h);
  }
  return humps;
}

// Draws a time within the hump, density proportional to peak(t).
double draw_time(const core::Vector& p, double fps, const Hump& h, core::Rng& rng) {
  double total = 0.0;
  for (Eigen::Index i = h.lo; i <= h.hi; ++i) total += std::max(0.0, p[i]);
  const double target = rng.uniform() * total;
  const double jitter = rng.uniform() - 0.5;
  Eigen::Index pick = h.top;
  double acc = 0.0;
  for (Eigen::Index i = h.lo; i <= h.hi; ++i) {
    acc += std::max(0.0, p[i]);
    if (acc > target) {
      pick = i;
      break;
    }
  }
  const double t = (static_cast<double>(pick) + jitter) / fps;
  return std::clamp(t, static_cast<double>(h.lo) / fps, static_cast<double>(h.hi) / fps);
}

// peak(t) through the threshold's ramp (threshold > 0), then raised to
// power (clamped to [0, 1]) and rescaled to the curve's mass, then clamped
// to 1 again; power <= 1 (0 = unresolved) leaves the curve.
core::Vector sharpen(const core::Vector& p, double power, double threshold) {
  core::Vector c = p.cwiseMax(0.0).cwiseMin(1.0);
  if (threshold > 0.0)
    c = ((c.array() - threshold) / (2.0 * core::kPeakRampHalfWidth) + 0.5).cwiseMax(0.0).cwiseMin(1.0).matrix();
  if (!(power > 1.0)) return c;
  const double mass = c.sum();
  core::Vector s = c.array().pow(power).matrix();
  const double smass = s.sum();
  if (smass > 0.0) s *= mass / smass;
  return s.cwiseMin(1.0);
}

double hump_mass(const core::Vector& p, const Hump& h) {
  double total = 0.0;
  for (Eigen::Index i = h.lo; i <= h.hi; ++i) total += std::max(0.0, p[i]);
  return total;
}

// Times at the (j + 1/2) / k quantiles of the hump's mass, j = 0..k-1; each
// frame's mass spread evenly over [i - 1/2, i + 1/2] frames.
std::vector<double> mass_quantiles(const core::Vector& p, double fps, const Hump& h, int k) {
  std::vector<double> out;
  if (k <= 0) return out;
  const double total = hump_mass(p, h);
  double acc = 0.0;
  Eigen::Index i = h.lo;
  for (int j = 0; j < k; ++j) {
    const double target = total * (j + 0.5) / k;
    while (i < h.hi && acc + std::max(0.0, p[i]) < target) acc += std::max(0.0, p[i++]);
    const double w = std::max(0.0, p[i]);
    const double frac = w > 0.0 ? std::clamp((target - acc) / w, 0.0, 1.0) : 0.5;
    const double t = (static_cast<double>(i) - 0.5 + frac) / fps;
    out.push_back(std::clamp(t, static_cast<double>(h.lo) / fps, static_cast<double>(h.hi) / fps));
  }
  return out;
}

}  // namespace

std::uint64_t hand_stream_seed(std::uint64_t seed, int hand) {
  return seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(hand + 1));
}

Eigen::Index target_peak_half_width(double peak_dt_s, double fps) {
  return static_cast<Eigen::Index>(std::floor(peak_dt_s * fps + 1e-9));
}

double target_peak_mass(double peak_dt_s, double fps) {
  return 2.0 * static_cast<double>(target_peak_half_width(peak_dt_s, fps)) + 1.0;
}

namespace {

// The depth draws' own stream (step 5), mixed into the hand's seed.
constexpr std::uint64_t kDepthStream = 0xD1B54A32D192ED03ULL;

}  // namespace

std::uint64_t depth_stream_seed(std::uint64_t seed, int hand) { return hand_stream_seed(seed, hand) ^ kDepthStream; }

double peak_elevation(const HandLimits& limits, core::Rng& rng) {
  const double lim = 80.0 * core::kPi / 180.0;
  const double phi = limits.depth_sd_rad > 0.0 ? rng.normal(limits.depth_mean_rad, limits.depth_sd_rad)
                                               : limits.depth_mean_rad;
  return std::clamp(phi, -lim, lim);
}

double positive_normal(double mean, double sd, core::Rng& rng, int* rejected) {
  for (int i = 0; i < 64; ++i) {
    const double x = rng.normal(mean, std::max(0.0, sd));
    if (x > 0.0) return x;
    ++*rejected;
  }
  return std::max(mean, 0.0);
}

HeldAxis draw_held_axis(const std::vector<double>& axes_rad, double axis_sigma_max_deg, core::Rng& rng) {
  HeldAxis a;
  a.theta = axes_rad[static_cast<std::size_t>(rng.below(axes_rad.size()))];
  a.sigma = (1.0 - rng.uniform()) * axis_sigma_max_deg * core::kPi / 180.0;  // (0, max]
  return a;
}

long axis_interval(double t_s, double axis_hold_s) {
  return static_cast<long>(core::saturating_round(std::floor(t_s / axis_hold_s), -(1L << 62), 1L << 62));
}

core::Vec3 peak_offset(double dist, double theta, double phi) {
  return core::Vec3(dist * std::sin(theta) * std::cos(phi), dist * std::cos(theta) * std::cos(phi),
                    dist * std::sin(phi));
}

double retarget_scale(const Retarget& retarget, const HandLimits& limits) {
  return retarget.rig_arm_length > 0.0 ? retarget.rig_arm_length / limits.arm_length : 1.0;
}

core::Vec3 retarget_point(const Retarget& retarget, const HandLimits& limits, const core::Vec3& body) {
  return retarget.rig_shoulder + retarget_scale(retarget, limits) * (body - retarget.performer_shoulder);
}

double swung(double theta, long peak_index, int swing) {
  return swing == 1 && peak_index % 2 == 1 ? theta + core::kPi : theta;
}

core::Vec3 swing_minimum(const core::Vec3& a, const core::Vec3& b) { return {0.0, 0.0, 0.5 * (a.z() + b.z())}; }

double min_segment_duration(double amplitude, double v_max, double a_max, double speed_factor, int profile) {
  if (profile != 0 && profile != 1) core::throw_invalid_argument("profile", "must be 0 (quartic) or 1 (ease)");
  const double A = std::abs(amplitude);
  const bool ease = profile == 1;
  const double speed = ease ? kEaseSpeedFactor : kQuarticSpeedFactor;
  const double accel = ease ? kEaseAccelFactor : kQuarticAccelFactor;
  return std::max(speed * A / v_max, std::sqrt(accel * A / a_max)) * speed_factor;
}

void validate_limits(const HandLimits& limits) {
  if (!(limits.v_max > 0.0) || !std::isfinite(limits.v_max))
    core::throw_invalid_argument("limits.v_max", "must be > 0");
  if (!(limits.a_max > 0.0) || !std::isfinite(limits.a_max))
    core::throw_invalid_argument("limits.a_max", "must be > 0");
  if (!(limits.arm_length > 0.0) || !std::isfinite(limits.arm_length))
    core::throw_invalid_argument("limits.arm_length", "must be > 0");
  if (!limits.centre.allFinite()) core::throw_invalid_argument("limits.centre", "must be finite");
}

void validate_retarget(const Retarget& retarget) {
  if (!(retarget.rig_arm_length >= 0.0) || !std::isfinite(retarget.rig_arm_length))
    core::throw_invalid_argument("retarget.rig_arm_length", "must be >= 0 (0 = the performer's)");
  if (!retarget.performer_shoulder.allFinite() || !retarget.rig_shoulder.allFinite())
    core::throw_invalid_argument("retarget", "shoulder positions must be finite");
}

void HandGenerationJob::validate() const {
  params.validate();
  if (hand != 0 && hand != 1) core::throw_invalid_argument("hand", "must be 0 (left) or 1 (right)");
  if (!(curves.fps > 0.0) || !std::isfinite(curves.fps)) core::throw_invalid_argument("curves.fps", "must be > 0");
  const Eigen::Index n = curves.peak.size();
  if (n < 1) core::throw_invalid_argument("curves.peak", "needs at least one frame");
  const std::pair<const char*, const core::Vector*> all[] = {
      {"curves.peak", &curves.peak},       {"curves.mu_m", &curves.mu_m},
      {"curves.sigma_m", &curves.sigma_m}, {"curves.mu_v", &curves.mu_v},
      {"curves.sigma_v", &curves.sigma_v}};
  for (const auto& [name, v] : all) {
    if (v->size() != n) core::throw_invalid_argument(name, "must have as many frames as curves.peak");
    if (!v->allFinite()) core::throw_invalid_argument(name, "must be finite");
  }
  if ((curves.sigma_m.array() < 0).any()) core::throw_invalid_argument("curves.sigma_m", "must be >= 0");
  if ((curves.sigma_v.array() < 0).any()) core::throw_invalid_argument("curves.sigma_v", "must be >= 0");
  validate_limits(limits);
  validate_retarget(retarget);
  for (std::size_t i = 0; i < phrases.size(); ++i) {
    if (!(phrases[i].second >= phrases[i].first) || !std::isfinite(phrases[i].first) ||
        !std::isfinite(phrases[i].second) || (i > 0 && phrases[i].first < phrases[i - 1].first))
      core::throw_invalid_argument("phrases[" + std::to_string(i) + "]",
                                   "phrases must be (start, end) pairs, sorted by start");
  }
  if (frames < -1) core::throw_invalid_argument("frames", "must be >= 0, or -1 to cover the curves");
  if (!(min_hump_prominence >= 0.0 && min_hump_prominence < 1.0))
    core::throw_invalid_argument("min_hump_prominence", "must be in [0, 1)");
  if (!(lead_min_s > 0.0) || !std::isfinite(lead_min_s)) core::throw_invalid_argument("lead_min_s", "must be > 0");
  if (!(peak_dt_s > 0.0) || !std::isfinite(peak_dt_s)) core::throw_invalid_argument("peak_dt_s", "must be > 0");
}

namespace {

struct Candidate {
  double t, prob;  // peak time (s) and its probability
};

// A kept peak: time, probability, amplitude m, velocity spread sv, direction.
struct Peak {
  double t, prob, m, sv, theta, phi;
};

using KeptPeaks = std::set<std::pair<double, std::size_t>>;  // (time, candidate index)

// The shortest segment that covers `amplitude` within the hand's limits.
double segment_min(const HandGenerationJob& job, double speed, double amplitude) {
  const int profile = job.params.trim_profile == 1 ? 1 : 0;  // -1 unresolved: the thesis's
  return min_segment_duration(amplitude, job.limits.v_max, job.limits.a_max, speed, profile);
}

// Step 1: candidate peaks (rate sampling on the sharpened curve, see generator.h).
std::vector<Candidate> sample_candidates(const HandGenerationJob& job, core::Rng& rng, GenerationReport& rep) {
  const auto& c = job.curves;
  const auto& P = job.params;
  const double fps = c.fps;
  const core::Vector sharpened =
      P.peak_sampling == 1 ? sharpen(c.peak, P.peak_power, P.peak_threshold) : core::Vector();
  const core::Vector& peak_curve = P.peak_sampling == 1 ? sharpened : c.peak;
  const std::vector<Hump> humps = find_humps(peak_curve, job.min_hump_prominence);
  rep.humps = static_cast<int>(humps.size());
  std::vector<Candidate> cand;
  if (P.peak_sampling == 1) {
    const double per_peak = target_peak_mass(job.peak_dt_s, fps);
    for (const Hump& h : humps) {
      const double e = hump_mass(peak_curve, h) / per_peak;
      const int k = static_cast<int>(std::floor(e)) + (rng.uniform() < e - std::floor(e) ? 1 : 0);
      for (double t : mass_quantiles(peak_curve, fps, h, k)) cand.push_back({t, std::min(1.0, e)});
    }
  } else {
    for (const Hump& h : humps) {
      if (rng.uniform() < h.height) cand.push_back({draw_time(c.peak, fps, h, rng), h.height});
    }
  }
  rep.candidates = static_cast<int>(cand.size());
  return cand;
}

// Step 2: trimming, most probable first: a candidate is kept when it leaves
// room for a segment to each kept neighbour.
KeptPeaks trim_candidates(const std::vector<Candidate>& cand, const HandGenerationJob& job, double speed,
                          GenerationReport& rep) {
  const auto& c = job.curves;
  const double fps = c.fps;
  // [D] At least one curve frame apart, whatever the amplitude: with mu_v <= 0
  // the segments need no time, and two candidates at one time (two humps
  // sharing their valley frame) would give the quartic chain equal times.
  auto gap_needed = [&](double t1, double t2) {
    const double v = std::max({at(c.mu_v, fps, t1), at(c.mu_v, fps, t2), 0.0});
    return std::max(2.0 * segment_min(job, speed, 2.0 * std::sqrt(v)), 1.0 / fps);
  };
  std::vector<std::size_t> order(cand.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (cand[a].prob != cand[b].prob) return cand[a].prob > cand[b].prob;
    return cand[a].t < cand[b].t;
  });
  KeptPeaks kept;
  for (std::size_t i : order) {
    const double t = cand[i].t;
    auto next = kept.lower_bound({t, 0});
    bool ok = true;
    if (next != kept.end() && next->first - t < gap_needed(t, next->first)) ok = false;
    if (ok && next != kept.begin()) {
      auto prev = std::prev(next);
      if (t - prev->first < gap_needed(prev->first, t)) ok = false;
    }
    if (ok) kept.insert({t, i});
  }
  rep.peaks = static_cast<int>(kept.size());
  rep.trimmed = rep.candidates - rep.peaks;
  {
    std::vector<double> muv(c.mu_v.data(), c.mu_v.data() + c.mu_v.size());
    std::nth_element(muv.begin(), muv.begin() + static_cast<long>(muv.size() / 2), muv.end());
    rep.t_seg_min_s = segment_min(job, speed, 2.0 * std::sqrt(std::max(0.0, muv[muv.size() / 2])));
  }
  return kept;
}

// Steps 3-5: spatial sampling and directions at each kept peak; the axis is
// held per phrase or per axis_hold_s.
std::vector<Peak> sample_peaks(const KeptPeaks& kept, const std::vector<Candidate>& cand,
                               const HandGenerationJob& job, const std::vector<double>& axes_rad, core::Rng& rng,
                               GenerationReport& rep) {
  const auto& c = job.curves;
  const auto& P = job.params;
  const double fps = c.fps;
  core::Rng depth_rng(depth_stream_seed(P.seed, job.hand));  // step 5, a stream of its own
  std::vector<Peak> peaks;
  long epoch = std::numeric_limits<long>::min();
  HeldAxis axis;
  const bool by_phrase = P.hold_axis_per_phrase && !job.phrases.empty();
  for (const auto& [t, idx] : kept) {
    long e;
    if (by_phrase) {
      auto it = std::upper_bound(job.phrases.begin(), job.phrases.end(), t,
                                 [](double x, const std::pair<double, double>& ph) { return x < ph.first; });
      e = static_cast<long>(it - job.phrases.begin()) - 1;  // -1: before the first phrase
    } else {
      e = axis_interval(t, P.axis_hold_s);
    }
    if (e != epoch) {
      epoch = e;
      axis = draw_held_axis(axes_rad, P.axis_sigma_max_deg, rng);
      ++rep.axis_changes;
    }
    Peak q;
    q.t = t;
    q.prob = cand[idx].prob;
    q.theta = swung(rng.normal(axis.theta, axis.sigma), static_cast<long>(peaks.size()), P.swing);
    q.phi = P.depth == 1 ? peak_elevation(job.limits, depth_rng) : 0.0;
    if (P.amplitude_sampling == 1) {
      q.m = std::max(0.0, at(c.mu_m, fps, t));
      q.sv = std::sqrt(std::max(0.0, at(c.mu_v, fps, t)));
    } else {
      q.m = positive_normal(at(c.mu_m, fps, t), at(c.sigma_m, fps, t), rng, &rep.resampled);
      q.sv = std::sqrt(positive_normal(at(c.mu_v, fps, t), at(c.sigma_v, fps, t), rng, &rep.resampled));
    }
    peaks.push_back(q);
  }
  return peaks;
}

// Steps 5-6: control points (offsets from the global centre, frontal plane):
// a lead-in at the centre, each peak and a minimum between neighbours, a
// lead-out at the centre.
void place_control_points(const std::vector<Peak>& peaks, const HandGenerationJob& job, double speed,
                          std::vector<double>& ct, std::vector<core::Vec3>& cp, GenerationReport& rep) {
  // The lead segments are single quartic segments: the quartic's factors
  // bound them whatever trim_profile says.
  auto lead = [&](double rise) {
    return std::max(job.lead_min_s, min_segment_duration(rise, job.limits.v_max, job.limits.a_max, speed, 0));
  };
  if (!peaks.empty()) {
    ct.push_back(peaks.front().t - lead(peaks.front().m + peaks.front().sv));
    cp.push_back(core::Vec3::Zero());
  }
  for (std::size_t q = 0; q < peaks.size(); ++q) {
    const Peak& a = peaks[q];
    const double da = a.m + a.sv;
    ct.push_back(a.t);
    cp.push_back(peak_offset(da, a.theta, a.phi));
    if (q + 1 < peaks.size()) {
      const Peak& b = peaks[q + 1];
      const double db = b.m + b.sv;
      const double r1 = a.m - a.sv, r2 = b.m - b.sv;
      ct.push_back(0.5 * (a.t + b.t));
      if (job.params.swing == 1) {  // the next peak is on the other end: through the centre
        cp.push_back(swing_minimum(peak_offset(da, a.theta, a.phi), peak_offset(db, b.theta, b.phi)));
        ++rep.minima_centre;
      } else if (r1 < da && r1 < db) {
        cp.push_back(peak_offset(r1, a.theta, a.phi));
        ++rep.minima_first;
      } else if (r2 < da && r2 < db) {
        cp.push_back(peak_offset(r2, b.theta, b.phi));
        ++rep.minima_second;
      } else {
        cp.push_back(core::Vec3::Zero());
        ++rep.minima_centre;
      }
    }
  }
  if (!peaks.empty()) {
    ct.push_back(peaks.back().t + lead(peaks.back().m + peaks.back().sv));
    cp.push_back(core::Vec3::Zero());
  }
  if (ct.empty()) {  // no peak at all: the hand rests at the centre
    ct.push_back(0.0);
    cp.push_back(core::Vec3::Zero());
  }
}

// Step 8 (applied to the control points: the quartic is affine-equivariant,
// so interpolating retargeted points equals retargeting the curve).
void retarget_control_points(const HandGenerationJob& job, const std::vector<core::Vec3>& cp, HandMotion& out) {
  out.control_points.resize(static_cast<Eigen::Index>(cp.size()), 3);
  for (std::size_t i = 0; i < cp.size(); ++i)
    out.control_points.row(static_cast<Eigen::Index>(i)) =
        retarget_point(job.retarget, job.limits, job.limits.centre + cp[i]).transpose();
}

// Step 7: per-axis quartic interpolation of the control points, sampled at
// the output rate.
void sample_quartics(const HandGenerationJob& job, HandMotion& out) {
  const auto& c = job.curves;
  const auto& P = job.params;
  const Eigen::Index frames =
      job.frames >= 0 ? job.frames
                      : core::saturating_round(static_cast<double>(c.size()) * P.fps / c.fps, 0, core::kMaxFrames + 1);
  {
    core::Location where;
    where.field = "frames";
    core::check_frame_count(frames, core::ErrorKind::kInvalidArgument, where);
  }
  out.positions.resize(frames, 3);
  out.velocities.resize(frames, 3);
  const Eigen::Index points = out.control_points.rows();
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> vals(static_cast<std::size_t>(points));
    for (Eigen::Index i = 0; i < points; ++i) vals[static_cast<std::size_t>(i)] = out.control_points(i, axis);
    const QuarticCurve curve(out.control_times_s, std::move(vals));
    out.report.clamps += curve.clamps();
    if (frames > 0) curve.sample(P.fps, frames, out.positions.data() + axis, out.velocities.data() + axis, 3);
  }
}

}  // namespace

HandMotion generate_hand(const HandGenerationJob& job) {
  job.validate();
  const auto& P = job.params;
  const double speed = core::speed_factor(static_cast<core::Speed>(P.speed));
  core::Rng rng(hand_stream_seed(P.seed, job.hand));
  HandMotion out;
  out.fps = P.fps;
  GenerationReport& rep = out.report;

  // Primary axes, once per hand (step 4).
  out.axes_rad.resize(static_cast<std::size_t>(P.primary_axes));
  for (auto& th : out.axes_rad) th = rng.uniform(-core::kPi, core::kPi);

  const std::vector<Candidate> cand = sample_candidates(job, rng, rep);
  const KeptPeaks kept = trim_candidates(cand, job, speed, rep);
  const std::vector<Peak> peaks = sample_peaks(kept, cand, job, out.axes_rad, rng, rep);
  std::vector<double> ct;
  std::vector<core::Vec3> cp;
  place_control_points(peaks, job, speed, ct, cp, rep);
  out.control_times_s = ct;
  retarget_control_points(job, cp, out);
  for (const Peak& q : peaks) {
    out.peak_times_s.push_back(q.t);
    out.peak_probability.push_back(q.prob);
  }
  sample_quartics(job, out);
  return out;
}

}  // namespace midimotion::generate
