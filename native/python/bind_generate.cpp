// Python bindings of the native 'generate' module (submodule midimotion._core.generate).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_generate(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
