// Python bindings of the native 'learn' module (submodule midimotion._core.learn).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_learn(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
