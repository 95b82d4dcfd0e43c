// Calibration of the performer's body frame before a take (SPEC 1.2, 6).
//
// Two poses, each averaged over a moment of stillness, in the tracker frame:
//   1. shoulders: each hand (sensor) touches its own shoulder;
//   2. rest: the arms hang straight down by the sides.
// The body frame's origin is the shoulders' midpoint; x points from the right
// shoulder to the left one (the performer's left); y is "up", the opposite of
// the mean hanging direction of the arms made orthogonal to x; z = x cross y
// (forward). Each arm length is the shoulder-to-hand distance at rest (the
// sensor is held in the hand, so this is shoulder to hand rather than to the
// wrist joint: a few centimetres longer).
#pragma once

#include "midimotion/core/types.h"
#include "midimotion/io/raw_recording.h"

namespace midimotion::capture {

// Throws InvalidData naming the pose when the points cannot define a frame
// (shoulders closer than 10 cm, arms not hanging away from the shoulder line).
io::TrackerCalibration calibrate(const core::Vec3& left_shoulder, const core::Vec3& right_shoulder,
                                 const core::Vec3& left_rest, const core::Vec3& right_rest,
                                 int left_sensor = 0);

// Tracker frame -> body frame (identity when the calibration is not valid).
core::Vec3 to_body(const io::TrackerCalibration& c, const core::Vec3& tracker_point);

// to_body of every row of an N x 3 matrix of tracker points; throws
// Error(kInvalidArgument), field "points", for another column count.
core::RowMatrix points_to_body(const io::TrackerCalibration& c, const core::RowMatrix& tracker_points);

}  // namespace midimotion::capture
