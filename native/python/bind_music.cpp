// Python bindings of the native 'music' module (submodule midimotion._core.music):
// the SPEC 3 features of a track, per frame, as numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.h"
#include "midimotion/music/features.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;

py::tuple names_tuple(const char* const* names, std::size_t n) {
  py::tuple t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = py::str(names[i]);
  return t;
}
}  // namespace

void bind_music(py::module_& m) {
  using music::Features;
  py::class_<Features>(m, "Features",
                       "Per-frame music inputs of SPEC 3: frame i at i / fps seconds.")
      .def_readonly("spatial", &Features::spatial, "frames x 41 inputs of the spatial network")
      .def_readonly("temporal", &Features::temporal, "frames x 22 inputs of the temporal network")
      .def_readonly("fps", &Features::fps)
      .def_readonly("contour", &Features::contour, "smoothed pitch contour p(t_i), semitones")
      .def_readonly("loudness", &Features::loudness, "loudness L(t_i)")
      .def_readonly("sustained", &Features::sustained, "notes treated as non-decaying")
      .def_property_readonly("frames", &Features::frames)
      .def_property_readonly("times", [](const Features& f) { return to_numpy(f.times()); },
                             "frame times in seconds")
      .def_property_readonly("pitch_maxima_s", [](const Features& f) { return to_numpy(f.pitch_maxima_s); })
      .def_property_readonly("pitch_minima_s", [](const Features& f) { return to_numpy(f.pitch_minima_s); })
      .def_property_readonly("loudness_maxima_s", [](const Features& f) { return to_numpy(f.loudness_maxima_s); })
      .def_property_readonly("loudness_minima_s", [](const Features& f) { return to_numpy(f.loudness_minima_s); })
      .def_property_readonly("phrase_end_s", [](const Features& f) { return to_numpy(f.phrase_end_s); })
      .def_property_readonly("onset_groups_s", [](const Features& f) { return to_numpy(f.onset_groups_s); })
      .def_property_readonly("phrases", [](const Features& f) { return pairs_array(f.phrases); },
                             "phrases x 2: (first onset, end) in seconds")
      .def_property_readonly("warnings", [](const Features& f) { return warnings_to_python(f.warnings); })
      .def("__repr__", [](const Features& f) {
        return "<Features " + std::to_string(f.frames()) + " frames at " + std::to_string(f.fps) + " fps>";
      });

  m.def("extract_features",
        [](const core::NoteArrays& notes, int program, py::object params, double fps, long frames) {
          const core::MusicParams p = params_or<core::MusicParams>(params, "MusicParams");
          py::gil_scoped_release release;
          return music::extract_features(notes, program, p, fps, static_cast<Eigen::Index>(frames));
        },
        py::arg("notes"), py::arg("program") = 0, py::arg("params") = py::none(),
        py::arg("fps") = 60.0, py::arg("frames") = -1,
        "Features of a track (SPEC 3) on frames 0..frames-1 at fps; frames=-1 covers the notes. "
        "params: MusicParams, a dict of its fields, or None for the defaults.");
  m.def("pitch_contour_at",
        [](const core::NoteArrays& notes, std::vector<double> times, py::object params) {
          const core::MusicParams p = params_or<core::MusicParams>(params, "MusicParams");
          py::gil_scoped_release release;
          return music::pitch_contour_at(notes, p, times);
        },
        py::arg("notes"), py::arg("times"), py::arg("params") = py::none(),
        "The smoothed pitch contour p(t) at sorted times (seconds).");
  m.def("loudness_at",
        [](const core::NoteArrays& notes, std::vector<double> times, int program, py::object params) {
          const core::MusicParams p = params_or<core::MusicParams>(params, "MusicParams");
          py::gil_scoped_release release;
          return music::loudness_at(notes, program, p, times);
        },
        py::arg("notes"), py::arg("times"), py::arg("program") = 0, py::arg("params") = py::none(),
        "The loudness L(t) at sorted times (seconds).");
  m.def("program_sustains", &music::program_sustains, py::arg("program"),
        "Whether Sustain.auto treats this General MIDI program (0-based) as non-decaying.");
  m.attr("SPATIAL_NAMES") = names_tuple(music::spatial_names().data(), music::kSpatialInputs);
  m.attr("TEMPORAL_NAMES") = names_tuple(music::temporal_names().data(), music::kTemporalInputs);
  m.attr("CUE_NAMES") = names_tuple(music::cue_names().data(), core::kNoteCueInputs);
  m.attr("METRIC_CUE_NAMES") = names_tuple(music::metric_cue_names().data(), core::kMetricCueInputs);
  m.attr("PEDAL_CUE_NAMES") = names_tuple(music::pedal_cue_names().data(), core::kPedalCueInputs);
}

}  // namespace midimotion::python
