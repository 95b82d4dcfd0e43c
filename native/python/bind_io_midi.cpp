// Python bindings of the io module's MIDI part: read_midi / parse_midi /
// write_midi / encode_midi and the Song and Track classes. Notes and
// controller events cross as numpy arrays (no per-note Python objects),
// except in Song.summary(notes=True), which builds the JSON-ready form the
// command line prints.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bind_util.h"
#include "midimotion/io/smf.h"
#include "midimotion/io/song_edit.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;
using namespace pybind11::literals;
using io::Song;
using io::Track;

py::dict channel_events_dict(const io::ChannelEventArrays& e, const char* key_name, bool with_key) {
  py::dict d;
  d["tick"] = to_numpy(e.tick);
  d["time_s"] = to_numpy(e.time_s);
  d["channel"] = to_numpy(e.channel);
  if (with_key) d[key_name] = to_numpy(e.key);
  d["value"] = to_numpy(e.value);
  return d;
}

py::dict controllers_dict(const io::ControllerArrays& c) {
  py::dict d;
  d["tick"] = to_numpy(c.tick);
  d["time_s"] = to_numpy(c.time_s);
  d["channel"] = to_numpy(c.channel);
  d["controller"] = to_numpy(c.controller);
  d["value"] = to_numpy(c.value);
  return d;
}

py::dict tempo_dict(const io::TempoChange& t) {
  return py::dict("tick"_a = t.tick, "time_s"_a = t.time_s, "us_per_quarter"_a = t.us_per_quarter,
                  "bpm"_a = t.bpm(), "track"_a = t.track);
}

py::dict time_signature_dict(const io::TimeSignature& t) {
  return py::dict("tick"_a = t.tick, "time_s"_a = t.time_s, "numerator"_a = t.numerator,
                  "denominator"_a = t.denominator, "clocks_per_click"_a = t.clocks_per_click,
                  "thirty_seconds_per_quarter"_a = t.thirty_seconds_per_quarter, "track"_a = t.track);
}

py::dict key_signature_dict(const io::KeySignature& k) {
  return py::dict("tick"_a = k.tick, "time_s"_a = k.time_s, "sharps"_a = k.sharps, "minor"_a = k.minor,
                  "track"_a = k.track);
}

py::list tempo_list(const Song& s) { return list_of(s.tempo_map, tempo_dict); }
py::list time_signature_list(const Song& s) { return list_of(s.time_signatures, time_signature_dict); }
py::list key_signature_list(const Song& s) { return list_of(s.key_signatures, key_signature_dict); }

// Text meta events as str when they are valid UTF-8, else as Latin-1 (every
// byte a character), so old files with 8-bit text never fail to list.
py::str text_of(const std::string& s) {
  PyObject* u = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "strict");
  if (!u) {
    PyErr_Clear();
    u = PyUnicode_DecodeLatin1(s.data(), static_cast<Py_ssize_t>(s.size()), nullptr);
    if (!u) throw py::error_already_set();
  }
  return py::reinterpret_steal<py::str>(u);
}

py::dict track_summary(const Track& t, std::size_t index, bool with_notes) {
  py::dict d;
  d["index"] = index;
  d["name"] = text_of(t.name);
  d["program"] = t.first_program();
  d["programs"] = t.programs;
  d["channels"] = t.channels;
  d["note_count"] = t.notes.size();
  if (t.notes.empty()) {
    d["pitch_min"] = py::none();
    d["pitch_max"] = py::none();
    d["first_onset_s"] = py::none();
    d["last_offset_s"] = py::none();
  } else {
    const auto mm = std::minmax_element(t.notes.pitch.begin(), t.notes.pitch.end());
    d["pitch_min"] = int(*mm.first);
    d["pitch_max"] = int(*mm.second);
    d["first_onset_s"] = t.notes.onset_s.front();
    d["last_offset_s"] = *std::max_element(t.notes.offset_s.begin(), t.notes.offset_s.end());
  }
  d["controller_count"] = t.controllers.size();
  d["end_s"] = t.end_s;
  if (with_notes) {
    py::list notes;
    const auto& n = t.notes;
    for (std::size_t i = 0; i < n.size(); ++i) {
      py::dict e;
      e["onset_s"] = n.onset_s[i];
      e["offset_s"] = n.offset_s[i];
      e["pitch"] = int(n.pitch[i]);
      e["velocity"] = int(n.velocity[i]);
      e["channel"] = int(n.channel[i]);
      notes.append(e);
    }
    d["notes"] = notes;
  }
  return d;
}

py::dict division_dict(const io::Division& v) {
  py::dict d;
  d["smpte"] = v.smpte;
  d["ticks_per_quarter"] = v.ticks_per_quarter;
  d["smpte_format"] = v.smpte_format;
  d["ticks_per_frame"] = v.ticks_per_frame;
  d["frames_per_second"] = v.frames_per_second();
  return d;
}

py::dict song_summary(const Song& s, bool with_notes) {
  py::dict d;
  d["path"] = s.path;
  d["format"] = s.format;
  d["rmid"] = s.rmid;
  d["division"] = division_dict(s.division);
  d["duration_s"] = s.duration_s;
  d["note_count"] = s.note_count();
  py::list tracks;
  for (std::size_t i = 0; i < s.tracks.size(); ++i) tracks.append(track_summary(s.tracks[i], i, with_notes));
  d["tracks"] = tracks;
  d["tempo_map"] = tempo_list(s);
  d["time_signatures"] = time_signature_list(s);
  d["key_signatures"] = key_signature_list(s);
  d["warnings"] = warnings_to_python(s.warnings);
  return d;
}

Song parse_buffer(py::buffer data, const std::string& name, bool strict) {
  py::buffer_info info = data.request();
  if (info.ndim > 1 || (info.ndim == 1 && info.itemsize != 1 && info.size > 0)) {
    core::Location where;
    where.field = "data";
    throw core::Error(core::ErrorKind::kInvalidArgument, "expected bytes (a 1-D buffer of bytes)", where);
  }
  const auto* ptr = static_cast<const std::uint8_t*>(info.ptr);
  const auto size = static_cast<std::size_t>(info.size) * static_cast<std::size_t>(info.itemsize);
  io::ReadOptions options;
  options.strict = strict;
  py::gil_scoped_release release;
  return io::parse_smf(ptr, size, name, options);
}

py::dict text_dict(const io::TextEvent& e) {
  return py::dict("tick"_a = e.tick, "time_s"_a = e.time_s, "type"_a = e.type, "text"_a = text_of(e.text),
                  "raw"_a = to_bytes(e.text));
}

py::dict sysex_dict(const io::SysexEvent& e) {
  return py::dict("tick"_a = e.tick, "time_s"_a = e.time_s, "escape"_a = e.escape, "data"_a = to_bytes(e.data));
}

void bind_track(py::module_& m) {
  py::class_<Track>(m, "Track", "One MTrk chunk of a MIDI file: name, programs, channels, notes, controllers.")
      .def(py::init([](const std::string& name, py::object notes, int program) {
             Track t;
             t.name = name;
             if (!notes.is_none()) t.notes = notes.cast<core::NoteArrays>();
             if (program >= 0) t.programs = {program};
             return t;
           }),
           py::arg("name") = "", py::arg("notes") = py::none(), py::arg("program") = -1,
           "A track built from parts (for writing); program -1 writes no program change.")
      .def_property(
          "name", [](const Track& t) { return text_of(t.name); },
          [](Track& t, const std::string& name) { t.name = name; },
          "The track name (UTF-8, or Latin-1 when the bytes are not UTF-8; name_bytes has them as stored).")
      .def_property_readonly("name_bytes", [](const Track& t) { return to_bytes(t.name); })
      .def_property(
          "notes", [](Track& t) -> core::NoteArrays& { return t.notes; },
          &io::replace_notes,
          py::return_value_policy::reference_internal,
          "NoteArrays (numpy onset_s, offset_s, pitch, velocity, channel), sorted by onset then pitch.")
      .def_property(
          "program", &Track::first_program,
          &io::set_program,
          "The first program change (General MIDI program 0..127), or 0.")
      .def_readonly("programs", &Track::programs)
      .def_readonly("channels", &Track::channels)
      .def_property_readonly("note_on_tick", [](const Track& t) { return to_numpy(t.note_on_tick); })
      .def_property_readonly("note_off_tick", [](const Track& t) { return to_numpy(t.note_off_tick); })
      .def_property_readonly("controllers", [](const Track& t) { return controllers_dict(t.controllers); },
                             "Control changes: dict of numpy arrays tick, time_s, channel, controller, value.")
      .def(
          "controller_events",
          [](const Track& t, int number) { return controllers_dict(io::controller_events(t, number)); },
          py::arg("number"), "The events of one controller (64 = sustain pedal) as numpy arrays.")
      .def_property_readonly("program_changes",
                             [](const Track& t) { return channel_events_dict(t.program_changes, "program", false); })
      .def_property_readonly("pitch_bends",
                             [](const Track& t) { return channel_events_dict(t.pitch_bends, "key", false); })
      .def_property_readonly("channel_pressure",
                             [](const Track& t) { return channel_events_dict(t.channel_pressure, "key", false); })
      .def_property_readonly("poly_aftertouch",
                             [](const Track& t) { return channel_events_dict(t.poly_aftertouch, "pitch", true); })
      .def_property_readonly("texts", [](const Track& t) { return list_of(t.texts, text_dict); })
      .def_property_readonly("sysex", [](const Track& t) { return list_of(t.sysex, sysex_dict); })
      .def_readonly("end_tick", &Track::end_tick)
      .def_readonly("end_s", &Track::end_s)
      .def("summary", [](const Track& t, bool notes) { return track_summary(t, 0, notes); },
           py::arg("notes") = false)
      .def("__len__", [](const Track& t) { return t.notes.size(); })
      .def("__repr__", [](const Track& t) {
        return py::str("<midimotion Track '{}': {} notes>").format(text_of(t.name), t.notes.size());
      });
}

void bind_song(py::module_& m) {

  py::class_<Song>(m, "Song", "A MIDI file: tracks, tempo map, signatures and the warnings of reading it.")
      .def(py::init([](int ticks_per_quarter, int format) {
             Song s;
             s.path = "<memory>";
             s.format = format;
             s.division.ticks_per_quarter = ticks_per_quarter;
             return s;
           }),
           py::arg("ticks_per_quarter") = 480, py::arg("format") = 1, "An empty song (for writing).")
      .def_readonly("path", &Song::path)
      .def_readonly("format", &Song::format)
      .def_readonly("header_tracks", &Song::header_tracks)
      .def_readonly("rmid", &Song::rmid)
      .def_property_readonly("division", [](const Song& s) { return division_dict(s.division); })
      .def_property_readonly("ticks_per_quarter", [](const Song& s) { return s.division.ticks_per_quarter; })
      .def_property_readonly("tracks",
                             [](py::object self) {
                               Song& s = self.cast<Song&>();
                               py::list out;
                               for (auto& t : s.tracks)
                                 out.append(py::cast(&t, py::return_value_policy::reference_internal, self));
                               return out;
                             },
                             "Every MTrk chunk in file order (a conductor track included).")
      .def(
          "add_track",
          [](py::object self, const Track& track) {
            Song& s = self.cast<Song&>();
            s.tracks.push_back(track);
            return py::cast(&s.tracks.back(), py::return_value_policy::reference_internal, self);
          },
          py::arg("track"), "Appends a copy of `track`; returns the song's own copy.")
      .def(
          "add_tempo",
          &io::add_tempo,
          py::arg("bpm"), py::arg("tick") = 0)
      .def(
          "add_time_signature",
          &io::add_time_signature,
          py::arg("numerator") = 4, py::arg("denominator") = 4, py::arg("tick") = 0)
      .def_property_readonly("tempo_map", &tempo_list,
                             "List of dicts tick, time_s, us_per_quarter, bpm, track (every tempo event).")
      .def_property_readonly("time_signatures", &time_signature_list)
      .def_property_readonly("key_signatures", &key_signature_list)
      .def_property_readonly("warnings", [](const Song& s) { return warnings_to_python(s.warnings); })
      .def_readonly("duration_s", &Song::duration_s)
      .def_property_readonly("note_count", &Song::note_count)
      .def("seconds_at", &Song::seconds_at, py::arg("tick"), py::arg("track") = 0)
      .def("tick_at", &Song::tick_at, py::arg("seconds"), py::arg("track") = 0)
      .def("summary", &song_summary, py::arg("notes") = false,
           "A JSON-ready dict (what `midimotion midi --json` prints; notes listed when notes=True).")
      .def("__len__", [](const Song& s) { return s.tracks.size(); })
      .def("__repr__", [](const Song& s) {
        return "<midimotion Song '" + s.path + "': format " + std::to_string(s.format) + ", " +
               std::to_string(s.tracks.size()) + " tracks, " + std::to_string(s.note_count()) + " notes>";
      });
}

void bind_midi_files(py::module_& m) {

  m.def(
      "read_midi",
      [](const std::string& path, bool strict) {
        io::ReadOptions options;
        options.strict = strict;
        py::gil_scoped_release release;
        return io::read_smf(path, options);
      },
      py::arg("path"), py::arg("strict") = false,
      "Reads a Standard MIDI File (types 0, 1, 2; RIFF RMID too). Raises MidiMotionError (kind "
      "not_format, corrupt or io, with path and byte_offset); recoverable corruption is listed in "
      "Song.warnings unless strict.");
  m.def("parse_midi", &parse_buffer, py::arg("data"), py::arg("name") = "<memory>", py::arg("strict") = false,
        "Parses MIDI bytes in memory (see read_midi); `name` stands for the path in messages.");
  m.def(
      "encode_midi",
      [](const Song& s) {
        std::vector<std::uint8_t> bytes;
        {
          py::gil_scoped_release release;
          bytes = io::encode_smf(s);
        }
        return to_bytes(bytes);
      },
      py::arg("song"), "The bytes of a type 1 MIDI file holding the song.");
  m.def(
      "write_midi",
      [](const Song& s, const std::string& path) {
        py::gil_scoped_release release;
        io::write_smf(s, path);
      },
      py::arg("song"), py::arg("path"), "Writes the song as a type 1 MIDI file (atomically).");
}

}  // namespace

void bind_io_midi(py::module_& m) {
  bind_track(m);
  bind_song(m);
  bind_midi_files(m);
}

}  // namespace midimotion::python
