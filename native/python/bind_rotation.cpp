// Python bindings of the core's rotation conversions (core/rotation.h) on
// the top-level module: a pose bone's rotation channels to quaternions and
// back, in bulk. Only conversion.
#include <pybind11/pybind11.h>

#include "bind_util.h"
#include "midimotion/core/rotation.h"

namespace py = pybind11;

namespace midimotion::python {

using namespace convert;

void bind_rotation(py::module_& m) {
  m.def(
      "rotations_to_quaternions",
      [](const Array& values, const std::string& mode) {
        const core::RowMatrix v = matrix_of(values, "values");
        core::RowMatrix q;
        {
          py::gil_scoped_release release;
          q = core::rotations_to_quaternions(v, mode);
        }
        return to_array(q);
      },
      py::arg("values"), py::arg("mode"),
      "Rows of a pose bone's rotation channels (N x 4 for QUATERNION (w x y z) and AXIS_ANGLE (angle x y z), "
      "N x 3 for an Euler order, x y z radians) as quaternions N x 4 (w x y z; core/rotation.h).");
  m.def(
      "quaternions_to_rotations",
      [](const Array& quats, const std::string& mode, py::object previous) {
        const core::RowMatrix q = matrix_of(quats, "quaternions");
        core::Vec3 prev = core::Vec3::Zero();
        if (!previous.is_none()) {
          const Array p = py::cast<Array>(previous);
          if (p.size() != 3) bad("previous", "expected 3 Euler angles");
          prev = core::Vec3(p.data()[0], p.data()[1], p.data()[2]);
        }
        core::RowMatrix out;
        {
          py::gil_scoped_release release;
          out = core::quaternions_to_rotations(q, mode, previous.is_none() ? nullptr : &prev);
        }
        return to_array(out);
      },
      py::arg("quaternions"), py::arg("mode"), py::arg("previous") = py::none(),
      "Quaternions (N x 4, w x y z) as a pose bone's rotation channels in mode: normalised quaternions, "
      "axis-angle (angle in [0, pi]), or Euler angles each closest to the previous row (the first to "
      "`previous`, e.g. the bone's current rotation_euler, when given; core/rotation.h).");
}

}  // namespace midimotion::python
