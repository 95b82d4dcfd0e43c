// The compiled part of the `midimotion` Python package. One binding file per
// native module (bind_<module>.cpp); each adds a submodule of the same name.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {
void bind_core(py::module_& m);
void bind_rotation(py::module_& m);
void bind_io(py::module_& m);
void bind_music(py::module_& m);
void bind_motion(py::module_& m);
void bind_learn(py::module_& m);
void bind_generate(py::module_& m);
void bind_capture(py::module_& m);
void bind_midi_input(py::module_& m);
void bind_posemap(py::module_& m);
}  // namespace midimotion::python

PYBIND11_MODULE(_core, m) {
  using namespace midimotion::python;
  m.doc() = "MIDI Motion native core";
  m.attr("__version__") = MIDIMOTION_VERSION;
  bind_core(m);  // first: registers the error translator the others rely on
  bind_rotation(m);
  auto io = m.def_submodule("io", "MIDI, ASF/AMC, BVH, CSV takes, raw tracker recordings");
  bind_io(io);
  auto music = m.def_submodule("music", "Music analysis (SPEC 3)");
  bind_music(music);
  auto motion = m.def_submodule("motion", "Motion analysis (SPEC 2)");
  bind_motion(motion);
  auto learn = m.def_submodule("learn", "Networks, SCG training, models (SPEC 4)");
  bind_learn(learn);
  auto generate = m.def_submodule("generate", "Generation and IK (SPEC 5)");
  bind_generate(generate);
  auto capture = m.def_submodule("capture", "Tracker devices and recording (SPEC 6)");
  bind_capture(capture);
  bind_midi_input(capture);  // MIDI input: after bind_capture, whose Clock it uses
  auto posemap = m.def_submodule("posemap", "Pose maps: Isomap and LLE of postures, k-nearest blending (SPEC 6)");
  bind_posemap(posemap);
}
