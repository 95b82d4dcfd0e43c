// Key reduction for editable F-curves (SPEC 5 step 10).
//
// Given a rotation sampled at every frame (frames x channels) and a
// tolerance in degrees, choose per channel the frames to keep as keys so
// that the curve rebuilt from those keys stays within the tolerance at
// every frame. The reconstruction is LINEAR interpolation between the kept
// keys: the add-on writes reduced keys with interpolation 'LINEAR', which
// Blender evaluates exactly as (1 - f) k_a + f k_b, so the bound holds in
// the Graph Editor [D: Blender's automatic Bezier handles depend on the
// neighbouring keys in ways that would have to be re-implemented to bound
// the error; with 'BEZIER' the error is not guaranteed].
//
// The tolerance is the largest ROTATION error (geodesic angle between the
// sampled and the rebuilt rotation), enforced conservatively per channel:
//  - "QUATERNION" (w, x, y, z): each component within sin(tol/2)/2, which
//    bounds the angle of the normalised rebuilt quaternion by tol;
//  - an Euler order ("XYZ", ...; angles x, y, z in radians): each angle
//    within tol/3, which bounds the rotation error by tol;
//  - "SCALAR": each channel within the tolerance in its own units.
// First and last frames are always kept. The reported errors are measured
// on the rebuilt curves.
#pragma once

#include <string>
#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::generate {

struct KeyReduction {
  std::vector<std::vector<Eigen::Index>> kept;  // per channel, increasing frame indices
  double max_error_deg = 0.0;          // largest rotation error (SCALAR: largest channel error)
  double max_channel_error = 0.0;      // largest per-channel error (radians, quaternion units or units)
  Eigen::Index total_keys = 0;         // sum of kept sizes
};

// Greedy linear simplification of one channel (values[i * stride], i < n):
// from each kept key, the farthest next key such that every frame between
// is within `tolerance` of the straight line. Returns kept indices.
std::vector<Eigen::Index> reduce_linear(const double* values, Eigen::Index n, Eigen::Index stride,
                                        double tolerance);

// mode: "QUATERNION", "XYZ" ... "ZYX", or "SCALAR". Throws InvalidArgument
// naming the field on a wrong shape, mode or tolerance (> 0).
KeyReduction reduce_keys(const core::RowMatrix& values, const std::string& mode, double tolerance_deg);

// The curve rebuilt from kept keys by linear interpolation, every frame.
core::Vector rebuild_linear(const double* values, Eigen::Index n, Eigen::Index stride,
                            const std::vector<Eigen::Index>& kept);

}  // namespace midimotion::generate
