// Python bindings of causal generation (generate/live.h; submodule
// midimotion._core.generate): LiveDance, a rig dancing to notes as they are
// played, and causal_run, the same over a file's notes. Only conversion;
// computing frames releases the GIL (one LiveDance is not for two threads).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_capture_util.h"
#include "bind_generate_util.h"
#include "bind_util.h"
#include "midimotion/generate/live.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using generate::LiveDance;
using generate::LiveResult;

core::Meter meter_or_none(const py::object& meter) {
  return meter.is_none() ? core::Meter{} : meter.cast<core::Meter>();
}

const generate::RigAtRest* rig_or_none(const py::object& rig) {
  return rig.is_none() ? nullptr : rig.cast<const generate::RigAtRest*>();
}

py::array_t<double> vec3_array(const core::Vec3& v) {
  py::array_t<double> out(3);
  std::copy(v.data(), v.data() + 3, out.mutable_data());
  return out;
}

py::dict result_dict(const LiveResult& r) {
  py::dict d, bones, modes, report;
  d["left"] = to_array(r.positions[0]);
  d["right"] = to_array(r.positions[1]);
  py::list peaks;
  peaks.append(py::cast(r.peak_times_s[0]));
  peaks.append(py::cast(r.peak_times_s[1]));
  d["peak_times_s"] = peaks;
  for (int k = 0; k < 6 && r.rigged; ++k) {
    const char* role = generate::rig_role_name(k + 1);
    bones[role] = to_array(r.bones[k]);
    modes[role] = r.modes[k];
  }
  d["bones"] = bones;
  d["modes"] = modes;
  report["left"] = report_dict(r.reports[0]);
  report["right"] = report_dict(r.reports[1]);
  report["late"] = r.late;
  d["report"] = report;
  return d;
}

py::dict current_dict(const LiveDance& live) {
  const Eigen::Index f = live.frames() - 1;
  if (f < 0) bad("frame", "no frame has been computed yet (advance first)");
  py::dict d, bones;
  d["frame"] = f;
  d["time_s"] = live.time_s();
  d["left"] = vec3_array(live.position(0, f));
  d["right"] = vec3_array(live.position(1, f));
  for (int role = 1; role < generate::kRigRoles && live.rigged(); ++role)
    bones[generate::rig_role_name(role)] = to_numpy(live.bone(role, f));
  d["bones"] = bones;
  return d;
}

void bind_live_dance(py::module_& m) {
  py::class_<LiveDance>(m, "LiveDance",
                        "A rig dancing to notes as they are played (generate/live.h): note events in, frames out, "
                        "each computed from the music heard up to its time.")
      .def(py::init([](const learn::Model& model, py::object params, int program, py::object meter, py::object rig) {
             const auto p = params_or<core::GenerateParams>(params, "GenerateParams");
             const core::Meter grid = meter_or_none(meter);
             const generate::RigAtRest* r = rig_or_none(rig);
             py::gil_scoped_release release;
             return std::make_unique<LiveDance>(model, p, program, grid, r);
           }),
           py::arg("model"), py::arg("params") = py::none(), py::arg("program") = 0, py::arg("meter") = py::none(),
           py::arg("rig") = py::none(),
           "model: learn.Model (copied); params: GenerateParams (None: the defaults; the model's preset resolves "
           "the fields 'as the model'); program: the track's GM program, 0-based; meter: core.Meter or None; rig: "
           "RigAtRest or None (positions only).")
      .def("note_on", &LiveDance::note_on, py::arg("t_s"), py::arg("pitch"), py::arg("velocity"),
           "A note begins at music time t_s (pitch 0..127, velocity 1..127). True when it was late (moved "
           "just after the last computed frame).")
      .def("note_off", &LiveDance::note_off, py::arg("t_s"), py::arg("pitch"), "A note ends; True when late.")
      .def("feed",
           [](LiveDance& live, const py::object& messages) { return live.feed(midi_messages_of(messages)); },
           py::arg("messages"),
           "MIDI messages with timeline times, seconds: a messages dict (time_s, status, data1, data2) as "
           "MidiRecorder.messages(timeline=True) gives, or a list of (time_s, status, data1, data2). Note-ons "
           "and note-offs (a note-on of velocity 0 is an off); others are ignored. Returns the late events.")
      .def("advance",
           [](LiveDance& live, double t_s) {
             py::gil_scoped_release release;
             return live.advance(t_s);
           },
           py::arg("t_s"), "Computes every frame with time <= t_s; returns how many it computed.")
      .def_property_readonly("frames", &LiveDance::frames, "Frames computed so far.")
      .def_property_readonly("fps", &LiveDance::fps)
      .def_property_readonly("time_s", &LiveDance::time_s, "The last computed frame's time; -1 / fps before any.")
      .def("current", &current_dict,
           "The last computed frame: {'frame', 'time_s', 'left', 'right' ((3,) body frame, m), 'bones': {role: "
           "rotation in the bone's mode}} (bones empty without a rig). MidiMotionError before any frame.")
      .def(
          "result", [](const LiveDance& live) { return result_dict(live.result()); },
          "Everything computed so far: {'left', 'right' ((frames, 3) body frame, m), 'peak_times_s' ([left, "
          "right] lists, s), 'bones' ({role: (frames, 4) quaternions w x y z or (frames, 3) Euler x y z}), "
          "'modes' ({role: rotation mode}), 'report' ({'left': counts, 'right': counts, 'late': int})}.");
}

}  // namespace

void bind_live(py::module_& m) {
  bind_live_dance(m);
  m.def(
      "causal_run",
      [](const learn::Model& model, const core::NoteArrays& notes, py::object params, long frames, int program,
         py::object meter, py::object rig) {
        const auto p = params_or<core::GenerateParams>(params, "GenerateParams");
        const core::Meter grid = meter.is_none() ? notes.meter : meter.cast<core::Meter>();
        const generate::RigAtRest* r = rig_or_none(rig);
        LiveResult out;
        {
          py::gil_scoped_release release;
          out = generate::causal_run(model, notes, p, frames, program, &grid, r);
        }
        return result_dict(out);
      },
      py::arg("model"), py::arg("notes"), py::arg("params") = py::none(), py::arg("frames") = -1,
      py::arg("program") = 0, py::arg("meter") = py::none(), py::arg("rig") = py::none(),
      "The offline causal run: a LiveDance fed every note of `notes` (core.NoteArrays) in time order, over "
      "`frames` frames (-1: cover the notes); meter None: the notes' own. Returns what LiveDance.result() does.");
}

}  // namespace midimotion::python
