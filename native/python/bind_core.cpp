// Python bindings of the native 'core' module: the error type, warnings,
// takes, note arrays and the seeded RNG. Defined at the top of _core.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bind_util.h"
#include "midimotion/core/columns.h"
#include "midimotion/core/error.h"
#include "midimotion/core/file_io.h"
#include "midimotion/core/limits.h"
#include "midimotion/core/params.h"
#include "midimotion/core/rng.h"
#include "midimotion/core/types.h"

namespace py = pybind11;

namespace midimotion::python {

py::list warnings_to_python(const core::Warnings& warnings) {
  py::list out;
  for (const auto& w : warnings) {
    py::dict d;
    d["message"] = w.message;
    d["path"] = w.where.path;
    d["byte_offset"] = w.where.byte_offset;
    d["line"] = w.where.line;
    d["field"] = w.where.field;
    d["text"] = w.describe();
    out.append(d);
  }
  return out;
}

namespace {

using namespace convert;
using Ints = py::array_t<int, py::array::c_style | py::array::forcecast>;

// Translates core::Error into MidiMotionError(ValueError) with attributes
// kind, message, path, byte_offset, line, field. str(e) is "<where>: <message>".
void bind_error(py::module_& m) {
  static py::exception<core::Error> error_type(m, "MidiMotionError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::Error& e) {
      py::object inst = py::reinterpret_borrow<py::object>(error_type.ptr())(py::str(e.what()));
      inst.attr("kind") = core::error_kind_name(e.kind());
      inst.attr("message") = e.message();
      inst.attr("path") = e.where().path;
      inst.attr("byte_offset") = e.where().byte_offset;
      inst.attr("line") = e.where().line;
      inst.attr("field") = e.where().field;
      PyErr_SetObject(error_type.ptr(), inst.ptr());
    }
  });
}

// Sets one field of a parameter struct; throws InvalidArgument naming it when
// it is unknown or the value has the wrong type.
template <class P>
void set_param(P& p, const std::string& key, py::handle value) {
  switch (assign_field(p, key, value)) {
    case Assigned::kDone:
      return;
    case Assigned::kWrongType:
      bad(key, std::string("has the wrong type: ") + py::str(value.get_type()).cast<std::string>());
    case Assigned::kUnknownField:
      bad(key, "is not a parameter of this stage");
  }
}

// The value of the field named `key`; AttributeError when there is none.
template <class P>
py::object get_param(P& p, const std::string& key) {
  py::object out;
  p.visit([&](const char* field, auto& value) {
    if (key == field) out = py::cast(value);
  });
  if (!out) throw py::attribute_error(key);
  return out;
}

// A parameter struct from keyword arguments or a dict, unknown keys refused.
template <class P, class Items>
P params_from_items(const Items& items) {
  P p;
  for (auto item : items) set_param(p, py::cast<std::string>(item.first), item.second);
  return p;
}

// Every field's value as a double, in visit() order (for ==).
template <class P>
std::vector<double> param_values(P& p) {
  std::vector<double> v;
  p.visit([&](const char*, auto& x) { v.push_back(static_cast<double>(x)); });
  return v;
}

// "Name(field=value, ...)".
template <class P>
std::string params_repr(P& p, const char* name) {
  std::string out = std::string(name) + "(";
  bool first = true;
  p.visit([&](const char* field, auto& value) {
    out += (first ? "" : ", ") + std::string(field) + "=" + py::repr(py::cast(value)).template cast<std::string>();
    first = false;
  });
  return out + ")";
}

// Binds a parameter struct generically through its visit(): one read-write
// property per field, to_dict(), from_dict() (unknown keys refused), fields(),
// validate() and keyword construction P(field=value, ...).
template <class P>
void bind_params(py::module_& m, const char* name, const char* doc) {
  py::class_<P> cls(m, name, doc);
  cls.def(py::init([](py::kwargs kwargs) { return params_from_items<P>(kwargs); }))
      .def("validate", &P::validate)
      .def("to_dict", [](P& p) { return fields_dict(p); })
      .def_static("from_dict", [](const py::dict& d) { return params_from_items<P>(d); })
      .def_static("fields", []() {
        py::list names;
        P p;
        p.visit([&](const char* field, auto&) { names.append(field); });
        return names;
      })
      .def("__eq__", [](P& a, P& b) { return param_values(a) == param_values(b); })
      .def("__repr__", [name](P& p) { return params_repr(p, name); });
  P probe;
  probe.visit([&](const char* field, auto&) {
    const std::string key = field;
    cls.def_property(
        field, [key](P& p) { return get_param(p, key); }, [key](P& p, py::handle v) { set_param(p, key, v); });
  });
}

void bind_take(py::module_& m) {
  py::class_<core::Take>(m, "Take",
                         "Hand positions per frame in the body frame (SPEC 1.2), metres.")
      .def(py::init<>())
      .def(py::init([](double fps, core::Positions left, core::Positions right,
                       double left_arm_length, double right_arm_length, std::string source,
                       double start_s) {
             core::Take t;
             t.fps = fps;
             t.left = std::move(left);
             t.right = std::move(right);
             t.left_arm_length = left_arm_length;
             t.right_arm_length = right_arm_length;
             t.source = std::move(source);
             t.start_s = start_s;
             t.validate();
             return t;
           }),
           py::arg("fps"), py::arg("left"), py::arg("right"), py::arg("left_arm_length") = 0.0,
           py::arg("right_arm_length") = 0.0, py::arg("source") = "", py::arg("start_s") = 0.0)
      .def_readwrite("fps", &core::Take::fps)
      .def_readwrite("start_s", &core::Take::start_s)
      .def_readwrite("left", &core::Take::left)
      .def_readwrite("right", &core::Take::right)
      .def_readwrite("left_arm_length", &core::Take::left_arm_length)
      .def_readwrite("right_arm_length", &core::Take::right_arm_length)
      .def_readwrite("source", &core::Take::source)
      .def_property_readonly("frames", &core::Take::frames)
      .def_property_readonly("duration_s", &core::Take::duration_s)
      .def("validate", &core::Take::validate)
      .def("__repr__", [](const core::Take& t) {
        return "<Take " + std::to_string(t.frames()) + " frames at " + std::to_string(t.fps) +
               " fps from '" + t.source + "'>";
      });
}

void bind_meter(py::module_& m) {
  py::class_<core::Meter>(m, "Meter",
                          "A track's beat grid: beat times (seconds), each beat's place in its bar "
                          "(0 = downbeat) and its bar's beat count (core/meter.h).")
      .def(py::init<>())
      .def(py::init([](const Array& beat_s, const Ints& beat_in_bar, const Ints& beats_in_bar) {
             const auto t = from_numpy<double>(beat_s, "beat_s");
             const auto b = from_numpy<int>(beat_in_bar, "beat_in_bar");
             const auto n = from_numpy<int>(beats_in_bar, "beats_in_bar");
             return core::meter_from_columns(t, b, n);
           }),
           py::arg("beat_s"), py::arg("beat_in_bar"), py::arg("beats_in_bar"))
      .def_property_readonly("beat_s", [](const core::Meter& g) { return to_numpy(g.beat_s); })
      .def_property_readonly("beat_in_bar", [](const core::Meter& g) { return to_numpy(g.beat_in_bar); })
      .def_property_readonly("beats_in_bar", [](const core::Meter& g) { return to_numpy(g.beats_in_bar); })
      .def("shifted", &core::Meter::shifted, py::arg("start_s"),
           "The same grid with every beat moved by -start_s (for an excerpt starting at start_s).")
      .def("__len__", &core::Meter::size);
}

void bind_pedal(py::module_& m) {
  py::class_<core::Pedal>(m, "Pedal",
                          "The sustain pedal as the intervals it is held, [down_s[k], up_s[k]) seconds "
                          "(core/pedal.h).")
      .def(py::init<>())
      .def(py::init([](const Array& down_s, const Array& up_s) {
             core::Pedal p;
             p.down_s = from_numpy<double>(down_s, "down_s");
             p.up_s = from_numpy<double>(up_s, "up_s");
             p.validate("pedal");
             return p;
           }),
           py::arg("down_s"), py::arg("up_s"))
      .def_property_readonly("down_s", [](const core::Pedal& p) { return to_numpy(p.down_s); })
      .def_property_readonly("up_s", [](const core::Pedal& p) { return to_numpy(p.up_s); })
      .def("shifted", &core::Pedal::shifted, py::arg("start_s"),
           "The same intervals moved by -start_s (for an excerpt starting at start_s).")
      .def("held_at", &core::Pedal::held_at, py::arg("t_s"))
      .def("__len__", &core::Pedal::size);
}

void bind_note_arrays(py::module_& m) {
  py::class_<core::NoteArrays>(m, "NoteArrays",
                               "Notes of one track as parallel arrays (times in seconds).")
      .def(py::init<>())
      .def(py::init([](const Array& onset_s, const Array& offset_s, const Ints& pitch, const Ints& velocity,
                       py::object channel) {
             const auto on = from_numpy<double>(onset_s, "onset_s");
             const auto off = from_numpy<double>(offset_s, "offset_s");
             const auto p = from_numpy<int>(pitch, "pitch");
             const auto v = from_numpy<int>(velocity, "velocity");
             const auto c = channel.is_none() ? std::vector<int>(on.size(), 0)
                                              : from_numpy<int>(channel.cast<Ints>(), "channel");
             return core::notes_from_columns(on, off, p, v, c);
           }),
           py::arg("onset_s"), py::arg("offset_s"), py::arg("pitch"), py::arg("velocity"),
           py::arg("channel") = py::none())
      .def_property_readonly("onset_s", [](const core::NoteArrays& n) { return to_numpy(n.onset_s); })
      .def_property_readonly("offset_s", [](const core::NoteArrays& n) { return to_numpy(n.offset_s); })
      .def_property_readonly("pitch", [](const core::NoteArrays& n) { return to_numpy(n.pitch); })
      .def_property_readonly("velocity", [](const core::NoteArrays& n) { return to_numpy(n.velocity); })
      .def_property_readonly("channel", [](const core::NoteArrays& n) { return to_numpy(n.channel); })
      .def_property(
          "meter", [](const core::NoteArrays& n) { return n.meter; },
          [](core::NoteArrays& n, const core::Meter& g) { n.meter = g; },
          "The track's beat grid (empty when no metre is known; the MIDI reader fills it).")
      .def_property(
          "pedal", [](const core::NoteArrays& n) { return n.pedal; },
          [](core::NoteArrays& n, const core::Pedal& p) { n.pedal = p; },
          "The track's sustain pedal (empty when none is known; the MIDI reader fills it).")
      .def("__len__", &core::NoteArrays::size);
}

void bind_all_params(py::module_& m) {
  bind_params<core::MusicParams>(m, "MusicParams", "Music analysis parameters (SPEC 3).");
  bind_params<core::MotionParams>(m, "MotionParams", "Motion analysis parameters (SPEC 2).");
  bind_params<core::LearnParams>(m, "LearnParams", "Learning parameters (SPEC 4).");
  bind_params<core::GenerateParams>(m, "GenerateParams", "Generation parameters (SPEC 5).");
  m.def("speed_factor", [](const std::string& name) {
    return core::speed_factor(core::speed_from_name(name));
  }, py::arg("name"), "The factor s of a speed name (fast 1, medium 1.5, slow 2.5, very_slow 4).");
  m.def("speed_index", [](const std::string& name) {
    return static_cast<int>(core::speed_from_name(name));
  }, py::arg("name"));
}

// The size policy (core/limits.h).
void bind_limits(py::module_& m) {
  m.attr("MAX_FRAME_RATE") = core::kMaxFrameRate;
  m.attr("MAX_DURATION_S") = core::kMaxDurationS;
  m.attr("MAX_FRAMES") = core::kMaxFrames;
  m.attr("MAX_GENERATED_FRAMES") = core::kMaxGeneratedFrames;
  m.attr("MAX_TRAINING_FRAMES") = core::kMaxTrainingFrames;
  m.attr("MAX_TRAINING_TAKE_FRAMES") = core::kMaxTrainingTakeFrames;
  m.def("check_frame_rate", [](double fps, const std::string& field) {
    core::Location where;
    where.field = field;
    core::check_frame_rate(fps, core::ErrorKind::kInvalidArgument, where);
  }, py::arg("fps"), py::arg("field") = "fps",
     "Raises MidiMotionError unless 0 < fps <= MAX_FRAME_RATE.");
  m.def("check_duration", [](double seconds, const std::string& field) {
    core::Location where;
    where.field = field;
    core::check_duration(seconds, core::ErrorKind::kInvalidArgument, where);
  }, py::arg("seconds"), py::arg("field") = "duration_s",
     "Raises MidiMotionError unless 0 <= seconds <= MAX_DURATION_S.");
}

void bind_file_io(py::module_& m) {
  m.def(
      "write_file",
      [](const std::string& path, py::bytes data) {
        const std::string bytes = data;
        py::gil_scoped_release release;
        core::write_file_atomically(path, bytes);
      },
      py::arg("path"), py::arg("data"),
      "Writes bytes to a temporary file beside `path` and renames it over `path` "
      "(core/file_io.h): a reader never sees half a file. Raises MidiMotionError (kind io) "
      "naming the path.");
}

void bind_rng(py::module_& m) {
  py::class_<core::Rng>(m, "Rng", "Seeded random numbers, identical on every platform.")
      .def(py::init<std::uint64_t>(), py::arg("seed") = 0)
      .def("uniform", py::overload_cast<>(&core::Rng::uniform))
      .def("normal", py::overload_cast<>(&core::Rng::normal))
      .def("next_u64", &core::Rng::next_u64);
}

}  // namespace

void bind_core(py::module_& m) {
  bind_error(m);  // first: every later binding may raise it
  bind_take(m);
  bind_meter(m);
  bind_pedal(m);
  bind_note_arrays(m);
  bind_all_params(m);
  bind_limits(m);
  bind_file_io(m);
  bind_rng(m);
}

}  // namespace midimotion::python
