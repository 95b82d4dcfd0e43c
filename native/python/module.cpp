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

namespace {

using namespace midimotion::python;

// The tracker bindings, then MIDI input, whose MidiRecorder uses their Clock.
void bind_capture_and_midi_input(py::module_& m) {
  bind_capture(m);
  bind_midi_input(m);
}

// Each native module's submodule of _core, in binding order.
struct Submodule {
  const char* name;
  const char* doc;
  void (*bind)(py::module_&);
};
const Submodule kSubmodules[] = {
    {"io", "MIDI, ASF/AMC, BVH, CSV takes, raw tracker recordings", bind_io},
    {"music", "Music analysis (SPEC 3)", bind_music},
    {"motion", "Motion analysis (SPEC 2)", bind_motion},
    {"learn", "Networks, SCG training, models (SPEC 4)", bind_learn},
    {"generate", "Generation and IK (SPEC 5)", bind_generate},
    {"capture", "Tracker devices and recording (SPEC 6)", bind_capture_and_midi_input},
    {"posemap", "Pose maps: Isomap and LLE of postures, k-nearest blending (SPEC 6)", bind_posemap},
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "MIDI Motion native core";
  m.attr("__version__") = MIDIMOTION_VERSION;
  bind_core(m);  // first: registers the error translator the others rely on
  bind_rotation(m);
  for (const Submodule& s : kSubmodules) {
    py::module_ sub = m.def_submodule(s.name, s.doc);
    s.bind(sub);
  }
}
