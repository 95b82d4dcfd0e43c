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

// ---- Sparse Bezier keys from the generator's structure -------------------
//
// The generator knows where its motion turns: the control points (peaks,
// minima, the lead in and out) of each hand. Keys go there, on every
// channel of that hand's bones, and "where needed" between them: a channel
// is rebuilt by cubic Bezier segments between its keys, and while some frame
// of a segment is farther from the dense solution than the channel's
// tolerance (the same per-channel bounds as reduce_keys, so the ROTATION
// error stays within tolerance_deg), a key is added at that segment's worst
// frame [D].
//
// Handles [D]: each segment's two end slopes are fitted to the dense frames
// it spans (least squares, with the keys' values fixed), so a key's left
// and right handles may have different slopes (a corner within the
// tolerance; Blender calls such handles "broken"). Each handle lies a third
// of the way to the neighbouring key (frames). With handles at thirds a
// Bezier segment's frame is linear in its parameter, so Blender's
// evaluation (solve x(t) = frame, then y(t)) is exactly the cubic Hermite
// segment between the keys with those slopes, which is what is measured
// here: the bound holds for the F-curves in the Graph Editor (written with
// 'FREE' handles, which Blender does not recompute). Fitted slopes need
// about 40% fewer keys than the dense curve's own slopes at the same
// tolerance.
struct BezierCurve {
  std::vector<Eigen::Index> frames;  // key frame indices, increasing, first and last included
  std::vector<double> values;        // value at each key (channel units)
  std::vector<double> slope_in;      // dvalue/dframe arriving at each key (the left handle)
  std::vector<double> slope_out;     // dvalue/dframe leaving each key (the right handle)
};

struct SparseKeys {
  std::vector<BezierCurve> curves;  // per channel
  double max_error_deg = 0.0;       // largest rotation error of the rebuilt curves (SCALAR: channel units)
  double max_channel_error = 0.0;   // largest per-channel error
  Eigen::Index total_keys = 0;
  Eigen::Index structural_keys = 0; // keys on structure frames (first and last included), summed over channels
  core::RowMatrix rebuilt;          // frames x channels: the curves evaluated at every frame
};

// The generator's control times (seconds) as key frames of an n-frame
// curve at `fps`: rounded, clipped to [0, n), with 0 and n - 1, increasing
// and unique. Throws InvalidArgument naming the field on fps <= 0.
std::vector<Eigen::Index> structure_frames(const std::vector<double>& times_s, double fps, Eigen::Index n);

// Fits every channel of `values` (frames x channels, mode as reduce_keys)
// with keys at `structure` (frame indices, e.g. structure_frames) and
// where needed. Throws InvalidArgument naming the field.
SparseKeys fit_sparse_keys(const core::RowMatrix& values, const std::string& mode, double tolerance_deg,
                           const std::vector<Eigen::Index>& structure);

// A fitted curve evaluated at every frame 0..n-1 (the Hermite segments).
core::Vector evaluate_bezier(const BezierCurve& curve, Eigen::Index n);

// Largest displacement of the wrist (the hand's head) when the upper arm's
// rotation is off by at most upper_deg and the forearm's by forearm_deg
// (lengths: shoulder to elbow, elbow to wrist, any unit; the result in that
// unit): a rotation by theta moves a point at distance r by at most
// theta r, and the upper arm's error swings the whole arm, so
// theta_u (L1 + L2) + theta_f L2. Throws InvalidArgument on negative input.
double wrist_error_bound(double upper_deg, double forearm_deg, double upper_length, double forearm_length);

// Blender keyframe coordinates of a curve, keys at `first_frame` + index:
// rows (frame, value) of the keys, their left and right handles.
struct BezierHandles {
  core::RowMatrix co, left, right;  // keys x 2 each
};
BezierHandles bezier_handles(const BezierCurve& curve, double first_frame);

}  // namespace midimotion::generate
