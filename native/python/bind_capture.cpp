// Python bindings of the native 'capture' module (submodule midimotion._core.capture):
// devices (fake, replay, Hydra, Polhemus), the Recorder thread, calibration
// and takes. Blocking calls release the GIL; the Recorder reads on its own thread.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_capture_util.h"
#include "midimotion/capture/calibration.h"
#include "midimotion/capture/open_tracker.h"
#include "midimotion/capture/raw_take.h"
#include "midimotion/capture/recorder.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace midimotion::capture;
using namespace convert;
using namespace pybind11::literals;

// A tracker's info: its identity plus serial number, rate, sensors and access.
py::dict info_dict(const DeviceInfo& i) {
  py::dict d = device_identity_dict(i);
  d["serial_number"] = i.serial_number;
  d["nominal_rate_hz"] = i.nominal_rate_hz;
  d["sensors"] = i.sensors;
  d["has_sequence"] = i.has_sequence;
  d["accessible"] = i.accessible;
  d["hint"] = i.hint;
  return d;
}

// Samples as a dict of numpy arrays (one bulk copy each).
py::dict samples_dict(const std::vector<Sample>& s) {
  const auto n = static_cast<py::ssize_t>(s.size());
  py::array_t<double> t(n), pos({n, py::ssize_t(3)}), quat({n, py::ssize_t(4)});
  py::array_t<int> sensor(n);
  py::array_t<std::int64_t> seq(n);
  py::array_t<std::uint8_t> status(n), buttons(n);
  double* pt = t.mutable_data();
  double* pp = pos.mutable_data();
  double* pq = quat.mutable_data();
  int* ps = sensor.mutable_data();
  std::int64_t* pn = seq.mutable_data();
  std::uint8_t* pst = status.mutable_data();
  std::uint8_t* pb = buttons.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Sample& x = s[static_cast<std::size_t>(i)];
    pt[i] = x.time_s;
    for (int k = 0; k < 3; ++k) pp[3 * i + k] = x.position[k];
    for (int k = 0; k < 4; ++k) pq[4 * i + k] = x.quat_wxyz[k];
    ps[i] = x.sensor;
    pn[i] = x.sequence;
    pst[i] = x.status;
    pb[i] = x.buttons;
  }
  py::dict d;
  d["time_s"] = t;
  d["sensor"] = sensor;
  d["position"] = pos;
  d["quat_wxyz"] = quat;
  d["sequence"] = seq;
  d["status"] = status;
  d["buttons"] = buttons;
  return d;
}

py::dict take_dict(const CapturedTake& t) {
  py::dict d;
  d["take"] = t.take;
  d["offset_s"] = t.offset_s;
  d["first_time_s"] = t.first_time_s;
  d["warnings"] = warnings_to_python(t.warnings);
  return d;
}

py::dict status_dict(const RecorderStatus& s) {
  return py::dict("state"_a = s.state, "samples"_a = s.samples, "samples_per_sensor"_a = s.samples_per_sensor,
                  "dropped"_a = s.dropped, "duplicates"_a = s.duplicates, "live_overruns"_a = s.live_overruns,
                  "raw_bytes"_a = s.raw_bytes, "first_time_s"_a = s.first_time_s, "last_time_s"_a = s.last_time_s,
                  "measured_rate_hz"_a = s.measured_rate_hz, "message"_a = s.message,
                  "warnings"_a = warnings_to_python(s.warnings));
}

// One row per sensor of (x, y, z).
core::RowMatrix rows_of(const std::vector<core::Vec3>& points) {
  core::RowMatrix out(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

core::Vec3 row3(const core::RowMatrix& m, Eigen::Index r, const char* field) {
  if (m.cols() != 3 || m.rows() <= r) {
    core::Location where;
    where.field = field;
    throw core::Error(core::ErrorKind::kInvalidArgument, "expected a (2, 3) array: one row per hand", where);
  }
  return m.row(r).transpose();
}

void bind_clocks(py::module_& m) {
  py::class_<Clock, std::shared_ptr<Clock>>(m, "Clock", "A capture clock (seconds).")
      .def("now", &Clock::now)
      .def("sleep_until", &Clock::sleep_until, py::call_guard<py::gil_scoped_release>());
  py::class_<SimulatedClock, Clock, std::shared_ptr<SimulatedClock>>(
      m, "SimulatedClock", "A clock that moves only when slept on: tests run long takes instantly.")
      .def(py::init<double>(), py::arg("start_s") = 0.0)
      .def("advance", &SimulatedClock::advance, py::arg("dt"));
  m.def("steady_clock", &steady_clock, "The monotonic clock live capture uses.");
}

// Trackers: what is connected, the fake performer, replays and real devices.
void bind_tracker_devices(py::module_& m) {
  bind_device_handle<DeviceHandle>(m, "Device", "A capture device not yet started (give it to a Recorder).",
                                   info_dict);

  m.def("enumerate", [] { return enumeration_dict(enumerate_devices, info_dict); }, "What is connected: {'devices': [info dicts], 'message': str}. Never raises.");
  m.def("hidapi_available", &hidapi_available);

  m.def("fake_device",
        [](const std::string& layout, double rate_hz, double duration_s, double shoulders_s, double rest_s,
           std::vector<std::int64_t> skip_frames, std::vector<std::int64_t> duplicate_frames,
           double disconnect_at_s, std::size_t chunk_bytes, bool realtime, std::shared_ptr<Clock> clock) {
          FakeOptions o;
          o.layout = layout;
          o.rate_hz = rate_hz;
          o.duration_s = duration_s;
          o.shoulders_s = shoulders_s;
          o.rest_s = rest_s;
          o.skip_frames = std::move(skip_frames);
          o.duplicate_frames = std::move(duplicate_frames);
          o.disconnect_at_s = disconnect_at_s;
          o.chunk_bytes = chunk_bytes;
          o.realtime = realtime;
          if (!clock) clock = steady_clock();
          return make_handle<DeviceHandle>(make_fake_device(o, clock), clock);
        },
        py::arg("layout") = "hydra", py::arg("rate_hz") = 240.0, py::arg("duration_s") = 0.0,
        py::arg("shoulders_s") = 1.0, py::arg("rest_s") = 1.0, py::arg("skip_frames") = std::vector<std::int64_t>{},
        py::arg("duplicate_frames") = std::vector<std::int64_t>{}, py::arg("disconnect_at_s") = -1.0,
        py::arg("chunk_bytes") = 0, py::arg("realtime") = true, py::arg("clock") = nullptr,
        "A synthetic performer (hands on the shoulders for shoulders_s, arms at rest for rest_s, then "
        "dancing) sent in a real device's byte layout, with optional lost, repeated frames and a "
        "disconnection.");
  m.def("fake_truth", [](const std::string& layout, double shoulders_s, double rest_s, int sensor,
                         py::array_t<double, py::array::c_style | py::array::forcecast> times) {
    FakeOptions o;
    o.layout = layout;
    o.shoulders_s = shoulders_s;
    o.rest_s = rest_s;
    return fake_truth_positions(o, sensor, from_numpy<double>(times, "times"));
  }, py::arg("layout") = "hydra", py::arg("shoulders_s") = 1.0, py::arg("rest_s") = 1.0, py::arg("sensor") = 0,
     py::arg("times") = py::array_t<double>(), "Exact tracker-frame positions of the fake performer's sensor.");
  m.def("replay_device",
        [](py::object source, double speed, bool keep_times, std::shared_ptr<Clock> clock) {
          return replay_handle<DeviceHandle>(make_replay_device, source, speed, keep_times, clock);
        },
        py::arg("recording"), py::arg("speed") = 1.0, py::arg("keep_times") = false, py::arg("clock") = nullptr,
        "Plays a raw recording (an io.RawRecording or a path) back as if live.");
  m.def("open_device",
        [](const std::string& kind, const std::string& path, int baud, int sensors) {
          auto clock = steady_clock();
          std::unique_ptr<Device> d;
          {
            py::gil_scoped_release nogil;
            SerialOptions o;
            o.baud = baud;
            o.sensors = sensors;
            d = open_tracker(kind, path, o, clock);
          }
          return make_handle<DeviceHandle>(std::move(d), clock);
        },
        py::arg("kind"), py::arg("path") = "", py::arg("baud") = 115200, py::arg("sensors") = 2,
        "Opens a real tracker. MidiMotionError (kind 'device') says what to check.");
}

void bind_calibration(py::module_& m) {
  m.def("calibrate",
        [](const core::RowMatrix& shoulders, const core::RowMatrix& rest, int left_sensor) {
          return calibrate(row3(shoulders, 0, "shoulders"), row3(shoulders, 1, "shoulders"),
                           row3(rest, 0, "rest"), row3(rest, 1, "rest"), left_sensor);
        },
        py::arg("shoulders"), py::arg("rest"), py::arg("left_sensor") = 0,
        "Body frame from the mean sensor positions (rows: left hand, right hand) with the hands on the "
        "shoulders and with the arms hanging at rest.");
  m.def("to_body", [](const io::TrackerCalibration& c, const core::RowMatrix& points) {
    return points_to_body(c, points);
  }, py::arg("calibration"), py::arg("points"));
}

// Raw recordings decoded offline, and their takes.
void bind_raw_decoding(py::module_& m) {
  m.def("decode_raw_recording", [](const io::RawRecording& rec) {
    core::Warnings w;
    std::vector<Sample> s;
    {
      py::gil_scoped_release nogil;
      s = decode_raw_recording(rec, &w);
    }
    return py::make_tuple(samples_dict(s), warnings_to_python(w));
  }, py::arg("recording"), "Decodes every byte of a recording: (samples dict, warnings).");
  m.def("take_from_raw", [](const io::RawRecording& rec, double fps, py::object music_start_time,
                            py::object begin, py::object end) {
    RawTakeSpan span;
    if (!music_start_time.is_none()) span.music_start_s = music_start_time.cast<double>();
    if (!begin.is_none()) span.begin_s = begin.cast<double>();
    if (!end.is_none()) span.end_s = end.cast<double>();
    CapturedTake t;
    {
      py::gil_scoped_release nogil;
      t = take_from_raw_recording(rec, fps, span);
    }
    return take_dict(t);
  }, py::arg("recording"), py::arg("fps") = 60.0, py::arg("music_start_time") = py::none(),
     py::arg("begin") = py::none(), py::arg("end") = py::none(),
     "The take of a raw recording: {'take', 'offset_s', 'first_time_s', 'warnings'}. The music start, "
     "begin and end default to the recording's metadata 'music_start_s', 'take_start_s' and "
     "'take_end_s' (else: its first sample, the whole recording).");
}

// The Recorder's thread: start, stop, polling and its status.
void bind_recorder(py::module_& m) {
  py::class_<Recorder>(m, "Recorder",
                       "Reads a device on its own thread; poll() drains new samples without blocking.")
      .def(py::init([](DeviceHandle& h, std::size_t ring_capacity, double read_timeout_s, bool keep_raw,
                       double max_duration_s) {
             std::unique_ptr<Device> device = take_device(h, "a Recorder");
             RecorderOptions o;
             o.ring_capacity = ring_capacity;
             o.read_timeout_s = read_timeout_s;
             o.keep_raw = keep_raw;
             o.max_duration_s = max_duration_s;
             return std::make_unique<Recorder>(std::move(device), h.clock, o);
           }),
           py::arg("device"), py::arg("ring_capacity") = 1 << 14, py::arg("read_timeout_s") = 0.02,
           py::arg("keep_raw") = true, py::arg("max_duration_s") = core::kMaxDurationS)
      .def_property_readonly("device_info", [](const Recorder& r) { return info_dict(r.device_info()); })
      .def("start", &Recorder::start, py::call_guard<py::gil_scoped_release>())
      .def("stop", &Recorder::stop, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("running", &Recorder::running)
      .def("now", &Recorder::now, "Seconds on the capture clock (stamp the music start with this).")
      .def("poll", [](Recorder& r, long max) {
        std::vector<Sample> s;
        r.poll(s, max < 0 ? static_cast<std::size_t>(-1) : static_cast<std::size_t>(max));
        return samples_dict(s);
      }, py::arg("max") = -1, "New samples since the last poll, as numpy arrays.")
      .def("wait", &wait_until_stopped<Recorder>, py::arg("timeout_s") = 10.0, "Waits until the source ends or disconnects; True if it did.")
      .def("status", [](const Recorder& r) { return status_dict(r.status()); })
      .def("clear", &Recorder::clear, "Forget the history (start of a new take); keeps reading.")
      .def("forget_older_than", &Recorder::forget_older_than, py::arg("seconds"),
           "Forget the history older than this many seconds before the newest sample.")
      .def("recent_mean", [](const Recorder& r, double seconds) { return rows_of(r.recent_mean(seconds)); },
           py::arg("seconds") = 0.5, "Mean tracker-frame position of each sensor over the last seconds.")
      .def_property("calibration", &Recorder::calibration, &Recorder::set_calibration)
      .def("samples", [](const Recorder& r) { return samples_dict(r.samples()); })
      .def("raw_recording", &Recorder::raw_recording, py::call_guard<py::gil_scoped_release>())
      .def("take", [](const Recorder& r, double fps, double music_start_time, py::object begin, py::object end) {
        const double b = number_or(begin, -1e300), e = number_or(end, 1e300);
        py::gil_scoped_release nogil;
        return r.take(fps, music_start_time, b, e).take;
      }, py::arg("fps"), py::arg("music_start_time"), py::arg("begin") = py::none(), py::arg("end") = py::none(),
         "The take resampled at fps in the body frame (see take_info for its offset).")
      .def("take_info", [](const Recorder& r, double fps, double music_start_time, py::object begin,
                           py::object end, bool with_raw) {
        const double b = number_or(begin, -1e300), e = number_or(end, 1e300);
        CapturedTake t;
        io::RawRecording raw;
        {
          py::gil_scoped_release nogil;
          t = r.take(fps, music_start_time, b, e, with_raw ? &raw : nullptr);
        }
        py::dict d = take_dict(t);
        if (with_raw) d["raw"] = raw;
        return d;
      }, py::arg("fps"), py::arg("music_start_time"), py::arg("begin") = py::none(), py::arg("end") = py::none(),
         py::arg("with_raw") = false,
         "{'take', 'offset_s' (music start in take time), 'first_time_s', 'warnings'}; with_raw: also 'raw', "
         "the raw recording copied at the same instant (its replay gives the same take).");
}

}  // namespace

void bind_capture(py::module_& m) {
  bind_clocks(m);
  bind_tracker_devices(m);
  bind_calibration(m);
  bind_raw_decoding(m);
  bind_recorder(m);
}

}  // namespace midimotion::python
