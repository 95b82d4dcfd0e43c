// Postures as per-bone rotations, the distance between two postures, and the
// blend of several postures (SPEC 6, low-dimensional posture control).
//
// A posture is one frame of a rig: the local rotation of each chosen bone as
// a unit quaternion (w, x, y, z), in the bone's own rest frame (Blender's
// pose-bone rotation_quaternion). A set of N postures of B bones is an
// N x 4B row-major matrix: row = frame, columns 4b..4b+3 = bone b.
//
// [D] Sign. q and -q are the same rotation. prepare_postures() normalises
//     every quaternion and makes the signs consistent: within one sequence
//     (one Action) each frame's quaternion takes the sign nearer the previous
//     frame's, the first frame of a sequence has w >= 0. The distance below
//     does not depend on the sign at all; the blend aligns signs itself.
// [D] Distance. d(a, b) = sum_b weight_b * angle(a_b, b_b), where angle is
//     the rotation angle of a_b^-1 b_b in radians, in [0, pi], computed as
//     4 atan2(|a_b - s b_b|, |a_b + s b_b|) with s = sign(a_b . b_b) (exact
//     near 0, unlike 2 acos(|a . b|)). Weights are >= 0 (1 by default); the
//     sum of metrics is a metric, so Isomap's geodesics are well defined.
// [D] Blend. The blended posture is, per bone, the normalised weighted sum
//     of the neighbours' quaternions, each first flipped into the hemisphere
//     of the heaviest neighbour's. The thesis blended joint angles linearly;
//     that depends on the rotation order of the angles, breaks where an angle
//     wraps at +-180 degrees, and the blend of two postures leaves the arc
//     between them. The quaternion blend is the chordal mean of the
//     rotations: it does not depend on any angle convention, never wraps,
//     and between two postures it moves along the shortest arc (it is nlerp),
//     reaching each end exactly when the other's weight is 0.
#pragma once

#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::posemap {

// Normalises each bone's quaternion of `quats` (N x 4B) in place and makes the
// signs consistent (see [D] Sign). `sequence_starts` lists the first row of
// each sequence, ascending, starting with 0 (empty = one sequence). Throws
// core::Error(kInvalidData) naming frame and bone for a quaternion that is
// zero or not finite, kInvalidArgument for a width not a multiple of 4 or
// bad sequence starts.
void prepare_postures(core::RowMatrix& quats, const std::vector<long>& sequence_starts = {});

// d(a, b) of [D] Distance for two postures of `bones` bones (4 * bones
// doubles each); `weights` has `bones` entries, or is null for all 1.
double posture_distance(const double* a, const double* b, int bones, const double* weights);
// The same for two postures given as 4B values each (any matrix shape);
// `weights` empty for all 1, else one per bone. Throws
// core::Error(kInvalidArgument): field "postures" when a and b differ in
// size or are not whole quaternions, "weights" for a wrong count.
double posture_distance(const core::RowMatrix& a, const core::RowMatrix& b, const std::vector<double>& weights);

// The blend of [D] Blend. `rows` are rows of `quats` (N x 4B), `weights` the
// same count, >= 0 and not all 0 (they need not sum to 1). `out` gets 4B
// values. With a single nonzero weight, out is exactly that row.
void blend_postures(const core::RowMatrix& quats, const std::vector<long>& rows,
                    const std::vector<double>& weights, double* out);

}  // namespace midimotion::posemap
