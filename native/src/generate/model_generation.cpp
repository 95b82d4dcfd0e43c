#include "midimotion/generate/model_generation.h"

#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"

namespace midimotion::generate {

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
    core::check_frame_count(frames, core::ErrorKind::kInvalidArgument, where);
  }
  MotionResult out;
  for (int h = 0; h < 2; ++h) {
    const learn::HandModel& hm = model.hand(h);
    HandMotion& motion = out.hands[h];
    const double arm = hm.arm_length > 0.0 ? hm.arm_length : (rig.arm_length[h] > 0 ? rig.arm_length[h] : 1.0);
    const double k = rig.arm_length[h] > 0.0 ? rig.arm_length[h] / arm : 1.0;
    if (!hm.trained || !(hm.v_max > 0.0) || !(hm.a_max > 0.0)) {
      motion.fps = params.fps;
      motion.positions = core::Positions(frames, 3);
      motion.positions.rowwise() = (k * hm.centre).transpose();
      motion.velocities = core::Positions::Zero(frames, 3);
      continue;
    }
    out.trained[h] = true;
    const learn::Prediction p = model.predict(h, features.spatial, features.temporal);
    HandGenerationJob job;
    job.hand = h;
    job.curves.fps = features.fps;
    job.curves.peak = p.peak;
    job.curves.mu_m = p.mu_m;
    job.curves.sigma_m = p.sigma_m;
    job.curves.mu_v = p.mu_v;
    job.curves.sigma_v = p.sigma_v;
    job.limits.v_max = hm.v_max;
    job.limits.a_max = hm.a_max;
    job.limits.arm_length = arm;
    job.limits.centre = hm.centre;
    job.limits.depth_mean_rad = hm.depth_mean_rad;
    job.limits.depth_sd_rad = hm.depth_sd_rad;
    job.retarget.rig_arm_length = rig.arm_length[h];
    job.retarget.rig_shoulder = rig.shoulder[h];
    job.retarget.performer_shoulder = rig.shoulder[h] / k;
    job.phrases = features.phrases;
    job.params = params;
    if (job.params.peak_sampling < 0) job.params.peak_sampling = model.learn.preset == 1 ? 1 : 0;
    if (job.params.amplitude_sampling < 0) job.params.amplitude_sampling = model.learn.preset == 1 ? 1 : 0;
    if (job.params.peak_power == 0.0) job.params.peak_power = model.learn.preset == 1 ? 2.0 : 1.0;
    if (job.params.depth < 0) job.params.depth = model.learn.preset == 1 ? 1 : 0;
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
