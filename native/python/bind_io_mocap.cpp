// Python bindings of the io module's mocap part: BVH, ASF/AMC, CSV takes,
// arm-joint detection, take extraction and the arrays the Blender importers
// write in bulk. Big work runs with the GIL released.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.h"
#include "midimotion/io/arm_roles.h"
#include "midimotion/io/armature.h"
#include "midimotion/io/asf_amc.h"
#include "midimotion/io/bvh.h"
#include "midimotion/io/clip_channels.h"
#include "midimotion/io/take_csv.h"
#include "midimotion/io/take_extract.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;

py::dict joints_to_dict(const io::ArmJoints& j) {
  py::dict d;
  for (const auto& name : io::arm_joint_fields()) d[py::str(name)] = *io::arm_joint_field(j, name);
  return d;
}

// ArmJoints from a dict of roles (None values and absent roles left empty).
io::ArmJoints joints_from(const py::object& obj) {
  io::ArmJoints j;
  if (obj.is_none()) return j;
  for (auto item : obj.cast<py::dict>()) {
    const auto key = py::cast<std::string>(item.first);
    std::string* field = io::arm_joint_field(j, key);
    if (!field) bad(key, "is not a joint role (left_upper_arm, left_forearm, left_hand, right_..., chest)");
    if (!item.second.is_none()) *field = py::cast<std::string>(item.second);
  }
  return j;
}

io::TakeMetadata metadata_from(const py::object& obj) {
  io::TakeMetadata md;
  if (obj.is_none()) return md;
  for (auto item : obj.cast<py::dict>()) md[py::cast<std::string>(item.first)] = py::str(item.second);
  return md;
}

py::tuple take_csv_tuple(const io::TakeCsv& r) {
  py::dict md;
  for (const auto& [k, v] : r.metadata) md[py::str(k)] = v;
  return py::make_tuple(r.take, md);
}

py::dict pose_dict(const io::PoseTracks& t, double fps) {
  py::dict d;
  d["quaternions"] = shaped(t.quaternions, {static_cast<py::ssize_t>(t.frames), t.bones, 4});
  d["locations"] = shaped(t.locations, {static_cast<py::ssize_t>(t.frames), t.bones, 3});
  d["frames"] = t.frames;
  d["fps"] = fps;
  return d;
}

// Forward kinematics of frames [begin, end) without the GIL.
io::Pose world_pose(const io::Clip& c, Eigen::Index begin, Eigen::Index end) {
  py::gil_scoped_release nogil;
  return io::forward_kinematics(c, begin, end);
}

// The joint hierarchy shared by BVH and ASF.
void bind_skeleton(py::module_& m) {
  py::class_<io::Skeleton>(m, "Skeleton",
                           "A joint hierarchy (see skeleton.h): joints parent-first, offsets in file units.")
      .def_property_readonly("names", &io::Skeleton::names)
      .def_property_readonly("parents", [](const io::Skeleton& s) {
        std::vector<int> p;
        for (const auto& j : s.joints) p.push_back(j.parent);
        return to_numpy(p);
      })
      .def_property_readonly("offsets", [](const io::Skeleton& s) {
        core::RowMatrix o(static_cast<Eigen::Index>(s.joints.size()), 3);
        for (std::size_t j = 0; j < s.joints.size(); ++j) o.row(static_cast<Eigen::Index>(j)) = s.joints[j].offset.transpose();
        return to_array(o);
      })
      .def_property_readonly("end_sites", [](const io::Skeleton& s) {
        std::vector<std::uint8_t> e;
        for (const auto& j : s.joints) e.push_back(j.end_site ? 1 : 0);
        return to_numpy(e).attr("astype")("bool");
      })
      .def_property_readonly("channels", [](const io::Skeleton& s) {
        py::list out;
        for (const auto& j : s.joints) {
          py::list c;
          for (auto ch : j.channels) c.append(io::channel_name(ch));
          out.append(c);
        }
        return out;
      }, "Channel names of each joint, in file order.")
      .def_property_readonly("channel_count", &io::Skeleton::channel_count)
      .def_readwrite("metres_per_unit", &io::Skeleton::metres_per_unit)
      .def_readonly("units_note", &io::Skeleton::units_note)
      .def_property_readonly("up", [](const io::Skeleton& s) { return py::make_tuple(s.up.x(), s.up.y(), s.up.z()); })
      .def_readonly("source", &io::Skeleton::source)
      .def("find", &io::Skeleton::find, py::arg("name"), "Index of the joint named so, or -1.")
      .def("rest_positions", [](const io::Skeleton& s) { return to_array(s.rest_positions()); },
           "World position of every joint at rest (J x 3, file units).")
      .def("rest_extent", &io::Skeleton::rest_extent)
      .def("__len__", [](const io::Skeleton& s) { return s.joints.size(); })
      .def("__repr__", [](const io::Skeleton& s) {
        return "<Skeleton " + std::to_string(s.joints.size()) + " joints from '" + s.source + "'>";
      });
}

// A skeleton with its channel values, and forward kinematics over it.
void bind_clip(py::module_& m) {
  py::class_<io::Clip>(m, "Clip", "A skeleton with channel values per frame (file units, degrees).")
      .def_readonly("skeleton", &io::Clip::skeleton)
      .def_readwrite("frame_time", &io::Clip::frame_time)
      .def_property_readonly("fps", &io::Clip::fps)
      .def_property_readonly("frames", &io::Clip::frames)
      .def_property_readonly("duration_s", [](const io::Clip& c) { return static_cast<double>(c.frames()) * c.frame_time; })
      .def_readonly("radians_per_unit", &io::Clip::radians_per_unit)
      .def_property_readonly("values", [](const io::Clip& c) { return to_array(c.values); },
                             "frames x channels (a copy), columns in skeleton channel order")
      .def_property_readonly("channel_names", &io::channel_labels)
      .def_property_readonly("warnings", [](const io::Clip& c) { return warnings_to_python(c.warnings); })
      .def("column", [](const io::Clip& c, const std::string& joint, const std::string& channel) {
        return c.column(joint, io::channel_from_name(channel));
      }, py::arg("joint"), py::arg("channel"), "Column of (joint, channel) in values, or -1.")
      .def("channel", [](const io::Clip& c, const std::string& joint, const std::string& channel) {
        return to_numpy(io::channel_values(c, joint, channel));
      }, py::arg("joint"), py::arg("channel"), "Values of one channel over all frames.")
      .def("world_positions", [](const io::Clip& c, Eigen::Index begin, Eigen::Index end) {
        const io::Pose p = world_pose(c, begin, end);
        return shaped(p.positions, {static_cast<py::ssize_t>(p.frames), p.joints, 3});
      }, py::arg("frame_begin") = 0, py::arg("frame_end") = -1,
         "World position of every joint (end sites included) per frame: (frames, joints, 3), file units.")
      .def("world_rotations", [](const io::Clip& c, Eigen::Index begin, Eigen::Index end) {
        const io::Pose p = world_pose(c, begin, end);
        return shaped(p.rotations, {static_cast<py::ssize_t>(p.frames), p.joints, 3, 3});
      }, py::arg("frame_begin") = 0, py::arg("frame_end") = -1,
         "World orientation of every joint per frame: (frames, joints, 3, 3).")
      .def("__repr__", [](const io::Clip& c) {
        return "<Clip " + std::to_string(c.frames()) + " frames at " + std::to_string(c.fps()) + " fps, " +
               std::to_string(c.skeleton.joints.size()) + " joints from '" + c.skeleton.source + "'>";
      });
}

// An Acclaim skeleton with its bone data.
void bind_asf(py::module_& m) {
  py::class_<io::Asf>(m, "Asf", "An Acclaim skeleton (ASF): its Skeleton plus the bone data as read.")
      .def_readonly("skeleton", &io::Asf::skeleton)
      .def_readonly("name", &io::Asf::name)
      .def_readonly("version", &io::Asf::version)
      .def_readonly("documentation", &io::Asf::documentation)
      .def_readonly("length_unit", &io::Asf::length_unit)
      .def_readonly("mass_unit", &io::Asf::mass_unit)
      .def_readonly("degrees", &io::Asf::degrees)
      .def_property_readonly("bones", [](const io::Asf& a) {
        py::list out;
        for (const auto& b : a.bones) {
          py::dict d;
          d["id"] = b.id;
          d["name"] = b.name;
          d["direction"] = py::make_tuple(b.direction.x(), b.direction.y(), b.direction.z());
          d["length"] = b.length;
          d["axis"] = py::make_tuple(b.axis_angles.x(), b.axis_angles.y(), b.axis_angles.z());
          d["axis_order"] = b.axis_order;
          py::list dof;
          for (auto c : b.dof) dof.append(io::channel_name(c));
          d["dof"] = dof;
          py::list lim;
          for (auto& l : b.limits) lim.append(py::make_tuple(l.first, l.second));
          d["limits"] = lim;
          d["parent"] = b.parent;
          out.append(d);
        }
        return out;
      })
      .def_property_readonly("warnings", [](const io::Asf& a) { return warnings_to_python(a.warnings); })
      .def("__repr__", [](const io::Asf& a) {
        return "<Asf '" + a.name + "' " + std::to_string(a.bones.size()) + " bones from '" + a.skeleton.source + "'>";
      });
}

// Readers of BVH, ASF and AMC, from files and from text.
void bind_mocap_readers(py::module_& m) {
  m.def("read_bvh", [](const std::string& path, double metres_per_unit) {
    io::BvhOptions o;
    o.metres_per_unit = metres_per_unit;
    py::gil_scoped_release nogil;
    return io::read_bvh(path, o);
  }, py::arg("path"), py::arg("metres_per_unit") = 0.0,
     "Reads a BVH file into a Clip. metres_per_unit 0 = detect from the rest figure's height (see bvh.h).");
  m.def("parse_bvh", [](const std::string& text, const std::string& name, double metres_per_unit) {
    io::BvhOptions o;
    o.metres_per_unit = metres_per_unit;
    return io::parse_bvh(text, name, o);
  }, py::arg("text"), py::arg("name") = "<memory>", py::arg("metres_per_unit") = 0.0);
  m.def("read_asf", [](const std::string& path, double metres_per_unit) {
    io::AsfOptions o;
    o.metres_per_unit = metres_per_unit;
    py::gil_scoped_release nogil;
    return io::read_asf(path, o);
  }, py::arg("path"), py::arg("metres_per_unit") = 0.0,
     "Reads an Acclaim ASF skeleton. metres_per_unit 0 = the CMU convention (see asf_amc.h).");
  m.def("parse_asf", [](const std::string& text, const std::string& name, double metres_per_unit) {
    io::AsfOptions o;
    o.metres_per_unit = metres_per_unit;
    return io::parse_asf(text, name, o);
  }, py::arg("text"), py::arg("name") = "<memory>", py::arg("metres_per_unit") = 0.0);
  m.def("read_amc", [](const std::string& path, py::object asf, double fps) {
    io::Asf owned;
    const io::Asf* a = nullptr;
    if (py::isinstance<py::str>(asf)) {
      const std::string asf_path = asf.cast<std::string>();
      py::gil_scoped_release nogil;
      owned = io::read_asf(asf_path);
      a = &owned;
    } else {
      a = &asf.cast<const io::Asf&>();
    }
    py::gil_scoped_release nogil;
    return io::read_amc(path, *a, fps);
  }, py::arg("path"), py::arg("asf"), py::arg("fps") = 120.0,
     "Reads an AMC motion for an Asf (or the path of one). fps: the capture rate (CMU: 120).");
  m.def("parse_amc", [](const std::string& text, const io::Asf& asf, const std::string& name, double fps) {
    return io::parse_amc(text, name, asf, fps);
  }, py::arg("text"), py::arg("asf"), py::arg("name") = "<memory>", py::arg("fps") = 120.0);
}

// Finding the arm joints of a skeleton or rig, and a take made from them.
void bind_arm_joints(py::module_& m) {
  m.def("arm_fk_switch", [](const std::vector<std::string>& names, const std::string& upper_arm) -> py::object {
    const io::FkSwitch s = io::arm_fk_switch(names, upper_arm);
    if (s.bone.empty()) return py::none();
    py::dict d;
    d["bone"] = s.bone;
    d["property"] = s.property;
    d["fk_value"] = s.fk_value;
    return d;
  }, py::arg("names"), py::arg("upper_arm"),
     "The IK/FK switch of the arm whose upper arm is upper_arm, when the rig's naming convention has one "
     "among names: dict bone (pose bone with the custom property), property, fk_value; None otherwise.");
  m.def("arm_followers", [](const std::vector<std::string>& names, py::object joints) {
    return joints_to_dict(io::arm_followers(names, joints_from(joints)));
  }, py::arg("names"), py::arg("joints"),
     "The bones a take is read from for a mapping made to be keyed (dict of roles, as detect_arm_joints "
     "returns): a generated Rigify rig's FK controls become their ORG bones, which follow IK and FK alike.");
  m.def("extract_take", [](const io::Clip& clip, py::object joints, double fps) {
    io::ArmJoints j = joints_from(joints);
    py::gil_scoped_release nogil;
    return io::extract_take(clip, j, fps);
  }, py::arg("clip"), py::arg("joints") = py::none(), py::arg("fps") = 60.0,
     "Each hand's position per frame in the body frame (SPEC 1.2), resampled to fps. joints: a dict "
     "of roles (partial: the rest detected), as detect_arm_joints returns.");

  m.def(
      "detect_arm_joints",
      [](const std::vector<std::string>& names) { return joints_to_dict(io::detect_arm_joints(names)); },
      py::arg("names"),
      "The arm joints among `names`: dict with convention, left/right_upper_arm, _forearm, _hand "
      "(joints whose head is at the shoulder, elbow, wrist) and chest. Raises MidiMotionError "
      "(invalid_data) listing the names when no convention matches.");
  m.def(
      "resolve_arm_joints",
      [](const std::vector<std::string>& names, py::object joints) {
        return joints_to_dict(io::resolve_arm_joints(names, joints_from(joints)));
      },
      py::arg("names"), py::arg("joints") = py::none(),
      "detect_arm_joints with the given roles (a partial dict) used as they are.");
  m.attr("ARM_CONVENTIONS") = io::arm_conventions();
}

// Rest bones and per-frame pose tracks for a Blender armature.
void bind_armature(py::module_& m) {
  py::class_<io::ArmatureRest>(m, "ArmatureRest",
                               "Rest bones for a Blender armature (see armature.h): armature space, Blender's bone "
                               "convention (Y along head->tail).")
      .def_readonly("names", &io::ArmatureRest::names)
      .def_property_readonly("parents", [](const io::ArmatureRest& r) { return to_numpy(r.parents); })
      .def_property_readonly("joints", [](const io::ArmatureRest& r) { return to_numpy(r.joints); })
      .def_property_readonly("heads", [](const io::ArmatureRest& r) { return to_array(r.heads); })
      .def_property_readonly("tails", [](const io::ArmatureRest& r) { return to_array(r.tails); })
      .def_property_readonly("matrices", [](const io::ArmatureRest& r) { return to_matrices(r.matrices); },
                             "(bones, 4, 4) rest matrices, row-major (Blender's Matrix(rows) order)")
      .def_readonly("scale", &io::ArmatureRest::scale)
      .def_property_readonly("axes", [](const io::ArmatureRest& r) { return to_array(core::RowMatrix(r.axes)); })
      .def("__len__", [](const io::ArmatureRest& r) { return r.names.size(); });
  m.def("armature_rest", &io::armature_rest, py::arg("skeleton"), py::arg("scale") = 0.0, py::arg("z_up") = true,
        "Rest bones of a skeleton for a Blender armature. scale <= 0: skeleton.metres_per_unit; z_up: "
        "convert the file's Y-up to Blender's Z-up (as Blender's BVH importer does).");
  m.def("pose_tracks", [](const io::Clip& clip, py::object rest) {
    io::ArmatureRest owned;
    const io::ArmatureRest* r = nullptr;
    if (rest.is_none()) {
      owned = io::armature_rest(clip.skeleton);
      r = &owned;
    } else {
      r = &rest.cast<const io::ArmatureRest&>();
    }
    io::PoseTracks t;
    {
      py::gil_scoped_release nogil;
      t = io::pose_tracks(clip, *r);
    }
    return pose_dict(t, clip.fps());
  }, py::arg("clip"), py::arg("rest") = py::none(),
     "Per bone per frame pose: dict quaternions (frames, bones, 4) as (w, x, y, z) and locations "
     "(frames, bones, 3) in each bone's rest frame (Blender pose-bone convention, see armature.h).");
}

// CSV takes.
void bind_take_csv(py::module_& m) {
  m.attr("TAKE_CSV_HEADER") = io::take_csv_header();
  m.def(
      "read_take_csv",
      [](const std::string& path) {
        io::TakeCsv r;
        {
          py::gil_scoped_release nogil;
          r = io::read_take_csv(path);
        }
        return take_csv_tuple(r);
      },
      py::arg("path"),
      "Reads a CSV take; returns (Take, metadata dict of the '# key: value' lines, as strings).");
  m.def(
      "write_take_csv",
      [](const std::string& path, const core::Take& take, py::object metadata) {
        io::TakeMetadata md = metadata_from(metadata);
        py::gil_scoped_release nogil;
        io::write_take_csv(path, take, md);
      },
      py::arg("path"), py::arg("take"), py::arg("metadata") = py::none(),
      "Writes a take as CSV (atomically; numbers round-trip exactly). metadata: extra '# key: value' lines.");
  m.def(
      "format_take_csv",
      [](const core::Take& take, py::object metadata) { return io::format_take_csv(take, metadata_from(metadata)); },
      py::arg("take"), py::arg("metadata") = py::none(), "The CSV text write_take_csv would write.");
  m.def(
      "parse_take_csv",
      [](const std::string& text, const std::string& name) {
        io::TakeCsv r = io::parse_take_csv(text, name);
        return take_csv_tuple(r);
      },
      py::arg("text"), py::arg("name") = "<memory>");
}

// A take from world tracks read from an armature.
void bind_world_tracks(py::module_& m) {
  m.def(
      "take_from_world_positions",
      [](double fps, py::object ls, py::object rs, py::object lw, py::object rw, py::object chest,
         double out_fps, py::object left_elbow, py::object right_elbow, py::object up, double metres_per_unit,
         py::object chest_rest, py::object left_shoulder_rest, py::object right_shoulder_rest,
         std::string source) {
        io::WorldTracks tr;
        tr.fps = fps;
        tr.left_shoulder = positions_of(ls, "left_shoulder");
        const auto n = static_cast<py::ssize_t>(tr.left_shoulder.rows());
        tr.right_shoulder = positions_of(rs, "right_shoulder", n);
        tr.left_wrist = positions_of(lw, "left_wrist", n);
        tr.right_wrist = positions_of(rw, "right_wrist", n);
        tr.chest = rotations_of(chest, "chest_matrices");
        if (!left_elbow.is_none()) tr.left_elbow = positions_of(left_elbow, "left_elbow", n);
        if (!right_elbow.is_none()) tr.right_elbow = positions_of(right_elbow, "right_elbow", n);
        tr.up = vec3_of(up, "up");
        tr.metres_per_unit = metres_per_unit;
        if (!chest_rest.is_none() || !left_shoulder_rest.is_none() || !right_shoulder_rest.is_none()) {
          if (chest_rest.is_none() || left_shoulder_rest.is_none() || right_shoulder_rest.is_none())
            bad("chest_rest", "give chest_rest, left_shoulder_rest and right_shoulder_rest together");
          tr.has_rest = true;
          tr.chest_rest = mat3_of(chest_rest, "chest_rest");
          tr.left_shoulder_rest = vec3_of(left_shoulder_rest, "left_shoulder_rest");
          tr.right_shoulder_rest = vec3_of(right_shoulder_rest, "right_shoulder_rest");
        }
        py::gil_scoped_release nogil;
        return io::take_from_world_tracks(tr, out_fps > 0 ? out_fps : fps, source);
      },
      py::arg("fps"), py::arg("left_shoulder"), py::arg("right_shoulder"), py::arg("left_wrist"),
      py::arg("right_wrist"), py::arg("chest_matrices"), py::arg("out_fps") = 0.0,
      py::arg("left_elbow") = py::none(), py::arg("right_elbow") = py::none(),
      py::arg("up") = py::make_tuple(0.0, 0.0, 1.0), py::arg("metres_per_unit") = 1.0,
      py::arg("chest_rest") = py::none(), py::arg("left_shoulder_rest") = py::none(),
      py::arg("right_shoulder_rest") = py::none(), py::arg("source") = "",
      "A Take from world tracks read from an armature (N x 3 positions of the shoulders = upper-arm "
      "heads and wrists = hand heads, N x 4 x 4 chest world matrices; Blender's Z-up world by default). "
      "out_fps: resample to this rate (0 = keep fps). Elbows (N x 3) give the arm length as upper + "
      "forearm; the rest matrices/positions (same space) fix the body axes as for skeletal clips, "
      "otherwise they are averaged over the take (see take_extract.h).");
  // Alias: the same function under its other interface name.
  m.attr("hand_positions_body_frame") = m.attr("take_from_world_positions");
}

}  // namespace

void bind_io_mocap(py::module_& m) {
  bind_skeleton(m);
  bind_clip(m);
  bind_asf(m);
  bind_mocap_readers(m);
  bind_arm_joints(m);
  bind_armature(m);
  bind_take_csv(m);
  bind_world_tracks(m);
}

}  // namespace midimotion::python
