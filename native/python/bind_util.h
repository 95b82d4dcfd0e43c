// Helpers shared by the binding files (and only by them).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/progress.h"

namespace midimotion::python {

namespace py = pybind11;

// Any array-like of numbers, as contiguous row-major doubles.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Throws InvalidArgument naming `field`.
[[noreturn]] inline void bad(const std::string& field, const std::string& msg) {
  core::Location where;
  where.field = field;
  throw core::Error(core::ErrorKind::kInvalidArgument, msg, where);
}

// A 1-D numpy array holding a copy of `v` (one bulk copy, no per-item objects).
template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// A vector copied from any 1-D array-like, converted to T; throws
// InvalidArgument naming `field` on a wrong shape.
template <typename T>
std::vector<T> from_numpy(const py::array_t<T, py::array::c_style | py::array::forcecast>& a,
                          const char* field) {
  if (a.ndim() != 1) {
    core::Location where;
    where.field = field;
    throw core::Error(core::ErrorKind::kInvalidArgument,
                      "expected a 1-D array, got " + std::to_string(a.ndim()) + " dimensions",
                      where);
  }
  return std::vector<T>(a.data(), a.data() + a.size());
}

// Wraps an optional Python callable(step, total, value) -> bool|None as a
// ProgressFn that may be called from any thread while the GIL is released.
// None returned counts as "continue"; an exception in the callback cancels.
inline core::ProgressFn wrap_progress(py::object callback) {
  if (callback.is_none()) return {};
  auto holder = std::make_shared<py::object>(std::move(callback));
  // The shared_ptr's deleter must hold the GIL when it drops the object.
  auto guarded = std::shared_ptr<py::object>(holder.get(), [holder](py::object*) mutable {
    py::gil_scoped_acquire gil;
    holder.reset();
  });
  return [guarded](long step, long total, double value) -> bool {
    py::gil_scoped_acquire gil;
    try {
      py::object r = (*guarded)(step, total, value);
      return r.is_none() ? true : r.cast<bool>();
    } catch (py::error_already_set&) {
      return false;
    }
  };
}

// Warnings as a list of dicts {message, path, byte_offset, line, field, text}.
py::list warnings_to_python(const core::Warnings& warnings);

}  // namespace midimotion::python
