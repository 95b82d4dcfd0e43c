// Helpers shared by the capture binding files (bind_capture.cpp for trackers,
// bind_midi_input.cpp for MIDI; bind_live.cpp takes MIDI messages through
// them too): device handles, device info, enumeration,
// replay sources, waiting on a recorder thread, and MIDI messages in.
// Conversion only.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "bind_util.h"
#include "midimotion/capture/device.h"
#include "midimotion/capture/midi_input.h"
#include "midimotion/io/raw_recording.h"

namespace midimotion::python {

// MIDI messages from a messages dict of columns {time_s, status, data1,
// data2} (what MidiRecorder.poll and .messages return) or from a sequence
// of messages, each (time_s, status, data1, data2) or an object with those
// attributes. Throws InvalidArgument naming the key or "messages[i]".
inline std::vector<capture::MidiMessage> midi_messages_of(const py::dict& d) {
  for (const char* key : {"time_s", "status", "data1", "data2"})
    if (!d.contains(key)) bad(key, "the messages dict has no '" + std::string(key) + "'");
  using Ints = py::array_t<int, py::array::c_style | py::array::forcecast>;
  const auto t = from_numpy<double>(d["time_s"].cast<Array>(), "time_s");
  const auto s = from_numpy<int>(d["status"].cast<Ints>(), "status");
  const auto a = from_numpy<int>(d["data1"].cast<Ints>(), "data1");
  const auto b = from_numpy<int>(d["data2"].cast<Ints>(), "data2");
  return capture::midi_messages_from_columns(t, s, a, b);
}
inline std::vector<capture::MidiMessage> midi_messages_of(const py::handle& messages) {
  if (py::isinstance<py::dict>(messages)) return midi_messages_of(py::reinterpret_borrow<py::dict>(messages));
  if (!py::isinstance<py::sequence>(messages) || py::isinstance<py::str>(messages))
    bad("messages", "expected a messages dict (time_s, status, data1, data2) or a list of messages");
  std::vector<double> t;
  std::vector<int> s, a, b;
  std::size_t i = 0;
  for (const py::handle item : messages) {
    const std::string field = "messages[" + std::to_string(i++) + "]";
    try {
      if (py::hasattr(item, "status")) {
        t.push_back(item.attr("time_s").cast<double>());
        s.push_back(item.attr("status").cast<int>());
        a.push_back(item.attr("data1").cast<int>());
        b.push_back(item.attr("data2").cast<int>());
        continue;
      }
      const py::sequence m = py::reinterpret_borrow<py::sequence>(item);
      if (!py::isinstance<py::sequence>(item) || py::len(m) != 4) bad(field, "expected (time_s, status, data1, data2)");
      t.push_back(m[0].cast<double>());
      s.push_back(m[1].cast<int>());
      a.push_back(m[2].cast<int>());
      b.push_back(m[3].cast<int>());
    } catch (const py::error_already_set&) {
      bad(field, "expected (time_s, status, data1, data2) numbers");
    } catch (const py::cast_error&) {
      bad(field, "expected (time_s, status, data1, data2) numbers");
    }
  }
  return capture::midi_messages_from_columns(t, s, a, b);
}

// A device not yet handed to a recorder, with the clock it stamps on.
struct DeviceHandle {
  std::unique_ptr<capture::Device> device;
  std::shared_ptr<capture::Clock> clock;
  capture::DeviceInfo info;
};

// The same for MIDI inputs (its own type: Python sees a MidiDevice).
struct MidiDeviceHandle : DeviceHandle {};

template <typename Handle>
Handle make_handle(std::unique_ptr<capture::Device> d, std::shared_ptr<capture::Clock> clock) {
  Handle h;
  h.info = d->info();
  h.device = std::move(d);
  h.clock = std::move(clock);
  return h;
}

// Moves the device out of its handle for a recorder; throws InvalidArgument
// (field 'device') when `user` already took it.
inline std::unique_ptr<capture::Device> take_device(DeviceHandle& h, const std::string& user) {
  if (!h.device) bad("device", "this device is already used by " + user);
  return std::move(h.device);
}

// What every device says of itself: {kind, backend, path, name}.
inline py::dict device_identity_dict(const capture::DeviceInfo& i) {
  py::dict d;
  d["kind"] = i.kind;
  d["backend"] = i.backend;
  d["path"] = i.path;
  d["name"] = i.name;
  return d;
}

// Registers a handle type as a Python class with `info`, `clock` and a repr
// "<name device-name>"; `info_dict` converts its DeviceInfo.
template <typename Handle>
void bind_device_handle(py::module_& m, const char* name, const char* doc,
                        py::dict (*info_dict)(const capture::DeviceInfo&)) {
  const std::string prefix = std::string("<") + name + " ";
  py::class_<Handle>(m, name, doc)
      .def_property_readonly("info", [info_dict](const Handle& h) { return info_dict(h.info); })
      .def_property_readonly("clock", [](const Handle& h) { return h.clock; })
      .def("__repr__", [prefix](const Handle& h) { return prefix + h.info.name + ">"; });
}

// Runs `enumerate` without the GIL: {'devices': [info dicts], 'message': str}.
template <typename EnumerateFn>
py::dict enumeration_dict(EnumerateFn enumerate, py::dict (*info_dict)(const capture::DeviceInfo&)) {
  capture::Enumeration e;
  {
    py::gil_scoped_release nogil;
    e = enumerate();
  }
  py::dict d;
  py::list devs;
  for (const auto& i : e.devices) devs.append(info_dict(i));
  d["devices"] = devs;
  d["message"] = e.message;
  return d;
}

// A replay source: an io.RawRecording, or a path read without the GIL (then
// `path` is set to it).
inline io::RawRecording recording_of(py::object source, std::string& path) {
  io::RawRecording rec;
  if (py::isinstance<py::str>(source)) {
    path = source.cast<std::string>();
    py::gil_scoped_release nogil;
    rec = io::read_raw_recording(path);
  } else {
    rec = source.cast<io::RawRecording>();
  }
  return rec;
}

// A replay device made by `make` (make_replay_device or make_midi_replay_device)
// from a recording or a path, on `clock` (None: the steady clock).
template <typename Handle, typename Make>
Handle replay_handle(Make make, py::object source, double speed, bool keep_times,
                     std::shared_ptr<capture::Clock> clock) {
  if (!clock) clock = capture::steady_clock();
  std::string path;
  io::RawRecording rec = recording_of(source, path);
  capture::ReplayOptions o;
  o.speed = speed;
  o.keep_times = keep_times;
  return make_handle<Handle>(make(std::move(rec), o, clock, path), clock);
}

// Waits without the GIL until the recorder's source ends or disconnects, at
// most timeout_s; true if it did.
template <typename RecorderT>
bool wait_until_stopped(RecorderT& r, double timeout_s) {
  py::gil_scoped_release nogil;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (r.running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return !r.running();
}

}  // namespace midimotion::python
