// Python bindings of generation onto a rig in one call
// (generate/rig_generation.h; submodule midimotion._core.generate):
// RigAtRest (the rig as read), RigGeneration (the job: features once,
// variations one at a time, GIL released), RigVariation (the result, read
// as arrays) and write_arms_bvh. Only conversion.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_generate_util.h"
#include "bind_util.h"
#include "midimotion/generate/bvh_arms.h"
#include "midimotion/generate/rig_generation.h"
#include "midimotion/io/bvh_writer.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using generate::kRigRoles;

// A (7, 4, 4) stack of matrices.
std::array<core::Mat4, kRigRoles> role_matrices(const Array& a, const char* field) {
  if (a.ndim() != 3 || a.shape(0) != kRigRoles || a.shape(1) != 4 || a.shape(2) != 4)
    bad(field, "expected 7 x 4 x 4 matrices (chest, left arm, right arm)");
  std::array<core::Mat4, kRigRoles> out;
  for (int i = 0; i < kRigRoles; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) out[i](r, c) = a.data()[16 * i + 4 * r + c];
  return out;
}

template <typename T>
std::vector<T> role_values(const std::vector<T>& v, const char* field) {
  if (v.size() != static_cast<std::size_t>(kRigRoles)) bad(field, "expected 7 values, one per role");
  return v;
}

generate::RigAtRest rig_of(const Array& rest, const Array& pose, const Array& parent_rest, const Array& parent_pose,
                           const std::vector<double>& length, const std::vector<bool>& child_of_mapped_above,
                           const std::vector<std::string>& rotation_modes, const std::vector<std::string>& names) {
  const auto r = role_matrices(rest, "rest"), p = role_matrices(pose, "pose");
  const auto pr = role_matrices(parent_rest, "parent_rest"), pp = role_matrices(parent_pose, "parent_pose");
  const auto len = role_values(length, "length");
  const auto direct = role_values(child_of_mapped_above, "child_of_mapped_above");
  const auto modes = role_values(rotation_modes, "rotation_modes");
  const auto bone_names = names.empty() ? std::vector<std::string>(kRigRoles) : role_values(names, "names");
  generate::RigAtRest rig;
  for (int i = 0; i < kRigRoles; ++i) {
    auto& b = rig.bones[i];
    b.rest = r[i], b.pose = p[i], b.parent_rest = pr[i], b.parent_pose = pp[i];
    b.length = len[i], b.child_of_mapped_above = direct[i], b.rotation_mode = modes[i], b.name = bone_names[i];
  }
  rig.validate();
  return rig;
}

py::dict side_dict(const generate::SideSolution& s) {
  py::dict d = arm_solution_dict(s.ik, true);
  d["targets"] = to_array(s.targets);
  d["parent_pose"] = s.parent_pose.size() ? py::object(to_matrices(s.parent_pose)) : py::object(py::none());
  return d;
}

py::list kept_list(const generate::KeyReduction& r) {
  py::list kept;
  for (const auto& k : r.kept) kept.append(to_numpy(std::vector<long long>(k.begin(), k.end())));
  return kept;
}

py::list bezier_list(const generate::BoneCurves& b) {
  py::list curves;
  for (std::size_t j = 0; j < b.bezier.size(); ++j) {
    py::dict c;
    c["co"] = to_array(b.bezier[j].co);
    c["handle_left"] = to_array(b.bezier[j].left);
    c["handle_right"] = to_array(b.bezier[j].right);
    c["frames"] = to_numpy(std::vector<long long>(b.key_frames[j].begin(), b.key_frames[j].end()));
    curves.append(c);
  }
  return curves;
}

py::list bones_list(const generate::RigVariation& v) {
  py::list out;
  for (const auto& b : v.bones) {
    py::dict d;
    d["role"] = b.role;
    d["mode"] = b.mode;
    d["values"] = to_array(b.values);
    d["kept"] = kept_list(b.reduced);
    d["curves"] = bezier_list(b);
    d["max_error_deg"] = b.max_error_deg;
    d["keys"] = b.keys;
    out.append(d);
  }
  return out;
}

generate::KeyChoice key_choice(const std::string& name) {
  if (name == "EVERY_FRAME") return generate::KeyChoice::kEveryFrame;
  if (name == "REDUCED") return generate::KeyChoice::kReduced;
  if (name == "SPARSE") return generate::KeyChoice::kSparse;
  bad("keys", "expected EVERY_FRAME, REDUCED or SPARSE, not '" + name + "'");
}

void bind_rig_at_rest(py::module_& m) {
  py::class_<generate::RigAtRest>(m, "RigAtRest",
                                  "A rig's seven mapped bones as read (chest, left upper arm, forearm, hand, "
                                  "right upper arm, forearm, hand), armature space (generate/rig_generation.h).")
      .def(py::init(&rig_of), py::kw_only(), py::arg("rest"), py::arg("pose"), py::arg("parent_rest"),
           py::arg("parent_pose"), py::arg("length"), py::arg("child_of_mapped_above"), py::arg("rotation_modes"),
           py::arg("names") = std::vector<std::string>{},
           "rest, pose, parent_rest, parent_pose: 7 x 4 x 4 (Bone.matrix_local, PoseBone.matrix, and their real "
           "parents'); length (7,) bone lengths; child_of_mapped_above (7 bools): the bone's real parent is the "
           "mapped bone before it; rotation_modes: 7 PoseBone.rotation_mode names; names: the bones' names, for "
           "messages. Validated.")
      .def_static("bvh_arms", &generate::bvh_arms_rig, py::arg("arm_length"),
                  "The small skeleton the BVH writer uses (generate/bvh_arms.h), arm lengths (left, right) in "
                  "metres (<= 0: 0.6).")
      .def("arms",
           [](const generate::RigAtRest& rig) {
             const generate::RigArms a = generate::rig_arms(rig);
             py::dict d;
             d["origin"] = py::array_t<double>(3, a.body.origin.data());
             d["rotation"] = to_array(core::RowMatrix(a.body.rotation));
             d["arm_length"] = py::make_tuple(a.arm_length[0], a.arm_length[1]);
             return d;
           },
           "What generation derives from the rig: dict origin (3,), rotation (3 x 3) of the body frame in "
           "armature space, arm_length (left, right).");
}

void bind_rig_variation(py::module_& m) {
  using V = generate::RigVariation;
  py::class_<V>(m, "RigVariation", "One variation generated onto a rig (RigGeneration.variation).")
      .def_readonly("seed", &V::seed)
      .def_property_readonly("take", [](const V& v) { return v.motion.take; },
                             "core.Take: both hands, body frame, retargeted to the rig's arm lengths")
      .def_property_readonly("hands",
                             [](const V& v) {
                               py::dict d;
                               d["left"] = hand_motion_dict(v.motion.hands[0]);
                               d["right"] = hand_motion_dict(v.motion.hands[1]);
                               return d;
                             },
                             "{'left', 'right'}: as generate_hand returns")
      .def_property_readonly("trained", [](const V& v) { return py::make_tuple(v.motion.trained[0], v.motion.trained[1]); })
      .def_property_readonly("phrases", [](const V& v) { return pairs_array(v.phrases); }, "N x 2 (start_s, end_s)")
      .def_property_readonly("solution",
                             [](const V& v) {
                               py::dict d;
                               d["left"] = side_dict(v.sides[0]);
                               d["right"] = side_dict(v.sides[1]);
                               return d;
                             },
                             "{'left', 'right'}: as solve_arm with matrices, plus targets (frames x 3, armature "
                             "space) and parent_pose (frames x 4 x 4 when the upper arm's parent is posed, else None)")
      .def_property_readonly("bones", &bones_list,
                             "The six arm bones in role order: dicts role, mode, values (frames x 4 or x 3, every "
                             "frame), kept (REDUCED: key frame indices per channel), curves (SPARSE: per channel co, "
                             "handle_left, handle_right as keys x 2 (scene frame, value), frames), max_error_deg, keys")
      .def_readonly("keys", &V::keys)
      .def_readonly("every_frame_keys", &V::every_frame_keys)
      .def_readonly("max_error_deg", &V::max_error_deg)
      .def_readonly("hand_error", &V::hand_error, "SPARSE: the keyed curves' largest wrist error, armature units");
}

void bind_rig_generation(py::module_& m) {
  using G = generate::RigGeneration;
  py::class_<G>(m, "RigGeneration",
                "Generation onto a rig in one call (generate/rig_generation.h): the features once, variations one "
                "at a time.")
      .def(py::init([](const learn::Model& model, const core::NoteArrays& notes, const generate::RigAtRest& rig,
                       int program, py::object params, int variations, double duration_s, const std::string& keys,
                       double tolerance_deg, double first_frame) {
             generate::RigGenerationJob job;
             job.model = &model;
             job.notes = &notes;
             job.program = program;
             if (!params.is_none()) job.params = params.cast<core::GenerateParams>();
             job.variations = variations;
             job.duration_s = duration_s;
             job.keys.choice = key_choice(keys);
             job.keys.tolerance_deg = tolerance_deg;
             job.keys.first_frame = first_frame;
             py::gil_scoped_release release;
             return G(job, rig);
           }),
           py::arg("model"), py::arg("notes"), py::arg("rig"), py::kw_only(), py::arg("program") = 0,
           py::arg("params") = py::none(), py::arg("variations") = 1, py::arg("duration_s") = -1.0,
           py::arg("keys") = "EVERY_FRAME", py::arg("tolerance_deg") = 0.5, py::arg("first_frame") = 0.0,
           "model: learn.Model; notes: core.NoteArrays of the track, program its GM program (0-based); params: "
           "GenerateParams (variation k has seed params.seed + k); duration_s < 0 covers the notes; keys: "
           "EVERY_FRAME, REDUCED (linear key reduction) or SPARSE (Bezier keys at the motion's structure), within "
           "tolerance_deg; first_frame: the scene frame of generated frame 0.")
      .def("__len__", &G::size)
      .def("variation",
           [](const G& g, int k) {
             py::gil_scoped_release release;
             return g.variation(k);
           },
           py::arg("k"), "Variation k (0-based) as a RigVariation.");
}

}  // namespace

void bind_generate_rig(py::module_& m) {
  bind_rig_at_rest(m);
  bind_rig_variation(m);
  bind_rig_generation(m);
  m.def(
      "write_arms_bvh",
      [](const std::string& path, const generate::RigAtRest& rig, const generate::RigVariation& v, double fps) {
        py::gil_scoped_release release;
        io::write_bvh(generate::bvh_arms_clip(rig, {&v.sides[0].ik, &v.sides[1].ik}, fps), path);
      },
      py::arg("path"), py::arg("rig"), py::arg("variation"), py::arg("fps"),
      "Writes a variation generated onto RigAtRest.bvh_arms as BVH (as write_bvh does for a take). Atomic.");
}

}  // namespace midimotion::python
