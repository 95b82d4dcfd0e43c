// Helpers shared by the binding files (and only by them): the one home of
// every converter between Python objects and the native types.
//
// In namespace midimotion::python: Array, bad(), to_numpy(), from_numpy(),
// wrap_progress(), warnings_to_python().
// In namespace midimotion::python::convert (a binding file says `using
// namespace convert;`): every other converter, grouped below as arrays in,
// arrays out, dicts and parameter structs. They sit in their own namespace
// so that a file keeping a local copy of one of them (same name and
// signature) still compiles until it switches to this one.
//
// Every converter copies (one bulk copy where the memory layouts agree) and
// throws core::Error(kInvalidArgument) naming the field on a wrong shape or
// type, never a bare pybind11 cast error.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/progress.h"
#include "midimotion/core/types.h"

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

namespace convert {

// ---- Arrays in ------------------------------------------------------------

// `obj` as an Array; throws naming `field` when it is not numeric.
inline Array array_arg(const py::handle& obj, const std::string& field, const char* expected) {
  Array a = Array::ensure(obj);
  if (!a) bad(field, expected);
  return a;
}

// A 1-D array as a native vector.
inline core::Vector vector_of(const Array& a, const char* field) {
  if (a.ndim() != 1) bad(field, "expected a 1-D array");
  core::Vector v(a.shape(0));
  if (a.size()) std::memcpy(v.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return v;
}

// A 1-D array-like as a std::vector.
inline std::vector<double> vector_arg(const py::handle& obj, const std::string& field) {
  auto a = Array::ensure(obj);
  if (!a || a.ndim() != 1) bad(field, "must be a 1-D numeric array");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// Any 2-D array as a row-major matrix of the same shape.
inline core::RowMatrix matrix_of(const Array& a, const char* field) {
  if (a.ndim() != 2) bad(field, "expected a 2-D array");
  core::RowMatrix m(a.shape(0), a.shape(1));
  if (a.size()) std::memcpy(m.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return m;
}

// A frames x columns array-like as a matrix; cols >= 0 requires that many
// columns (cols == 1 also takes a 1-D array as one column).
inline core::RowMatrix matrix_arg(const py::handle& obj, const std::string& field, Eigen::Index cols) {
  auto a = Array::ensure(obj);
  if (!a) bad(field, "must be a numeric array");
  if (a.ndim() == 1 && cols == 1) {
    core::RowMatrix m(a.shape(0), 1);
    std::copy(a.data(), a.data() + a.size(), m.data());
    return m;
  }
  if (a.ndim() != 2) bad(field, "must be a 2-D array (frames x columns)");
  if (cols >= 0 && a.shape(1) != cols)
    bad(field, "must have " + std::to_string(cols) + " columns, has " + std::to_string(a.shape(1)));
  core::RowMatrix m(a.shape(0), a.shape(1));
  if (a.size() > 0) std::copy(a.data(), a.data() + a.size(), m.data());
  return m;
}

// N x B x `block` (or N x (B * block)) as the N x (B * block) matrix, e.g.
// postures of B bones as quaternions (block 4); `expected` says the 3-D form.
inline core::RowMatrix blocks_of(const Array& a, const char* field, py::ssize_t block, const char* expected) {
  if (a.ndim() != 3) return matrix_of(a, field);
  if (a.shape(2) != block) bad(field, expected);
  core::RowMatrix m(a.shape(0), a.shape(1) * block);
  if (a.size()) std::memcpy(m.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return m;
}

// An N x 3 array of positions; frames >= 0 requires that many rows.
inline core::Positions positions_of(const py::handle& obj, const char* field, py::ssize_t frames = -1) {
  Array a = array_arg(obj, field, "expected an array of shape (frames, 3)");
  if (a.ndim() != 2 || a.shape(1) != 3) {
    const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
    bad(field, "expected shape (frames, 3), got " + std::string(py::str(py::tuple(py::cast(shape)))));
  }
  if (frames >= 0 && a.shape(0) != frames)
    bad(field, "expected " + std::to_string(frames) + " frames, got " + std::to_string(a.shape(0)));
  core::Positions p(a.shape(0), 3);
  std::copy(a.data(), a.data() + a.size(), p.data());
  return p;
}

// Three numbers (any shape holding 3).
inline core::Vec3 vec3_of(const py::handle& h, const char* field) {
  Array a = array_arg(h, field, "expected 3 numbers");
  if (a.size() != 3) bad(field, "expected 3 numbers");
  return {a.data()[0], a.data()[1], a.data()[2]};
}
// The same, `fallback` for None.
inline core::Vec3 vec3_of(const py::handle& h, const char* field, const core::Vec3& fallback) {
  return h.is_none() ? fallback : vec3_of(h, field);
}

// The rotation part of a 3 x 3 or 4 x 4 matrix (3 x 4 and 4 x 3 too), row-major.
inline core::Mat3 mat3_of(const py::handle& h, const char* field) {
  const char* expected = "expected a 3 x 3 rotation (or a 4 x 4 matrix whose rotation is used)";
  Array a = array_arg(h, field, expected);
  if (a.ndim() != 2 || a.shape(0) < 3 || a.shape(1) < 3 || a.shape(0) > 4 || a.shape(1) > 4) bad(field, expected);
  core::Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.data()[r * a.shape(1) + c];
  return m;
}
// The same, `fallback` for None.
inline core::Mat3 mat3_of(const py::handle& h, const char* field, const core::Mat3& fallback) {
  return h.is_none() ? fallback : mat3_of(h, field);
}

// A 4 x 4 matrix, row-major; `fallback` for None.
inline core::Mat4 mat4_of(const py::handle& h, const char* field, const core::Mat4& fallback) {
  if (h.is_none()) return fallback;
  Array a = array_arg(h, field, "expected a 4 x 4 matrix");
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) bad(field, "expected a 4 x 4 matrix");
  core::Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.data()[r * 4 + c];
  return m;
}

// frames x 4 x 4 (or frames x 16) matrices as frames x 16 row-major; None: empty.
inline core::RowMatrix matrices_of(const py::handle& h, const char* field) {
  if (h.is_none()) return core::RowMatrix();
  Array a = array_arg(h, field, "expected frames x 4 x 4 matrices");
  const bool ok = (a.ndim() == 3 && a.shape(1) == 4 && a.shape(2) == 4) || (a.ndim() == 2 && a.shape(1) == 16);
  if (!ok) bad(field, "expected frames x 4 x 4 matrices");
  core::RowMatrix m(a.shape(0), 16);
  if (a.size()) std::memcpy(m.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  return m;
}

// The rotation parts of frames x 4 x 4 or frames x 3 x 3 matrices, row-major.
inline std::vector<core::Mat3> rotations_of(const py::handle& obj, const char* field) {
  const char* expected = "expected an array of shape (frames, 4, 4) or (frames, 3, 3)";
  Array a = array_arg(obj, field, expected);
  if (a.ndim() != 3 || !((a.shape(1) == 4 && a.shape(2) == 4) || (a.shape(1) == 3 && a.shape(2) == 3)))
    bad(field, expected);
  const py::ssize_t n = a.shape(0), k = a.shape(1);
  std::vector<core::Mat3> out(static_cast<std::size_t>(n));
  const double* d = a.data();
  for (py::ssize_t f = 0; f < n; ++f)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out[static_cast<std::size_t>(f)](r, c) = d[(f * k + r) * k + c];
  return out;
}

// An N x 2 array of pairs (e.g. phrases as (start_s, end_s)); None or an
// empty array: none.
inline std::vector<std::pair<double, double>> pairs_of(const py::handle& h, const char* field) {
  std::vector<std::pair<double, double>> out;
  if (h.is_none()) return out;
  Array a = array_arg(h, field, "expected an N x 2 array of (start_s, end_s)");
  if (a.size() == 0) return out;
  if (a.ndim() != 2 || a.shape(1) != 2) bad(field, "expected an N x 2 array of (start_s, end_s)");
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out.emplace_back(a.data()[2 * i], a.data()[2 * i + 1]);
  return out;
}

// A number, or `fallback` for None (open ends of a time range: -1e300, 1e300).
inline double number_or(const py::object& obj, double fallback) {
  return obj.is_none() ? fallback : obj.cast<double>();
}

// The bytes of a Python bytes object.
inline std::vector<std::uint8_t> bytes_of(const py::bytes& data) {
  const std::string s = data;
  return {s.begin(), s.end()};
}

// ---- Arrays out -----------------------------------------------------------

// `v` (row-major) as an array of `shape` (whose product is v.size()).
inline py::array_t<double> shaped(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  if (!v.empty()) std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}
// A matrix's elements (row-major) as an array of `shape`.
inline py::array_t<double> shaped(const core::RowMatrix& m, std::vector<py::ssize_t> shape) {
  py::array_t<double> out(shape);
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

// A matrix as a 2-D array of the same shape.
inline py::array_t<double> to_array(const core::RowMatrix& m) {
  return shaped(m, {static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
}
// N x 3 positions as an N x 3 array.
inline py::array_t<double> to_array(const core::Positions& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), py::ssize_t{3}});
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}
// frames x 16 row-major matrices as a frames x 4 x 4 array.
inline py::array_t<double> to_matrices(const core::RowMatrix& m) {
  return shaped(m, {static_cast<py::ssize_t>(m.rows()), py::ssize_t{4}, py::ssize_t{4}});
}

// 4 x 4 matrices as an N x 4 x 4 array, each row-major.
inline py::array_t<double> to_matrices(const std::vector<core::Mat4>& matrices) {
  py::array_t<double> out({static_cast<py::ssize_t>(matrices.size()), py::ssize_t{4}, py::ssize_t{4}});
  double* d = out.mutable_data();
  for (const auto& m : matrices)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) *d++ = m(r, c);
  return out;
}

// Pairs (e.g. (start, end) in seconds) as an N x 2 array.
inline py::array_t<double> pairs_array(const std::vector<std::pair<double, double>>& pairs) {
  py::array_t<double> a({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    r(static_cast<py::ssize_t>(k), 0) = pairs[k].first;
    r(static_cast<py::ssize_t>(k), 1) = pairs[k].second;
  }
  return a;
}

// Bytes (a std::string or a byte vector) as a Python bytes object.
inline py::bytes to_bytes(const std::string& s) { return py::bytes(s.data(), s.size()); }
inline py::bytes to_bytes(const std::vector<std::uint8_t>& b) {
  return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
}

// Every element of `items` converted by `to_python` (element -> py object).
template <class T, class F>
py::list list_of(const std::vector<T>& items, F&& to_python) {
  py::list out;
  for (const auto& x : items) out.append(to_python(x));
  return out;
}

// ---- Dicts ----------------------------------------------------------------

// d[key], or None when it is absent.
inline py::object item(const py::dict& d, const char* key) {
  return d.contains(key) ? py::reinterpret_borrow<py::object>(d[key]) : py::none();
}

// d[key] converted to T, or `dflt` when it is absent.
template <class T>
T item_or(const py::dict& d, const char* key, T dflt) {
  return d.contains(key) ? d[key].cast<T>() : dflt;
}

// ---- Parameter structs (anything with visit(fn(name, field&))) ------------

// What assign_field did.
enum class Assigned { kDone, kUnknownField, kWrongType };

// Sets the field of `p` named `key` from `value`. Numbers are not silently
// converted across kinds: an integer field refuses a float (pybind11's
// integer conversion refuses floats), a bool field takes only what
// py::cast<bool> takes.
template <class P>
Assigned assign_field(P& p, const std::string& key, py::handle value) {
  Assigned result = Assigned::kUnknownField;
  p.visit([&](const char* field, auto& ref) {
    if (key != field) return;
    using T = std::decay_t<decltype(ref)>;
    try {
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        if (py::isinstance<py::float_>(value)) {
          const double d = py::cast<double>(value);
          if (d != static_cast<double>(static_cast<long long>(d))) throw py::cast_error();
        }
        ref = static_cast<T>(py::cast<long long>(value));
      } else {
        ref = py::cast<T>(value);
      }
      result = Assigned::kDone;
    } catch (py::cast_error&) {
      result = Assigned::kWrongType;
    }
  });
  return result;
}

// Every field of `p` as a dict {name: value}.
template <class P>
py::dict fields_dict(P p) {
  py::dict d;
  p.visit([&](const char* field, auto& value) { d[field] = py::cast(value); });
  return d;
}

// A core parameter struct from None (the defaults), a dict of its fields
// (through the bound class `class_name`'s from_dict, which refuses unknown
// keys) or an instance.
template <class P>
P params_or(const py::object& params, const char* class_name) {
  if (params.is_none()) return P{};
  if (py::isinstance<py::dict>(params)) {
    py::object cls = py::module_::import("midimotion._core").attr(class_name);
    return cls.attr("from_dict")(params).template cast<P>();
  }
  return params.cast<P>();
}

}  // namespace convert

}  // namespace midimotion::python
