// Python bindings of the native 'music' module (submodule midimotion._core.music).
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_music(py::module_& m) {
  (void)m;  // filled in with the module's bindings
}

}  // namespace midimotion::python
