#include "midimotion/generate/live.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "midimotion/core/error.h"
#include "midimotion/core/math.h"

// LiveHand (generate/live.h): one hand's causal generator. LiveDance and
// causal_run are in live.cpp.
namespace midimotion::generate {

void LiveHandSetup::validate() const {
  params.validate();
  if (hand != 0 && hand != 1) core::throw_invalid_argument("hand", "must be 0 (left) or 1 (right)");
  validate_limits(limits);
  if (!(limits.depth_sd_rad >= 0.0) || !std::isfinite(limits.depth_sd_rad) || !std::isfinite(limits.depth_mean_rad))
    core::throw_invalid_argument("limits.depth_sd_rad", "the depth's mean must be finite and its sd >= 0");
  validate_retarget(retarget);
  if (!(peak_dt_s > 0.0) || !std::isfinite(peak_dt_s)) core::throw_invalid_argument("peak_dt_s", "must be > 0");
}

namespace {

const LiveHandSetup& validated(const LiveHandSetup& setup) {
  setup.validate();
  return setup;
}

void check_prediction(const FramePrediction& p) {
  const std::pair<const char*, double> all[] = {{"prediction.peak", p.peak},
                                                {"prediction.mu_m", p.mu_m},
                                                {"prediction.sigma_m", p.sigma_m},
                                                {"prediction.mu_v", p.mu_v},
                                                {"prediction.sigma_v", p.sigma_v}};
  for (const auto& [name, v] : all)
    if (!std::isfinite(v)) core::throw_invalid_argument(name, "the networks' outputs must be finite");
}

}  // namespace

LiveHand::LiveHand(const LiveHandSetup& setup)
    : setup_(validated(setup)),
      rng_(hand_stream_seed(setup.params.seed, setup.hand)),
      depth_rng_(depth_stream_seed(setup.params.seed, setup.hand)) {
  const core::GenerateParams& P = setup_.params;
  fps_ = P.fps;
  speed_ = core::speed_factor(static_cast<core::Speed>(P.speed));
  per_peak_ = target_peak_mass(setup_.peak_dt_s, fps_);
  axes_.resize(static_cast<std::size_t>(P.primary_axes));
  for (auto& th : axes_) th = rng_.uniform(-core::kPi, core::kPi);
  draw_threshold(true);
  append_point(0.0, core::Vec3::Zero());
}

void LiveHand::draw_threshold(bool first) {
  threshold_ = per_peak_ * (0.5 + rng_.uniform()) * (first ? 0.5 : 1.0);
}

void LiveHand::append_point(double t, const core::Vec3& offset) {
  const core::Vec3 p = retarget_point(setup_.retarget, setup_.limits, setup_.limits.centre + offset);
  for (int k = 0; k < 3; ++k) chain_[static_cast<std::size_t>(k)].append(t, p[k]);
  last_offset_ = offset;
}

void LiveHand::step(const FramePrediction& prediction, int phrase) {
  check_prediction(prediction);
  const double t = static_cast<double>(frames_) / fps_;
  const double power = setup_.params.peak_power > 1.0 ? setup_.params.peak_power : 1.0;
  accumulated_ += std::pow(std::clamp(prediction.peak, 0.0, 1.0), power);
  while (accumulated_ >= threshold_) {
    accumulated_ -= threshold_;
    draw_threshold(false);
    ++report_.candidates;
    if (t < pending_s_) {
      ++report_.trimmed;
    } else {
      fire(t, prediction, phrase);
    }
  }
  ++frames_;
}

void LiveHand::choose_axis(double t_start, int phrase) {
  const core::GenerateParams& P = setup_.params;
  const long e = P.hold_axis_per_phrase && phrase >= 0 ? phrase : axis_interval(t_start, P.axis_hold_s);
  if (has_axis_ && e == epoch_) return;
  has_axis_ = true;
  epoch_ = e;
  axis_ = draw_held_axis(axes_, P.axis_sigma_max_deg, rng_);
  ++report_.axis_changes;
}

// [D] 3-6: a peak and the minimum after it, from frame t's outputs.
void LiveHand::fire(double t, const FramePrediction& p, int phrase) {
  const core::GenerateParams& P = setup_.params;
  const double t_last = chain_[0].times().back();
  const double t_start = std::max(t, t_last);
  choose_axis(t_start, phrase);
  const double theta = swung(rng_.normal(axis_.theta, axis_.sigma), report_.peaks, P.swing);
  const double phi = P.depth == 1 ? peak_elevation(setup_.limits, depth_rng_) : 0.0;
  double m, sv;
  if (P.amplitude_sampling == 1) {
    m = std::max(0.0, p.mu_m);
    sv = std::sqrt(std::max(0.0, p.mu_v));
  } else {
    m = positive_normal(p.mu_m, p.sigma_m, rng_, &report_.resampled);
    sv = std::sqrt(positive_normal(p.mu_v, p.sigma_v, rng_, &report_.resampled));
  }
  const core::Vec3 peak = peak_offset(m + sv, theta, phi);
  // With swing the next peak lies on the other end: the hand passes through the
  // centre (at this peak's depth; the next one's is not known yet).
  const double dip = P.swing == 1 ? 0.0 : std::max(0.0, m - sv);
  const core::Vec3 minimum = P.swing == 1 ? swing_minimum(peak, peak) : peak_offset(dip, theta, phi);
  const double rise = std::max({2.0 * std::sqrt(std::max(p.mu_v, 0.0)), (peak - last_offset_).norm(),
                                (minimum - peak).norm()});
  const double t_seg =
      std::max(min_segment_duration(rise, setup_.limits.v_max, setup_.limits.a_max, speed_), 1.0 / fps_);
  report_.t_seg_min_s = report_.peaks == 0 ? t_seg : std::min(report_.t_seg_min_s, t_seg);
  if (t > t_last) append_point(t, last_offset_);  // the hold until now
  const double t_peak = t_start + t_seg;
  append_point(t_peak, peak);
  append_point(t_peak + t_seg, minimum);
  ++(dip > 0.0 ? report_.minima_first : report_.minima_centre);
  pending_s_ = t_peak;
  peak_times_.push_back(t_peak);
  ++report_.peaks;
}

core::Vec3 LiveHand::position(double t_s) const {
  return {chain_[0].value(t_s), chain_[1].value(t_s), chain_[2].value(t_s)};
}

core::Vec3 LiveHand::velocity(double t_s) const {
  return {chain_[0].velocity(t_s), chain_[1].velocity(t_s), chain_[2].velocity(t_s)};
}

core::Positions LiveHand::control_points() const {
  const std::size_t n = chain_[0].values().size();
  core::Positions out(static_cast<Eigen::Index>(n), 3);
  for (int k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < n; ++i) out(static_cast<Eigen::Index>(i), k) = chain_[static_cast<std::size_t>(k)].values()[i];
  return out;
}

GenerationReport LiveHand::report() const {
  GenerationReport r = report_;
  r.clamps = chain_[0].clamps() + chain_[1].clamps() + chain_[2].clamps();
  return r;
}

}  // namespace midimotion::generate
