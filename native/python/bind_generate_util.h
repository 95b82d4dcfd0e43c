// Converters of the generate module's bindings (bind_generate.cpp and
// bind_generate_rig.cpp): numpy arrays to and from the core's matrices,
// and the result structs as dicts. Only conversion; no domain code.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bind_util.h"
#include "midimotion/core/types.h"
#include "midimotion/generate/generator.h"
#include "midimotion/generate/ik.h"

namespace midimotion::python {

inline core::Vector vector_of(const Array& a, const char* field) {
  if (a.ndim() != 1) bad(field, "expected a 1-D array");
  core::Vector v(a.shape(0));
  if (a.size()) std::memcpy(v.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return v;
}

inline core::Positions positions_of(const Array& a, const char* field) {
  if (a.ndim() != 2 || a.shape(1) != 3) bad(field, "expected an N x 3 array");
  core::Positions p(a.shape(0), 3);
  if (a.size()) std::memcpy(p.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return p;
}

inline core::Vec3 vec3_of(py::handle h, const char* field, const core::Vec3& fallback) {
  if (h.is_none()) return fallback;
  Array a = py::cast<Array>(h);
  if (a.size() != 3) bad(field, "expected 3 values");
  return core::Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

inline core::Mat4 mat4_of(py::handle h, const char* field, const core::Mat4& fallback) {
  if (h.is_none()) return fallback;
  Array a = py::cast<Array>(h);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) bad(field, "expected a 4 x 4 matrix");
  core::Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.data()[r * 4 + c];
  return m;
}

inline core::Mat3 mat3_of(py::handle h, const char* field, const core::Mat3& fallback) {
  if (h.is_none()) return fallback;
  Array a = py::cast<Array>(h);
  if (a.ndim() != 2 || a.shape(0) < 3 || a.shape(1) < 3 || a.shape(0) > 4 || a.shape(1) > 4)
    bad(field, "expected a 3 x 3 rotation (or a 4 x 4 matrix whose rotation is used)");
  core::Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.data()[r * a.shape(1) + c];
  return m;
}

// frames x 4 x 4 (or frames x 16) -> frames x 16 row-major.
inline core::RowMatrix matrices_of(py::handle h, const char* field) {
  if (h.is_none()) return core::RowMatrix();
  Array a = py::cast<Array>(h);
  const bool ok = (a.ndim() == 3 && a.shape(1) == 4 && a.shape(2) == 4) ||
                  (a.ndim() == 2 && a.shape(1) == 16);
  if (!ok) bad(field, "expected frames x 4 x 4 matrices");
  core::RowMatrix m(a.shape(0), 16);
  if (a.size()) std::memcpy(m.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return m;
}

inline py::array_t<double> to_array(const core::RowMatrix& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

inline py::array_t<double> to_array(const core::Positions& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), py::ssize_t{3}});
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

inline py::array_t<double> to_matrices(const core::RowMatrix& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), py::ssize_t{4}, py::ssize_t{4}});
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

inline py::dict report_dict(const generate::GenerationReport& r) {
  py::dict d;
  d["humps"] = r.humps;
  d["candidates"] = r.candidates;
  d["peaks"] = r.peaks;
  d["trimmed"] = r.trimmed;
  d["clamps"] = r.clamps;
  d["minima_first"] = r.minima_first;
  d["minima_second"] = r.minima_second;
  d["minima_centre"] = r.minima_centre;
  d["axis_changes"] = r.axis_changes;
  d["resampled"] = r.resampled;
  d["unreachable"] = r.unreachable;
  d["t_seg_min_s"] = r.t_seg_min_s;
  return d;
}

inline std::vector<std::pair<double, double>> phrases_of(py::handle h) {
  std::vector<std::pair<double, double>> out;
  if (h.is_none()) return out;
  Array a = py::cast<Array>(h);
  if (a.size() == 0) return out;
  if (a.ndim() != 2 || a.shape(1) != 2) bad("phrases", "expected an N x 2 array of (start_s, end_s)");
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.data()[2 * i], a.data()[2 * i + 1]);
  return out;
}

inline py::dict hand_motion_dict(const generate::HandMotion& m) {
  py::dict d;
  d["positions"] = to_array(m.positions);
  d["velocities"] = to_array(m.velocities);
  d["peak_times_s"] = to_numpy(m.peak_times_s);
  d["peak_probability"] = to_numpy(m.peak_probability);
  d["control_times_s"] = to_numpy(m.control_times_s);
  d["control_points"] = to_array(m.control_points);
  d["axes_rad"] = to_numpy(m.axes_rad);
  d["fps"] = m.fps;
  d["report"] = report_dict(m.report);
  return d;
}

// An arm's IK solution as solve_arm returns it: per bone <bone>_quaternion,
// <bone>_euler (and <bone>_matrix with matrices), the joints, the roll and
// the reach figures.
inline py::dict arm_solution_dict(const generate::ArmSolution& s, bool matrices) {
  py::dict d;
  const char* names[3] = {"upper_arm", "forearm", "hand"};
  for (int b = 0; b < 3; ++b) {
    d[(std::string(names[b]) + "_quaternion").c_str()] = to_array(s.quaternion[b]);
    d[(std::string(names[b]) + "_euler").c_str()] = to_array(s.euler[b]);
    if (matrices) d[(std::string(names[b]) + "_matrix").c_str()] = to_matrices(s.pose[b]);
  }
  d["shoulder"] = to_array(s.shoulder);
  d["elbow"] = to_array(s.elbow);
  d["wrist"] = to_array(s.wrist);
  d["roll"] = py::array_t<double>(s.roll.size(), s.roll.data());
  d["unreachable"] = s.unreachable;
  d["unreachable_fraction"] = s.unreachable_fraction;
  d["max_target_distance"] = s.max_target_distance;
  d["max_reach_ratio"] = s.max_reach_ratio;
  d["upper_length"] = s.upper_length;
  d["lower_length"] = s.lower_length;
  return d;
}

}  // namespace midimotion::python
