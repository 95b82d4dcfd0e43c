#include "midimotion/generate/model_generation.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"
#include "midimotion/learn/training_input.h"

namespace midimotion::generate {

HandPlan hand_plan(const learn::Model& model, int hand, const RigPlacement& rig) {
  const learn::HandModel& hm = model.hand(hand);
  const double rig_arm = rig.arm_length[hand];
  const double arm = hm.arm_length > 0.0 ? hm.arm_length : (rig_arm > 0 ? rig_arm : 1.0);
  const double k = rig_arm > 0.0 ? rig_arm / arm : 1.0;
  HandPlan plan;
  plan.moves = hm.trained && hm.v_max > 0.0 && hm.a_max > 0.0;
  plan.rest = k * hm.centre;
  plan.limits.v_max = hm.v_max;
  plan.limits.a_max = hm.a_max;
  plan.limits.arm_length = arm;
  plan.limits.centre = hm.centre;
  plan.limits.depth_mean_rad = hm.depth_mean_rad;
  plan.limits.depth_sd_rad = hm.depth_sd_rad;
  plan.retarget.rig_arm_length = rig_arm;
  plan.retarget.rig_shoulder = rig.shoulder[hand];
  plan.retarget.performer_shoulder = rig.shoulder[hand] / k;
  return plan;
}

bool generates_like_fidelity(int preset) { return preset == 1 || preset == 2; }

core::GenerateParams params_for_preset(const core::GenerateParams& params, int preset) {
  const bool fidelity = generates_like_fidelity(preset);
  core::GenerateParams p = params;
  if (p.peak_sampling < 0) p.peak_sampling = fidelity ? 1 : 0;
  if (p.amplitude_sampling < 0) p.amplitude_sampling = fidelity ? 1 : 0;
  if (p.peak_power == 0.0) p.peak_power = fidelity ? 2.0 : 1.0;
  if (p.peak_threshold < 0.0) p.peak_threshold = fidelity ? kFidelityPeakThreshold : 0.0;
  if (p.depth < 0) p.depth = fidelity ? 1 : 0;
  if (p.swing < 0) p.swing = fidelity ? 1 : 0;
  if (p.trim_profile < 0) p.trim_profile = fidelity ? 1 : 0;
  return p;
}

learn::Prediction predicted_curves(const learn::Model& model, int hand, const music::Features& features) {
  learn::Prediction p = model.predict(hand, features.spatial, features.temporal);
  if (model.learn.peak_rows != 1) return p;
  const Eigen::Index n = features.frames();
  const double fps = features.fps;
  const Eigen::Index half = target_peak_half_width(model.motion.peak_dt_s, fps);
  // The peak model's output at each onset frame (with learn.peak_context 1,
  // its second stage, which needs all of them at once).
  const std::vector<Eigen::Index> frames = learn::onset_frames(features.onset_groups_s, fps, n);
  core::Vector at_frame = core::Vector::Zero(n);
  if (model.learn.peak_model == 1) {
    const core::Vector out = model.onset_peaks(hand, features.temporal, frames, fps);
    for (std::size_t k = 0; k < frames.size(); ++k) at_frame(frames[k]) = out(static_cast<Eigen::Index>(k));
  } else {
    for (const Eigen::Index i : frames) at_frame(i) = p.peak(i);
  }
  core::Vector peak = core::Vector::Zero(n);
  for (const double on : features.onset_groups_s) {
    const std::vector<Eigen::Index> at = learn::onset_frames({on}, fps, n);
    if (at.empty()) continue;
    const Eigen::Index own = at.front();
    const double pg = at_frame(own);
    const Eigen::Index lo = std::max<Eigen::Index>(0, own - half), hi = std::min(n - 1, own + half);
    for (Eigen::Index i = lo; i <= hi; ++i) peak(i) = std::max(peak(i), pg);
  }
  p.peak = peak;
  return p;
}

Eigen::Index generated_frames(const core::NoteArrays& notes, double fps, Eigen::Index frames) {
  if (frames < -1) core::throw_invalid_argument("frames", "must be -1 (cover the notes) or >= 0");
  const Eigen::Index n = frames == -1 ? music::covered_frames(notes, fps) : frames;
  core::Location where;
  where.field = "frames";
  core::check_generated_frames(n, fps, core::ErrorKind::kInvalidArgument, where);
  return n;
}

MotionResult generate_motion(const learn::Model& model, const music::Features& features,
                             const core::GenerateParams& params, const RigPlacement& rig,
                             Eigen::Index frames) {
  params.validate();
  if (features.frames() < 1) {
    core::Location where;
    where.field = "features";
    throw core::Error(core::ErrorKind::kInvalidArgument, "the features have no frames", where);
  }
  if (frames < 0)
    frames = core::saturating_round(static_cast<double>(features.frames()) * params.fps / features.fps, 0,
                                    core::kMaxFrames + 1);
  {
    core::Location where;
    where.field = "frames";
    core::check_generated_frames(frames, params.fps, core::ErrorKind::kInvalidArgument, where);
  }
  MotionResult out;
  for (int h = 0; h < 2; ++h) {
    HandMotion& motion = out.hands[h];
    const HandPlan plan = hand_plan(model, h, rig);
    if (!plan.moves) {
      motion.fps = params.fps;
      motion.positions = core::Positions(frames, 3);
      motion.positions.rowwise() = plan.rest.transpose();
      motion.velocities = core::Positions::Zero(frames, 3);
      continue;
    }
    out.trained[h] = true;
    const learn::Prediction p = predicted_curves(model, h, features);
    HandGenerationJob job;
    job.hand = h;
    job.curves.fps = features.fps;
    job.curves.peak = p.peak;
    job.curves.mu_m = p.mu_m;
    job.curves.sigma_m = p.sigma_m;
    job.curves.mu_v = p.mu_v;
    job.curves.sigma_v = p.sigma_v;
    job.limits = plan.limits;
    job.retarget = plan.retarget;
    job.phrases = features.phrases;
    job.params = params_for_preset(params, model.learn.preset);
    job.peak_dt_s = model.motion.peak_dt_s;
    job.frames = frames;
    motion = generate_hand(job);
  }
  out.take.fps = params.fps;
  out.take.start_s = 0.0;
  out.take.left = out.hands[0].positions;
  out.take.right = out.hands[1].positions;
  for (int h = 0; h < 2; ++h) {
    const double arm = model.hand(h).arm_length;
    const double len = rig.arm_length[h] > 0.0 ? rig.arm_length[h] : arm;
    (h == 0 ? out.take.left_arm_length : out.take.right_arm_length) = len;
  }
  out.take.source = std::string("generated: speed ") +
                    core::speed_name(static_cast<core::Speed>(params.speed)) + ", seed " +
                    std::to_string(params.seed);
  return out;
}

}  // namespace midimotion::generate
