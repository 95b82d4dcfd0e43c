#include "midimotion/capture/calibration.h"

#include <Eigen/Geometry>

#include "midimotion/core/error.h"

namespace midimotion::capture {

io::TrackerCalibration calibrate(const core::Vec3& left_shoulder, const core::Vec3& right_shoulder,
                                 const core::Vec3& left_rest, const core::Vec3& right_rest, int left_sensor) {
  if (!left_shoulder.allFinite() || !right_shoulder.allFinite() || !left_rest.allFinite() ||
      !right_rest.allFinite())
    throw core::field_error(core::ErrorKind::kInvalidData, "pose", "calibration positions must be finite");
  if (left_sensor < 0 || left_sensor > 1)
    throw core::field_error(core::ErrorKind::kInvalidData, "left_sensor", "must be 0 or 1");
  core::Vec3 x = left_shoulder - right_shoulder;
  const double width = x.norm();
  if (width < 0.1)
    throw core::field_error(core::ErrorKind::kInvalidData, "shoulders",
                            "the two hands were only " + std::to_string(width) +
                                " m apart: touch the left shoulder with the left hand's sensor and "
                                "the right shoulder with the right one");
  x /= width;
  const core::Vec3 down = 0.5 * ((left_rest - left_shoulder) + (right_rest - right_shoulder));
  core::Vec3 y = -down;
  y -= x * x.dot(y);
  if (y.norm() < 0.05)
    throw core::field_error(core::ErrorKind::kInvalidData, "rest",
                            "the arms did not hang below the shoulders: let both arms hang straight down "
                            "for the rest pose");
  y.normalize();
  const core::Vec3 z = x.cross(y);
  io::TrackerCalibration c;
  c.valid = true;
  c.rotation.row(0) = x.transpose();
  c.rotation.row(1) = y.transpose();
  c.rotation.row(2) = z.transpose();
  c.left_shoulder = left_shoulder;
  c.right_shoulder = right_shoulder;
  c.origin = 0.5 * (left_shoulder + right_shoulder);
  c.left_arm_length = (left_rest - left_shoulder).norm();
  c.right_arm_length = (right_rest - right_shoulder).norm();
  c.left_sensor = left_sensor;
  return c;
}

core::Vec3 to_body(const io::TrackerCalibration& c, const core::Vec3& p) {
  if (!c.valid) return p;
  return c.rotation * (p - c.origin);
}

core::RowMatrix points_to_body(const io::TrackerCalibration& c, const core::RowMatrix& tracker_points) {
  if (tracker_points.cols() != 3) {
    core::Location where;
    where.field = "points";
    throw core::Error(core::ErrorKind::kInvalidArgument, "expected an (N, 3) array", where);
  }
  core::RowMatrix out(tracker_points.rows(), 3);
  for (Eigen::Index i = 0; i < tracker_points.rows(); ++i)
    out.row(i) = to_body(c, tracker_points.row(i).transpose()).transpose();
  return out;
}

}  // namespace midimotion::capture
