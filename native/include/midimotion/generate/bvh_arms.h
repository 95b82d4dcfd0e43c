// The solved arms as a BVH clip on a small skeleton of their own, for the
// command line's `generate --bvh` and `_core.generate.write_bvh`.
//
// The skeleton lives in the body frame (SPEC 1.2; BVH is Y up and the body
// frame's x left, y up, z forward is used as is), metres: Chest at the
// shoulders' midpoint, then per side UpperArm, Forearm, Hand and a Tip end
// site. Segments from the arm length a (shoulder to wrist at full
// extension) [D]: shoulders 0.3 a either side of the chest, upper arm
// 0.52 a, forearm 0.48 a, hand 0.18 a, all along the body x axis (a T-pose).
// Rotations are written Zrotation Xrotation Yrotation in degrees; the joints
// have identity rest frames, as BVH's do.
#pragma once

#include <array>

#include "midimotion/core/types.h"
#include "midimotion/generate/ik.h"
#include "midimotion/generate/rig_generation.h"
#include "midimotion/io/skeleton.h"

namespace midimotion::generate {

// A bone's rest matrix in Blender's convention (local Y from head to tail,
// local X = Y x world Z): translation = head. Head and tail must differ and
// the bone must not point along Z.
core::Mat4 rest_bone(const core::Vec3& head, const core::Vec3& tail);

// The skeleton above as a rig to generate onto; arm_length per side (left,
// right) in metres, <= 0 meaning 0.6 m.
RigAtRest bvh_arms_rig(const std::array<double, 2>& arm_length);

// The clip of `rig` (made by bvh_arms_rig) posed by both arms' solutions
// (with pose matrices), `fps` frames a second.
io::Clip bvh_arms_clip(const RigAtRest& rig, const std::array<const ArmSolution*, 2>& arms, double fps);

// A take's hands solved on the skeleton of its own arm lengths and made a
// clip; `unreachable` receives the targets clamped to reach.
io::Clip take_arms_clip(const core::Take& take, double wrist_exaggeration, double reach_margin,
                        int* unreachable);

}  // namespace midimotion::generate
