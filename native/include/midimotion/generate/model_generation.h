// Generation of both hands from a trained model and a piece's music
// features: the thin wrapper that runs the model per hand (predicted_curves) and
// hands the predicted curves, the performer's limits and the phrases to
// generate_hand (generator.h).
#pragma once

#include <array>

#include "midimotion/core/params.h"
#include "midimotion/core/types.h"
#include "midimotion/generate/generator.h"
#include "midimotion/learn/model.h"
#include "midimotion/music/features.h"

namespace midimotion::generate {

// Where the motion goes (SPEC 5 step 8), per hand (0 left, 1 right).
struct RigPlacement {
  // Target shoulder-to-wrist lengths, m; 0 = the performer's (no scaling).
  std::array<double, 2> arm_length = {0.0, 0.0};
  // The rig's shoulders in its body frame, m. The model does not record the
  // performer's shoulders, so they are taken as the rig's scaled by
  // performer/rig arm length (same proportions) [D]: the positions are then
  // scaled about the body origin (the shoulders' midpoint).
  std::array<core::Vec3, 2> shoulder = {core::Vec3::Zero(), core::Vec3::Zero()};
};

struct MotionResult {
  core::Take take;                // both hands, body frame, retargeted, at params.fps
  std::array<HandMotion, 2> hands;  // details per hand (positions duplicated in take)
  std::array<bool, 2> trained = {false, false};  // false: that hand rests at its centre
};

// How hand h (0 left, 1 right) of `model` is set up for `rig`: its limits
// and retargeting, or, for a hand that rests (see generate_motion), only
// its retargeted centre.
struct HandPlan {
  bool moves = false;     // trained, with v_max and a_max > 0
  HandLimits limits;      // from the model (arm length: the model's, else the rig's, else 1 m)
  Retarget retarget;      // to the rig's arm length and shoulders
  core::Vec3 rest = core::Vec3::Zero();  // the centre scaled to the rig (body frame, m)
};
HandPlan hand_plan(const learn::Model& model, int hand, const RigPlacement& rig);

// Whether a model trained with `preset` (LearnParams::preset) generates as
// the fidelity preset: 1 (fidelity) and 2 (causal, for live mode: the
// fidelity method on causal features) [D].
bool generates_like_fidelity(int preset);
// `params` with every field that says "as the model's preset" (peak_sampling,
// amplitude_sampling, depth, swing, trim_profile and peak_threshold -1,
// peak_power 0) set for `preset`.
core::GenerateParams params_for_preset(const core::GenerateParams& params, int preset);

// The fidelity preset's GenerateParams::peak_threshold [D, issue 10]. On
// music the model has not seen, the peak trees' outputs are drawn towards
// the performer's base rate: groups where the performer peaks get well
// under 1, so drawing each by its probability (even sharpened by
// peak_power) left out many of them (0.75 of the performer's peak count)
// and put peaks where the performer has none. On the fidelity benchmark a
// threshold anywhere from 0.2 to 0.45 did better than none, 0.3 best
// (bench/fidelity/README.md). A causal model
// (preset 2) generates offline as fidelity does, this included, though its
// per-frame network gains nothing from it there (peak F1 0.17 -> 0.14,
// reach 0.18 either way); Live Dance does not use it.
inline constexpr double kFidelityPeakThreshold = 0.3;

// What `model` predicts for hand h (0 left, 1 right) on the features' frames:
// learn::Model::predict, except that a model trained with LearnParams::
// peak_rows 1 predicts peak(t) at the onset groups only [D, issue 10]: the
// peak model's output p_g at group g's frame (learn::onset_frames of
// Features::onset_groups_s) holds on that frame and on the
// target_peak_half_width(MotionParams::peak_dt_s, fps) frames on each side
// of it (generator.h; none with a dt under one frame), as a target peak(t)
// holds around a performer's peak on a frame, so that each group carries one
// target peak's mass whatever the onset's place between two frames (held
// over the frames within +-dt of the onset time instead, an onset between
// two frames got 12 frames at 0.1 s and 60 fps, one on a frame 13); where
// groups overlap the larger p_g, elsewhere 0. The hand must be trained.
learn::Prediction predicted_curves(const learn::Model& model, int hand, const music::Features& features);

// The frames of motion a generation at `fps` makes for `notes`: `frames`, or
// for -1 music::covered_frames, checked against core::kMaxGeneratedFrames
// (that message first, whatever the count). Call it before extracting the
// features, which hold about 0.7 KB a frame themselves.
Eigen::Index generated_frames(const core::NoteArrays& notes, double fps, Eigen::Index frames);

// frames = -1 covers the features; at most core::kMaxGeneratedFrames. The
// model's hands that were not trained rest at their motion centre (reported
// through `trained`), and so do hands whose examples never moved (v_max or
// a_max 0: a performer who stood still through every example gives no
// limits to move within) [D].
MotionResult generate_motion(const learn::Model& model, const music::Features& features,
                             const core::GenerateParams& params, const RigPlacement& rig = {},
                             Eigen::Index frames = -1);

}  // namespace midimotion::generate
