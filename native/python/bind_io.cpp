// Python bindings of the native 'io' module (submodule midimotion._core.io).
// One file per format family: bind_io_midi.cpp, bind_io_mocap.cpp, bind_io_raw.cpp.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_io_midi(py::module_& m);
void bind_io_mocap(py::module_& m);
void bind_io_raw(py::module_& m);

void bind_io(py::module_& m) {
  bind_io_midi(m);
  bind_io_mocap(m);
  bind_io_raw(m);
}

}  // namespace midimotion::python
