// Python bindings of the native 'core' module: the error type, warnings,
// takes, note arrays and the seeded RNG. Defined at the top of _core.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bind_util.h"
#include "midimotion/core/error.h"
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

// Binds a parameter struct generically through its visit(): one read-write
// property per field, to_dict(), from_dict() (unknown keys refused), fields(),
// validate() and keyword construction P(field=value, ...).
template <class P>
void bind_params(py::module_& m, const char* name, const char* doc) {
  auto get = [](P& p, const std::string& key) -> py::object {
    py::object out;
    p.visit([&](const char* field, auto& value) {
      if (key == field) out = py::cast(value);
    });
    if (!out) throw py::attribute_error(key);
    return out;
  };
  auto set = [](P& p, const std::string& key, py::handle value) {
    bool found = false;
    p.visit([&](const char* field, auto& ref) {
      if (key != field) return;
      found = true;
      using T = std::decay_t<decltype(ref)>;
      try {
        if constexpr (std::is_same_v<T, bool>) {
          ref = py::cast<bool>(value);
        } else if constexpr (std::is_integral_v<T>) {
          if (py::isinstance<py::float_>(value)) {
            const double d = py::cast<double>(value);
            if (d != static_cast<double>(static_cast<long long>(d))) throw py::cast_error();
          }
          ref = static_cast<T>(py::cast<long long>(value));
        } else {
          ref = py::cast<T>(value);
        }
      } catch (py::cast_error&) {
        core::Location where;
        where.field = key;
        throw core::Error(core::ErrorKind::kInvalidArgument,
                          std::string("has the wrong type: ") + py::str(value.get_type()).cast<std::string>(),
                          where);
      }
    });
    if (!found) {
      core::Location where;
      where.field = key;
      throw core::Error(core::ErrorKind::kInvalidArgument, "is not a parameter of this stage", where);
    }
  };
  py::class_<P> cls(m, name, doc);
  cls.def(py::init([set](py::kwargs kwargs) {
        P p;
        for (auto item : kwargs) set(p, py::cast<std::string>(item.first), item.second);
        return p;
      }))
      .def("validate", &P::validate)
      .def("to_dict", [get](P& p) {
        py::dict d;
        P copy = p;
        copy.visit([&](const char* field, auto& value) { d[field] = py::cast(value); });
        return d;
      })
      .def_static("from_dict", [set](const py::dict& d) {
        P p;
        for (auto item : d) set(p, py::cast<std::string>(item.first), item.second);
        return p;
      })
      .def_static("fields", []() {
        py::list names;
        P p;
        p.visit([&](const char* field, auto&) { names.append(field); });
        return names;
      })
      .def("__eq__", [](P& a, P& b) {
        bool same = true;
        std::vector<double> va, vb;
        a.visit([&](const char*, auto& x) { va.push_back(static_cast<double>(x)); });
        b.visit([&](const char*, auto& x) { vb.push_back(static_cast<double>(x)); });
        same = va == vb;
        return same;
      })
      .def("__repr__", [name](P& p) {
        std::string out = std::string(name) + "(";
        bool first = true;
        p.visit([&](const char* field, auto& value) {
          out += (first ? "" : ", ") + std::string(field) + "=" +
                 py::repr(py::cast(value)).template cast<std::string>();
          first = false;
        });
        return out + ")";
      });
  P probe;
  probe.visit([&](const char* field, auto&) {
    const std::string key = field;
    cls.def_property(
        field, [get, key](P& p) { return get(p, key); },
        [set, key](P& p, py::handle v) { set(p, key, v); });
  });
}

}  // namespace

void bind_core(py::module_& m) {
  // MidiMotionError(ValueError) with attributes kind, message, path,
  // byte_offset, line, field. str(e) is "<where>: <message>".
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

  py::class_<core::Meter>(m, "Meter",
                          "A track's beat grid: beat times (seconds), each beat's place in its bar "
                          "(0 = downbeat) and its bar's beat count (core/meter.h).")
      .def(py::init<>())
      .def(py::init([](py::array_t<double, py::array::c_style | py::array::forcecast> beat_s,
                       py::array_t<int, py::array::c_style | py::array::forcecast> beat_in_bar,
                       py::array_t<int, py::array::c_style | py::array::forcecast> beats_in_bar) {
             const auto t = from_numpy<double>(beat_s, "beat_s");
             const auto b = from_numpy<int>(beat_in_bar, "beat_in_bar");
             const auto n = from_numpy<int>(beats_in_bar, "beats_in_bar");
             core::Meter meter;
             if (b.size() == t.size() && n.size() == t.size()) {
               for (std::size_t k = 0; k < t.size(); ++k) {
                 if (b[k] < 0 || b[k] > 254 || n[k] < 1 || n[k] > 255) {
                   core::Location where;
                   where.field = "meter[" + std::to_string(k) + "]";
                   throw core::Error(core::ErrorKind::kInvalidArgument,
                                     "beat_in_bar must be 0..254 and beats_in_bar 1..255", where);
                 }
                 meter.push_back(t[k], b[k], n[k]);
               }
             } else {
               meter.beat_s = t;  // validate() reports the length mismatch
             }
             meter.validate("meter");
             return meter;
           }),
           py::arg("beat_s"), py::arg("beat_in_bar"), py::arg("beats_in_bar"))
      .def_property_readonly("beat_s", [](const core::Meter& g) { return to_numpy(g.beat_s); })
      .def_property_readonly("beat_in_bar", [](const core::Meter& g) { return to_numpy(g.beat_in_bar); })
      .def_property_readonly("beats_in_bar", [](const core::Meter& g) { return to_numpy(g.beats_in_bar); })
      .def("shifted", &core::Meter::shifted, py::arg("start_s"),
           "The same grid with every beat moved by -start_s (for an excerpt starting at start_s).")
      .def("__len__", &core::Meter::size);

  py::class_<core::NoteArrays>(m, "NoteArrays",
                               "Notes of one track as parallel arrays (times in seconds).")
      .def(py::init<>())
      .def(py::init([](py::array_t<double, py::array::c_style | py::array::forcecast> onset_s,
                       py::array_t<double, py::array::c_style | py::array::forcecast> offset_s,
                       py::array_t<int, py::array::c_style | py::array::forcecast> pitch,
                       py::array_t<int, py::array::c_style | py::array::forcecast> velocity,
                       py::object channel) {
             auto on = from_numpy<double>(onset_s, "onset_s");
             auto off = from_numpy<double>(offset_s, "offset_s");
             auto p = from_numpy<int>(pitch, "pitch");
             auto v = from_numpy<int>(velocity, "velocity");
             std::vector<int> c(on.size(), 0);
             if (!channel.is_none())
               c = from_numpy<int>(channel.cast<py::array_t<int, py::array::c_style |
                                                                py::array::forcecast>>(),
                                   "channel");
             if (off.size() != on.size() || p.size() != on.size() || v.size() != on.size() ||
                 c.size() != on.size()) {
               core::Location where;
               where.field = "notes";
               throw core::Error(core::ErrorKind::kInvalidArgument,
                                 "onset_s, offset_s, pitch, velocity and channel must have the "
                                 "same length",
                                 where);
             }
             core::NoteArrays n;
             n.reserve(on.size());
             for (std::size_t i = 0; i < on.size(); ++i) {
               if (p[i] < 0 || p[i] > 127 || v[i] < 1 || v[i] > 127 || c[i] < 0 || c[i] > 15 ||
                   !(off[i] >= on[i])) {
                 core::Location where;
                 where.field = "notes[" + std::to_string(i) + "]";
                 throw core::Error(core::ErrorKind::kInvalidArgument,
                                   "pitch must be 0..127, velocity 1..127, channel 0..15 and "
                                   "offset_s >= onset_s",
                                   where);
               }
               n.push_back(on[i], off[i], p[i], v[i], c[i]);
             }
             return n;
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
      .def("__len__", &core::NoteArrays::size);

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

  // The size policy (core/limits.h).
  m.attr("MAX_FRAME_RATE") = core::kMaxFrameRate;
  m.attr("MAX_DURATION_S") = core::kMaxDurationS;
  m.attr("MAX_FRAMES") = core::kMaxFrames;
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

  py::class_<core::Rng>(m, "Rng", "Seeded random numbers, identical on every platform.")
      .def(py::init<std::uint64_t>(), py::arg("seed") = 0)
      .def("uniform", py::overload_cast<>(&core::Rng::uniform))
      .def("normal", py::overload_cast<>(&core::Rng::normal))
      .def("next_u64", &core::Rng::next_u64);
}

}  // namespace midimotion::python
