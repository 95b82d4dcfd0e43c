// Python bindings of the io module's raw tracker recordings
// (midimotion/io/raw_recording.h): io.RawRecording, io.TrackerCalibration,
// read/write/parse/serialise.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.h"
#include "midimotion/io/raw_recording.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;
using namespace pybind11::literals;

py::dict calibration_dict(const io::TrackerCalibration& c) {
  return py::dict("valid"_a = c.valid, "rotation"_a = c.rotation, "origin"_a = c.origin,
                  "left_shoulder"_a = c.left_shoulder, "right_shoulder"_a = c.right_shoulder,
                  "left_arm_length"_a = c.left_arm_length, "right_arm_length"_a = c.right_arm_length,
                  "left_sensor"_a = c.left_sensor);
}

void bind_tracker_calibration(py::module_& m) {
  py::class_<io::TrackerCalibration>(
      m, "TrackerCalibration",
      "The performer's body frame in the tracker's frame: body = rotation @ (p - origin) (SPEC 1.2).")
      .def(py::init<>())
      .def_readwrite("valid", &io::TrackerCalibration::valid)
      .def_readwrite("rotation", &io::TrackerCalibration::rotation)
      .def_readwrite("origin", &io::TrackerCalibration::origin)
      .def_readwrite("left_shoulder", &io::TrackerCalibration::left_shoulder)
      .def_readwrite("right_shoulder", &io::TrackerCalibration::right_shoulder)
      .def_readwrite("left_arm_length", &io::TrackerCalibration::left_arm_length)
      .def_readwrite("right_arm_length", &io::TrackerCalibration::right_arm_length)
      .def_readwrite("left_sensor", &io::TrackerCalibration::left_sensor)
      .def("to_dict", &calibration_dict)
      .def("__repr__", [](const io::TrackerCalibration& c) {
        if (!c.valid) return std::string("<TrackerCalibration (not calibrated)>");
        return "<TrackerCalibration arms " + std::to_string(c.left_arm_length) + " / " +
               std::to_string(c.right_arm_length) + " m>";
      });
}

void bind_raw_recording(py::module_& m) {
  py::class_<io::RawRecording>(m, "RawRecording",
                               "Every byte a tracker sent, with its arrival time (see raw_recording.h).")
      .def(py::init<>())
      .def_readwrite("device_kind", &io::RawRecording::device_kind)
      .def_readwrite("device_name", &io::RawRecording::device_name)
      .def_readwrite("nominal_rate_hz", &io::RawRecording::nominal_rate_hz)
      .def_readwrite("sensors", &io::RawRecording::sensors)
      .def_readwrite("clock", &io::RawRecording::clock)
      .def_readwrite("calibration", &io::RawRecording::calibration)
      .def_readwrite("metadata", &io::RawRecording::metadata)
      .def_property_readonly("chunk_count", [](const io::RawRecording& r) { return r.chunks.size(); })
      .def_property_readonly("byte_count", [](const io::RawRecording& r) {
        std::size_t n = 0;
        for (const auto& c : r.chunks) n += c.bytes.size();
        return n;
      })
      .def("chunk_times", [](const io::RawRecording& r) {
        std::vector<double> t;
        t.reserve(r.chunks.size());
        for (const auto& c : r.chunks) t.push_back(c.time_s);
        return to_numpy(t);
      })
      .def("chunk_kinds", [](const io::RawRecording& r) {
        std::vector<std::uint8_t> k;
        k.reserve(r.chunks.size());
        for (const auto& c : r.chunks) k.push_back(c.kind);
        return to_numpy(k);
      })
      .def("chunk_bytes", [](const io::RawRecording& r, std::size_t i) {
        if (i >= r.chunks.size()) throw py::index_error("chunk index out of range");
        return to_bytes(r.chunks[i].bytes);
      }, py::arg("index"))
      .def("add_chunk", [](io::RawRecording& r, double time_s, py::bytes data, int kind) {
        r.chunks.push_back({time_s, static_cast<std::uint8_t>(kind), bytes_of(data)});
      }, py::arg("time_s"), py::arg("data"), py::arg("kind") = 0)
      .def("validate", &io::RawRecording::validate)
      .def("__repr__", [](const io::RawRecording& r) {
        return "<RawRecording " + r.device_kind + ", " + std::to_string(r.chunks.size()) + " chunks>";
      });
}

void bind_raw_files(py::module_& m) {
  m.def("read_raw_recording", [](const std::string& path) {
    py::gil_scoped_release nogil;
    return io::read_raw_recording(path);
  }, py::arg("path"), "Reads a raw tracker recording; MidiMotionError names the byte offset on damage.");
  m.def("write_raw_recording", [](const io::RawRecording& rec, const std::string& path) {
    py::gil_scoped_release nogil;
    io::write_raw_recording(rec, path);
  }, py::arg("recording"), py::arg("path"), "Writes atomically (temporary file, then rename).");
  m.def("parse_raw_recording", [](py::bytes data, const std::string& name) {
    const std::string s = data;
    return io::parse_raw_recording(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), name);
  }, py::arg("data"), py::arg("name") = "<memory>");
  m.def("serialise_raw_recording", [](const io::RawRecording& rec) {
    return to_bytes(io::serialise_raw_recording(rec));
  }, py::arg("recording"));
}

}  // namespace

void bind_io_raw(py::module_& m) {
  bind_tracker_calibration(m);
  bind_raw_recording(m);
  bind_raw_files(m);
}

}  // namespace midimotion::python
