// Python bindings of the io module's mocap part.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace midimotion::python {

void bind_io_mocap(py::module_& m) {
  (void)m;  // filled in with this part's bindings
}

}  // namespace midimotion::python
