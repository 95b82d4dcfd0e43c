// What the generate module's bindings (bind_generate.cpp and
// bind_generate_rig.cpp) share: the result structs as dicts. The array
// converters are bind_util.h's. Only conversion; no domain code.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bind_util.h"
#include "midimotion/core/types.h"
#include "midimotion/generate/generator.h"
#include "midimotion/generate/ik.h"

namespace midimotion::python {

using namespace convert;  // the shared converters (bind_util.h)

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
