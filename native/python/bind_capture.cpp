// Python bindings of the native 'capture' module (submodule midimotion._core.capture).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_capture(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
