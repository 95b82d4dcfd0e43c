// Python bindings of the native 'io' module (submodule midimotion._core.io).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_io(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
