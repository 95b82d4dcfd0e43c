// Python bindings of the native 'motion' module (submodule midimotion._core.motion).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_motion(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
