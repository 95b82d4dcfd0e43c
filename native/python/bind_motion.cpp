// Python bindings of the native 'motion' module (submodule midimotion._core.motion):
// motion analysis (SPEC 2) and the SYNTHETIC reference performer.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.h"
#include "midimotion/motion/analysis.h"
#include "midimotion/motion/reference_performer.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;

motion::PerformerHabits habits_from(const py::object& obj) {
  motion::PerformerHabits h;
  if (obj.is_none()) return h;
  const py::dict d = obj.cast<py::dict>();
  for (auto item : d) {
    const std::string key = py::cast<std::string>(item.first);
    bool found = false;
    h.visit([&](const char* name, double& value) {
      if (key != name) return;
      found = true;
      try {
        value = py::cast<double>(item.second);
      } catch (py::cast_error&) {
        core::Location where;
        where.field = "PerformerHabits." + key;
        throw core::Error(core::ErrorKind::kInvalidArgument, "must be a number", where);
      }
    });
    if (!found) {
      core::Location where;
      where.field = key;
      throw core::Error(core::ErrorKind::kInvalidArgument, "is not a habit of the reference performer", where);
    }
  }
  h.validate();
  return h;
}

motion::PieceTakes piece_from(const py::handle& obj, std::size_t index) {
  const py::dict d = obj.cast<py::dict>();
  for (auto item : d) {
    const std::string key = py::cast<std::string>(item.first);
    if (key != "takes" && key != "offset_s" && key != "trim_start_s" && key != "trim_end_s" &&
        key != "hands" && key != "frames") {
      core::Location where;
      where.field = "pieces[" + std::to_string(index) + "]." + key;
      throw core::Error(core::ErrorKind::kInvalidArgument,
                        "unknown key; expected takes, offset_s, trim_start_s, trim_end_s, hands, frames",
                        where);
    }
  }
  motion::PieceTakes p;
  if (!d.contains("takes") || !d.contains("frames")) {
    core::Location where;
    where.field = "pieces[" + std::to_string(index) + "]";
    throw core::Error(core::ErrorKind::kInvalidArgument, "needs 'takes' and 'frames'", where);
  }
  p.takes = d["takes"].cast<std::vector<core::Take>>();
  p.frames = d["frames"].cast<Eigen::Index>();
  p.offset_s = item_or<std::vector<double>>(d, "offset_s", {});
  p.trim_start_s = item_or<std::vector<double>>(d, "trim_start_s", {});
  p.trim_end_s = item_or<std::vector<double>>(d, "trim_end_s", {});
  if (d.contains("hands")) {
    for (auto hnd : d["hands"]) {
      if (py::isinstance<py::str>(hnd)) {
        const std::string s = hnd.cast<std::string>();
        p.hands.push_back(s == "left" ? 1 : s == "right" ? 2 : s == "both" ? 0 : -1);
      } else {
        p.hands.push_back(hnd.cast<int>());
      }
    }
  }
  return p;
}

py::array_t<std::uint8_t> bytes_array(const std::vector<std::uint8_t>& v) { return to_numpy(v); }

// The analysis' results: per-hand statistics and per-frame targets.
void bind_analysis_types(py::module_& m) {
  using motion::HandStats;
  using motion::HandTargets;
  py::class_<HandStats>(m, "HandStats", "Limits, arm length and global centre of one hand.")
      .def_readonly("v_max", &HandStats::v_max, "m/s")
      .def_readonly("a_max", &HandStats::a_max, "m/s^2")
      .def_readonly("arm_length", &HandStats::arm_length, "m (0 = unknown)")
      .def_readonly("centre", &HandStats::centre, "global motion centre, body frame, m")
      .def_readonly("frames_used", &HandStats::frames_used)
      .def_readonly("peak_count", &HandStats::peak_count)
      .def_readonly("depth_mean_rad", &HandStats::depth_mean_rad, "peaks' elevation out of the frontal plane: mean, rad")
      .def_readonly("depth_sd_rad", &HandStats::depth_sd_rad, "and its standard deviation, rad");
  py::class_<HandTargets>(m, "HandTargets", "Per-frame targets of one hand on a piece's grid.")
      .def_readonly("mu_m", &HandTargets::mu_m)
      .def_readonly("sigma_m", &HandTargets::sigma_m)
      .def_readonly("mu_v", &HandTargets::mu_v)
      .def_readonly("sigma_v", &HandTargets::sigma_v)
      .def_readonly("peak", &HandTargets::peak)
      .def_property_readonly("valid", [](const HandTargets& t) {
        return py::array(bytes_array(t.valid)).attr("astype")("bool");
      })
      .def_property_readonly("takes_covering", [](const HandTargets& t) { return to_numpy(t.takes_covering); })
      .def_property_readonly("peak_times_s", [](const HandTargets& t) {
        py::list out;
        for (const auto& v : t.peak_times_s) out.append(to_numpy(v));
        return out;
      }, "per take, its motion peak times in music seconds");
  py::class_<motion::PieceTargets>(m, "PieceTargets")
      .def_readonly("left", &motion::PieceTargets::left)
      .def_readonly("right", &motion::PieceTargets::right);
  py::class_<motion::Analysis>(m, "Analysis", "Motion analysis of an example set (SPEC 2).")
      .def_readonly("window_frames", &motion::Analysis::window_frames, "S, frames")
      .def_readonly("fps", &motion::Analysis::fps)
      .def_readonly("left", &motion::Analysis::left)
      .def_readonly("right", &motion::Analysis::right)
      .def_readonly("pieces", &motion::Analysis::pieces)
      .def_property_readonly("warnings", [](const motion::Analysis& a) { return warnings_to_python(a.warnings); });
}

void bind_analysis(py::module_& m) {
  m.def("analyse",
        [](const py::list& pieces, py::object params, double fps) {
          std::vector<motion::PieceTakes> in;
          for (std::size_t i = 0; i < pieces.size(); ++i) in.push_back(piece_from(pieces[i], i));
          const core::MotionParams p = params_or<core::MotionParams>(params, "MotionParams");
          py::gil_scoped_release release;
          return motion::analyse(in, p, fps);
        },
        py::arg("pieces"), py::arg("params") = py::none(), py::arg("fps") = 60.0,
        "pieces: list of dict(takes=[Take], offset_s=[...], trim_start_s=[...], trim_end_s=[...], "
        "hands=[0|1|2 or 'both'|'left'|'right'], frames=int). Targets on each piece's grid "
        "(frame i at i / fps music seconds); each take, at any rate, is resampled once onto it.");
  m.def("align_take",
        [](const py::dict& piece, std::size_t take, double fps) {
          const motion::PieceTakes in = piece_from(piece, 0);
          motion::AlignedTake a;
          {
            py::gil_scoped_release release;
            a = motion::align_take(in, take, fps);
          }
          return py::dict(py::arg("first") = a.first, py::arg("last") = a.last, py::arg("left") = a.left,
                          py::arg("right") = a.right);
        },
        py::arg("piece"), py::arg("take"), py::arg("fps") = 60.0,
        "Take `take` of a piece (a dict as for analyse) on the piece's grid as the analysis aligns it: "
        "dict(first, last: the grid frames it covers after sync and trims, last < first for none; "
        "left, right: positions there, (last - first + 1) x 3).");
  m.def("percentile",
        [](std::vector<double> v, double q) { return motion::percentile(std::move(v), q); },
        py::arg("values"), py::arg("q"), "Percentile, linear between order statistics.");
}

// The SYNTHETIC reference performer.
void bind_performer(py::module_& m) {
  m.def("performer_habits", []() { return fields_dict(motion::PerformerHabits{}); },
        "The reference performer's default habits (a dict; see reference_performer.h).");
  m.def("perform",
        [](const core::NoteArrays& notes, int program, py::object habits, std::uint64_t seed, double fps,
           long frames, double offset_s) {
          const motion::ReferencePerformer perf(habits_from(habits));
          py::gil_scoped_release release;
          return perf.perform(notes, program, seed, fps, static_cast<Eigen::Index>(frames), offset_s).take;
        },
        py::arg("notes"), py::arg("program") = 0, py::arg("habits") = py::none(), py::arg("seed") = 0,
        py::arg("fps") = 60.0, py::arg("frames") = -1, py::arg("offset_s") = 0.0,
        "A SYNTHETIC take danced to the notes by the reference performer (body frame, metres). "
        "frames=-1 covers offset_s + the music + 1 s; take time = music time + offset_s.");
  m.def("perform_plan",
        [](const core::NoteArrays& notes, int program, py::object habits, std::uint64_t seed, double fps,
           long frames, double offset_s) {
          const motion::ReferencePerformer perf(habits_from(habits));
          motion::Performance p;
          {
            py::gil_scoped_release release;
            p = perf.perform(notes, program, seed, fps, static_cast<Eigen::Index>(frames), offset_s);
          }
          py::dict d;
          d["take"] = p.take;
          d["called_s"] = to_numpy(p.called_s);
          d["left_peaks_s"] = to_numpy(p.left_peaks_s);
          d["right_peaks_s"] = to_numpy(p.right_peaks_s);
          return d;
        },
        py::arg("notes"), py::arg("program") = 0, py::arg("habits") = py::none(), py::arg("seed") = 0,
        py::arg("fps") = 60.0, py::arg("frames") = -1, py::arg("offset_s") = 0.0,
        "As perform, plus the music's calls and this take's peak times per hand (music seconds).");
}

}  // namespace

void bind_motion(py::module_& m) {
  bind_analysis_types(m);
  bind_analysis(m);
  bind_performer(m);
}

}  // namespace midimotion::python
