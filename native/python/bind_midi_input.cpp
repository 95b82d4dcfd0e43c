// Python bindings of MIDI input (capture/midi_input.h, capture/midi_recorder.h),
// added to midimotion._core.capture: MIDI devices (fake, replay, ALSA), the
// MidiRecorder thread and takes as io.Song. Conversion only; calls that wait
// release the GIL.
#include "bind_capture_util.h"
#include "midimotion/capture/midi_recorder.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace midimotion::capture;
using namespace convert;
using namespace pybind11::literals;

// Messages as a dict of numpy arrays: time_s, status, data1, data2.
py::dict messages_dict(const std::vector<MidiMessage>& m) {
  std::vector<double> t(m.size());
  std::vector<std::uint8_t> s(m.size()), a(m.size()), b(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    t[i] = m[i].time_s;
    s[i] = m[i].status;
    a[i] = m[i].data1;
    b[i] = m[i].data2;
  }
  py::dict d;
  d["time_s"] = to_numpy(t);
  d["status"] = to_numpy(s);
  d["data1"] = to_numpy(a);
  d["data2"] = to_numpy(b);
  return d;
}

MidiTakeOptions take_options(double begin_s, py::object end_s, double bpm, int tpq, int numerator, int denominator,
                             const std::string& name) {
  MidiTakeOptions o;
  o.begin_s = begin_s;
  o.end_s = number_or(end_s, 1e300);
  o.bpm = bpm;
  o.ticks_per_quarter = tpq;
  o.numerator = numerator;
  o.denominator = denominator;
  o.name = name;
  return o;
}

py::dict status_dict(const MidiRecorderStatus& s) {
  return py::dict("state"_a = s.state, "messages"_a = s.messages, "raw_bytes"_a = s.raw_bytes,
                  "realtime_bytes"_a = s.realtime_bytes, "sysex_messages"_a = s.sysex_messages,
                  "system_common"_a = s.system_common, "stray_bytes"_a = s.stray_bytes,
                  "last_time_s"_a = s.last_time_s, "message"_a = s.message,
                  "warnings"_a = warnings_to_python(s.warnings));
}

// The fake keyboard's options; script None: fake_midi_script().
FakeMidiOptions fake_options(py::object script, double jitter_s, std::uint64_t seed, bool running_status,
                             bool interleave_realtime, bool send_sysex, double disconnect_at_s, double duration_s,
                             bool realtime) {
  FakeMidiOptions o;
  o.script = script.is_none() ? fake_midi_script() : midi_messages_of(script.cast<py::dict>());
  o.jitter_s = jitter_s;
  o.seed = seed;
  o.running_status = running_status;
  o.interleave_realtime = interleave_realtime;
  o.send_sysex = send_sysex;
  o.disconnect_at_s = disconnect_at_s;
  o.duration_s = duration_s;
  o.realtime = realtime;
  return o;
}

// Decoding MIDI bytes and the fake keyboard.
void bind_midi_fakes(py::module_& m) {
  m.def("decode_midi", [](py::bytes data, double time_s) {
    const std::string bytes = data;
    MidiParserState s;
    std::vector<MidiMessage> out;
    decode_midi_bytes(s, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), time_s, out);
    return messages_dict(out);
  }, py::arg("data"), py::arg("time_s") = 0.0, "Channel messages of raw MIDI bytes (one stream, from scratch).");
  m.def("fake_midi_script", [](int notes, double step_s, double start_s, int channel) {
    return messages_dict(fake_midi_script(notes, step_s, start_s, channel));
  }, py::arg("notes") = 16, py::arg("step_s") = 0.25, py::arg("start_s") = 0.5, py::arg("channel") = 0,
     "A short scripted performance (messages dict, times in seconds from the fake's start).");

  m.def("midi_fake_device",
        [](py::object script, double jitter_s, std::uint64_t seed, bool running_status,
                       bool interleave_realtime, bool send_sysex, double disconnect_at_s, double duration_s,
                       bool realtime, std::shared_ptr<Clock> clock) {
          if (!clock) clock = steady_clock();
          const FakeMidiOptions o = fake_options(script, jitter_s, seed, running_status, interleave_realtime,
                                                 send_sysex, disconnect_at_s, duration_s, realtime);
          return make_handle<MidiDeviceHandle>(make_fake_midi_device(o, clock), clock);
        },
        py::arg("script") = py::none(), py::arg("jitter_s") = 0.0, py::arg("seed") = 1,
        py::arg("running_status") = true, py::arg("interleave_realtime") = true, py::arg("send_sysex") = true,
        py::arg("disconnect_at_s") = -1.0, py::arg("duration_s") = 0.0, py::arg("realtime") = true,
        py::arg("clock") = nullptr,
        "A fake keyboard playing `script` (a messages dict; None: fake_midi_script()) with jitter, running "
        "status, interleaved realtime bytes, a sysex and an optional disconnection.");
  m.def("fake_midi_arrivals",
        [](py::object script, double jitter_s, std::uint64_t seed) {
          const auto o = fake_options(script, jitter_s, seed, true, true, true, -1.0, 0.0, true);
          return to_numpy(fake_midi_arrivals(o));
        },
        py::arg("script") = py::none(), py::arg("jitter_s") = 0.0, py::arg("seed") = 1,
        "When each scripted message arrives (seconds after the fake's start).");
}

// MIDI inputs: replays, ALSA ports, and a take's song from messages.
void bind_midi_devices(py::module_& m) {
  m.def("midi_replay_device",
        [](py::object source, double speed, bool keep_times, std::shared_ptr<Clock> clock) {
          return replay_handle<MidiDeviceHandle>(make_midi_replay_device, source, speed, keep_times, clock);
        },
        py::arg("recording"), py::arg("speed") = 1.0, py::arg("keep_times") = false, py::arg("clock") = nullptr,
        "Plays a raw MIDI recording (an io.RawRecording or a path) back as if live.");
  m.def("open_midi", [](const std::string& port) {
    auto clock = steady_clock();
    std::unique_ptr<Device> d;
    {
      py::gil_scoped_release nogil;
      d = open_alsa_midi(port, clock);
    }
    return make_handle<MidiDeviceHandle>(std::move(d), clock);
  }, py::arg("port") = "", "Opens an ALSA sequencer input port ('client:port' or a name; empty: the first). "
                           "MidiMotionError (kind 'device') says what to check.");
  m.def("enumerate_midi", [] { return enumeration_dict(enumerate_midi_inputs, device_identity_dict); }, "MIDI inputs of the ALSA sequencer: {'devices': [info dicts], 'message': str}. Never raises.");
  m.def("alsa_midi_available", &alsa_midi_available);
  m.def("midi_song",
        [](const py::dict& messages, double begin_s, py::object end_s, double bpm, int tpq, int numerator,
           int denominator, const std::string& name) {
          const auto msgs = midi_messages_of(messages);
          const auto o = take_options(begin_s, end_s, bpm, tpq, numerator, denominator, name);
          py::gil_scoped_release nogil;
          return song_from_midi(msgs, o);
        },
        py::arg("messages"), py::arg("begin_s") = 0.0, py::arg("end_s") = py::none(), py::arg("bpm") = 120.0,
        py::arg("ticks_per_quarter") = 960, py::arg("numerator") = 4, py::arg("denominator") = 4,
        py::arg("name") = "Recorded MIDI",
        "An io.Song of timeline messages between begin_s (music time 0) and end_s, at the tempo `bpm`.");
}

void bind_midi_recorder(py::module_& m) {
  py::class_<MidiRecorder>(m, "MidiRecorder",
                           "Reads a MIDI device on its own thread; poll() hands over new messages without blocking.")
      .def(py::init([](MidiDeviceHandle& h, double read_timeout_s) {
             std::unique_ptr<Device> device = take_device(h, "a recorder");
             return std::make_unique<MidiRecorder>(std::move(device), h.clock, read_timeout_s);
           }),
           py::arg("device"), py::arg("read_timeout_s") = 0.02)
      .def_property_readonly("device_info", [](const MidiRecorder& r) { return device_identity_dict(r.device_info()); })
      .def("start", &MidiRecorder::start, py::call_guard<py::gil_scoped_release>())
      .def("stop", &MidiRecorder::stop, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("running", &MidiRecorder::running)
      .def("now", &MidiRecorder::now, "Seconds on the capture clock.")
      .def("anchor", [](MidiRecorder& r, double timeline_s, py::object clock_s) {
        if (clock_s.is_none()) r.anchor(timeline_s);
        else r.anchor_at(clock_s.cast<double>(), timeline_s);
      }, py::arg("timeline_s"), py::arg("clock_s") = py::none(),
         "Ties timeline time (the scene's playback seconds) to the clock now (or at clock_s).")
      .def("timeline_time", &MidiRecorder::timeline_time, py::arg("clock_s"))
      .def("poll", [](MidiRecorder& r) {
        std::vector<MidiMessage> m;
        r.poll(m);
        return messages_dict(m);
      }, "Messages that arrived since the last poll (clock times).")
      .def("clear", &MidiRecorder::clear, "Forget everything recorded (a new take); keeps reading.")
      .def("wait", &wait_until_stopped<MidiRecorder>, py::arg("timeout_s") = 10.0, "Waits until the source ends or disconnects; True if it did.")
      .def("status", [](const MidiRecorder& r) { return status_dict(r.status()); })
      .def("messages", [](const MidiRecorder& r, bool timeline) {
        return messages_dict(timeline ? r.timeline_messages() : r.messages());
      }, py::arg("timeline") = false, "Every message kept, with clock times (or timeline times).")
      .def("raw_recording", &MidiRecorder::raw_recording, py::call_guard<py::gil_scoped_release>())
      .def("take",
           [](const MidiRecorder& r, double begin_s, py::object end_s, double bpm, int tpq, int numerator,
              int denominator, const std::string& name) {
             const auto o = take_options(begin_s, end_s, bpm, tpq, numerator, denominator, name);
             py::gil_scoped_release nogil;
             return r.take(o);
           },
           py::arg("begin_s") = 0.0, py::arg("end_s") = py::none(), py::arg("bpm") = 120.0,
           py::arg("ticks_per_quarter") = 960, py::arg("numerator") = 4, py::arg("denominator") = 4,
           py::arg("name") = "Recorded MIDI",
           "The take between timeline times begin_s (music time 0) and end_s as an io.Song at `bpm`.");
}

}  // namespace

void bind_midi_input(py::module_& m) {
  bind_device_handle<MidiDeviceHandle>(m, "MidiDevice", "A MIDI input not yet started (give it to a MidiRecorder).",
                                       device_identity_dict);
  bind_midi_fakes(m);
  bind_midi_devices(m);
  bind_midi_recorder(m);
}

}  // namespace midimotion::python
