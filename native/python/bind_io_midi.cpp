// Python bindings of the io module's midi part.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_io_midi(py::module_& m) {
  (void)m;  // filled in with this part's bindings
}

}  // namespace midimotion::python
