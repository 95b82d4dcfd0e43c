// Python bindings of the native 'generate' module (submodule midimotion._core.generate):
// generation of hand motion from predicted curves (SPEC 5 steps 1-8), arm IK
// producing pose-bone rotations (step 9), key reduction and the BVH writer.
// Every heavy call releases the GIL; arrays cross as numpy (row-major doubles).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <cstring>

#include "bind_generate_util.h"
#include "bind_util.h"
#include "midimotion/core/error.h"
#include "midimotion/core/params.h"
#include "midimotion/generate/bvh_arms.h"
#include "midimotion/generate/generator.h"
#include "midimotion/generate/ik.h"
#include "midimotion/generate/keys.h"
#include "midimotion/generate/model_generation.h"
#include "midimotion/generate/quartic.h"
#include "midimotion/io/bvh_writer.h"
#include "midimotion/io/skeleton.h"
#include "midimotion/learn/model.h"
#include "midimotion/music/features.h"

namespace py = pybind11;

namespace midimotion::python {

void bind_generate_rig(py::module_& m);
void bind_live(py::module_& m);

namespace {

// The quartic segments (generate/quartic.h).
void bind_quartic(py::module_& m) {
  m.def("min_segment_duration", &generate::min_segment_duration, py::arg("amplitude"),
        py::arg("v_max"), py::arg("a_max"), py::arg("speed_factor") = 1.0, py::arg("profile") = 0,
        "Shortest duration (s) of one segment of rise `amplitude` (m) within v_max (m/s) and "
        "a_max (m/s^2), times the speed factor s (SPEC 5 step 2); profile 0 the thesis's "
        "quartic, 1 a half-cosine ease (GenerateParams.trim_profile).");
  m.def("target_peak_half_width", &generate::target_peak_half_width, py::arg("peak_dt_s"), py::arg("fps"),
        "Frames on each side of a peak's frame that a target peak(t) marks (generator.h).");

  m.def(
      "quartic_curve",
      [](Array times, Array values, double fps, long frames, double start_accel) {
        auto t = vector_of(times, "times");
        auto v = vector_of(values, "values");
        generate::QuarticCurve c(std::vector<double>(t.data(), t.data() + t.size()),
                                 std::vector<double>(v.data(), v.data() + v.size()), start_accel);
        core::RowMatrix out(frames, 2);
        c.sample(fps, frames, out.data(), out.data() + 1, 2);
        py::dict d;
        core::Vector val = out.col(0), vel = out.col(1);
        d["values"] = py::array_t<double>(val.size(), val.data());
        d["velocities"] = py::array_t<double>(vel.size(), vel.data());
        d["clamps"] = c.clamps();
        d["segment_accel"] = to_numpy(c.segment_accel());
        return d;
      },
      py::arg("times"), py::arg("values"), py::arg("fps") = 60.0, py::arg("frames") = 0,
      py::arg("start_accel") = 0.0,
      "The chained quartic through control points (t_i, p_i) with zero velocity at each, "
      "sampled at frames i / fps: dict(values, velocities, clamps, segment_accel).");
}

// One hand's motion from predicted curves (generate/generator.h).
void bind_hand_generation(py::module_& m) {
  m.def(
      "generate_hand",
      [](Array peak, Array mu_m, Array sigma_m, Array mu_v, Array sigma_v, double curve_fps,
         int hand, py::object params, double v_max, double a_max, double arm_length,
         py::object centre, double rig_arm_length, py::object performer_shoulder,
         py::object rig_shoulder, py::object phrases, long frames, double min_hump_prominence,
         double depth_mean_rad, double depth_sd_rad) {
        generate::HandGenerationJob job;
        job.hand = hand;
        job.curves.fps = curve_fps;
        job.curves.peak = vector_of(peak, "peak");
        job.curves.mu_m = vector_of(mu_m, "mu_m");
        job.curves.sigma_m = vector_of(sigma_m, "sigma_m");
        job.curves.mu_v = vector_of(mu_v, "mu_v");
        job.curves.sigma_v = vector_of(sigma_v, "sigma_v");
        if (!params.is_none()) job.params = params.cast<core::GenerateParams>();
        job.limits.v_max = v_max;
        job.limits.a_max = a_max;
        job.limits.arm_length = arm_length;
        job.limits.centre = vec3_of(centre, "centre", core::Vec3::Zero());
        job.limits.depth_mean_rad = depth_mean_rad;
        job.limits.depth_sd_rad = depth_sd_rad;
        job.retarget.rig_arm_length = rig_arm_length;
        job.retarget.performer_shoulder = vec3_of(performer_shoulder, "performer_shoulder", core::Vec3::Zero());
        job.retarget.rig_shoulder = vec3_of(rig_shoulder, "rig_shoulder", core::Vec3::Zero());
        job.phrases = pairs_of(phrases, "phrases");
        job.frames = frames;
        job.min_hump_prominence = min_hump_prominence;
        generate::HandMotion motion;
        {
          py::gil_scoped_release release;
          motion = generate::generate_hand(job);
        }
        return hand_motion_dict(motion);
      },
      py::arg("peak"), py::arg("mu_m"), py::arg("sigma_m"), py::arg("mu_v"), py::arg("sigma_v"),
      py::kw_only(), py::arg("curve_fps") = 60.0, py::arg("hand") = 0, py::arg("params") = py::none(),
      py::arg("v_max"), py::arg("a_max"), py::arg("arm_length"), py::arg("centre") = py::none(),
      py::arg("rig_arm_length") = 0.0, py::arg("performer_shoulder") = py::none(),
      py::arg("rig_shoulder") = py::none(), py::arg("phrases") = py::none(), py::arg("frames") = -1,
      py::arg("min_hump_prominence") = 0.02, py::arg("depth_mean_rad") = 0.0, py::arg("depth_sd_rad") = 0.0,
      R"doc(One hand's motion from predicted curves (SPEC 5 steps 1-8).

peak, mu_m, sigma_m (m), mu_v, sigma_v (m^2): 1-D arrays on the grid i / curve_fps.
hand: 0 left, 1 right (its own random stream of params.seed). params: GenerateParams
(fps = output rate, speed, seed, axes...). v_max (m/s), a_max (m/s^2), arm_length (m),
centre (3,) body frame: the performer's (model's) hand. rig_arm_length: 0 = same as the
performer; positions become rig_shoulder + k (p - performer_shoulder), k = rig/performer.
phrases: N x 2 (start_s, end_s) or None. frames: output frames at params.fps (-1 covers
the curves). depth_mean_rad, depth_sd_rad: the peaks' elevation out of the frontal plane
(used with params.depth 1; see generator.h step 5).

Returns dict: positions (frames x 3, body frame, m), velocities (frames x 3, m/s),
peak_times_s, peak_probability, control_times_s, control_points (x 3), axes_rad, fps,
report {humps, candidates, peaks, trimmed, clamps, minima_first, minima_second,
minima_centre, axis_changes, resampled, unreachable, t_seg_min_s}.)doc");
}

// Both hands from a model and features (generate/model_generation.h).
void bind_model_generation(py::module_& m) {
  m.def("params_for_preset", &generate::params_for_preset, py::arg("params"), py::arg("preset"),
        "The GenerateParams with each 'as the model' field (-1, or peak_power 0) resolved as a model "
        "trained with `preset` (0 thesis, 1 fidelity, 2 causal) generates.");
  m.def(
      "generate",
      [](const learn::Model& model, const music::Features& features, py::object params,
         py::object rig_arm_length, py::object rig_shoulders, long frames) {
        core::GenerateParams p;
        if (!params.is_none()) p = params.cast<core::GenerateParams>();
        generate::RigPlacement rig;
        if (!rig_arm_length.is_none()) {
          auto l = rig_arm_length.cast<std::vector<double>>();
          if (l.size() != 2) bad("rig_arm_length", "expected (left, right)");
          rig.arm_length = {l[0], l[1]};
        }
        if (!rig_shoulders.is_none()) {
          auto sh = rig_shoulders.cast<std::vector<py::object>>();
          if (sh.size() != 2) bad("rig_shoulders", "expected (left, right) body-frame positions");
          rig.shoulder = {vec3_of(sh[0], "rig_shoulders[0]", core::Vec3::Zero()),
                          vec3_of(sh[1], "rig_shoulders[1]", core::Vec3::Zero())};
        }
        generate::MotionResult r;
        {
          py::gil_scoped_release release;
          r = generate::generate_motion(model, features, p, rig, frames);
        }
        py::dict d;
        d["take"] = r.take;
        d["left"] = hand_motion_dict(r.hands[0]);
        d["right"] = hand_motion_dict(r.hands[1]);
        d["trained"] = py::make_tuple(r.trained[0], r.trained[1]);
        return d;
      },
      py::arg("model"), py::arg("features"), py::arg("params") = py::none(), py::kw_only(),
      py::arg("rig_arm_length") = py::none(), py::arg("rig_shoulders") = py::none(),
      py::arg("frames") = -1,
      R"doc(Both hands from a trained model (_core.learn.Model) and a piece's features
(_core.music.extract_features at any fps; the output is at params.fps).

rig_arm_length: (left, right) target shoulder-to-wrist lengths in m (0 or None: the
performer's); rig_shoulders: (left, right) body-frame shoulder positions of the rig.
frames: output frames (-1 covers the features; at most MAX_GENERATED_FRAMES). Returns dict:
take (core.Take, body frame, retargeted), left / right (as generate_hand), trained (bool,
bool): an untrained hand rests at its motion centre.)doc");
  m.def("generated_frames", &generate::generated_frames, py::arg("notes"), py::arg("fps"), py::arg("frames") = -1,
        "The frames of motion a generation at fps makes for the notes (-1 covers them, as "
        "extract_features does); raises MidiMotionError above MAX_GENERATED_FRAMES, before "
        "anything is allocated.");
}

// The arm IK (generate/ik.h).
void bind_arm_ik(py::module_& m) {
  m.def(
      "solve_arm",
      [](py::object upper_arm, py::object forearm, py::object hand, Array targets,
         py::object parent, py::object parent_pose, py::object body, py::object finger_axis,
         py::object palm_normal, py::object hinge, py::object forearm_chain, py::object hand_chain,
         double fps, double wrist_exaggeration, double reach_margin, std::vector<std::string> euler_orders,
         bool matrices) {
        generate::ArmRig rig;
        rig.upper_arm = mat4_of(upper_arm, "upper_arm", core::Mat4::Identity());
        rig.forearm = mat4_of(forearm, "forearm", core::Mat4::Identity());
        rig.hand = mat4_of(hand, "hand", core::Mat4::Identity());
        rig.parent = mat4_of(parent, "parent", core::Mat4::Identity());
        rig.body = mat3_of(body, "body", generate::blender_body_rotation());
        rig.finger_axis = vec3_of(finger_axis, "finger_axis", core::Vec3(0, 1, 0));
        rig.palm_normal = vec3_of(palm_normal, "palm_normal", core::Vec3::Zero());
        rig.hinge = vec3_of(hinge, "hinge", core::Vec3::Zero());
        rig.forearm_chain = mat4_of(forearm_chain, "forearm_chain", core::Mat4::Zero());
        rig.hand_chain = mat4_of(hand_chain, "hand_chain", core::Mat4::Zero());
        core::Positions tgt = positions_of(targets, "targets");
        core::RowMatrix pp = matrices_of(parent_pose, "parent_pose");
        generate::ArmSolveOptions opt;
        opt.fps = fps;
        opt.wrist_exaggeration = wrist_exaggeration;
        opt.reach_margin = reach_margin;
        opt.pose_matrices = matrices;
        if (euler_orders.size() == 1) euler_orders.resize(3, euler_orders[0]);
        if (euler_orders.size() != 3) bad("euler_orders", "expected 1 or 3 order names");
        for (int b = 0; b < 3; ++b) opt.euler[b] = generate::euler_order_from_name(euler_orders[b]);
        generate::ArmSolution s;
        {
          py::gil_scoped_release release;
          s = generate::solve_arm(rig, tgt, pp, opt);
        }
        return arm_solution_dict(s, matrices);
      },
      py::arg("upper_arm"), py::arg("forearm"), py::arg("hand"), py::arg("targets"), py::kw_only(),
      py::arg("parent") = py::none(), py::arg("parent_pose") = py::none(),
      py::arg("body") = py::none(), py::arg("finger_axis") = py::none(),
      py::arg("palm_normal") = py::none(), py::arg("hinge") = py::none(),
      py::arg("forearm_chain") = py::none(), py::arg("hand_chain") = py::none(), py::arg("fps") = 60.0,
      py::arg("wrist_exaggeration") = 0.05, py::arg("reach_margin") = 1e-3,
      py::arg("euler_orders") = std::vector<std::string>{"XYZ", "XYZ", "XYZ"},
      py::arg("matrices") = false,
      R"doc(Two-link arm IK with the thesis's hand and arm-plane heuristics (SPEC 5 step 9).

upper_arm, forearm, hand: 4x4 rest matrices in armature space (Blender bone.matrix_local:
translation = head, local Y along head->tail). forearm_chain, hand_chain: 4x4 chain
transforms (chain_offset) when the forearm is not the upper arm's child or the hand not the
forearm's (bones in between); None: direct children at rest. targets: frames x 3 wrist positions in armature space
(see body_to_armature). parent: 4x4 rest matrix of the upper arm's parent (None: no parent);
parent_pose: frames x 4 x 4 armature-space pose matrices of that parent (None: at rest).
body: 3x3 (or 4x4) whose columns are the body x (performer's left), y (up), z (forward)
axes in armature space (None: a Blender character facing -Y, Z up). finger_axis: hand-local
wrist->fingertip direction (None: +Y); palm_normal: hand-local direction the palm faces
(None: body down at rest); hinge: elbow axis in armature space at rest (None: derived).
fps: the targets' frame rate (for the hand's x velocity). euler_orders: one or three
Blender rotation_mode names (upper arm, forearm, hand).

Returns dict with, for each of upper_arm / forearm / hand: <bone>_quaternion (frames x 4,
w x y z, sign-continuous: pose_bone.rotation_quaternion), <bone>_euler (frames x 3,
x y z angles in radians, continuous: pose_bone.rotation_euler in that order) and with
matrices=True <bone>_matrix (frames x 4 x 4 pose matrices, armature space); shoulder,
elbow, wrist (frames x 3 solved positions), roll (phi_z per frame), unreachable (targets
clamped to the reachable shell) and unreachable_fraction (of the frames), max_target_distance
(largest shoulder-to-target distance, armature units) and max_reach_ratio (that over
upper_length + lower_length), upper_length, lower_length.)doc");
}

// What the IK's results are checked with: the wrist of given rotations, how an evaluated rig follows.
void bind_ik_checks(py::module_& m) {
  m.def(
      "wrist_positions",
      [](py::object upper_arm, py::object forearm, py::object hand, Array upper, const std::string& upper_mode,
         Array forearm_rot, const std::string& forearm_mode, py::object parent, py::object parent_pose,
         py::object forearm_chain, py::object hand_chain, py::object reference) -> py::object {
        generate::ArmRig rig;
        rig.upper_arm = mat4_of(upper_arm, "upper_arm", core::Mat4::Identity());
        rig.forearm = mat4_of(forearm, "forearm", core::Mat4::Identity());
        rig.hand = mat4_of(hand, "hand", core::Mat4::Identity());
        rig.parent = mat4_of(parent, "parent", core::Mat4::Identity());
        rig.forearm_chain = mat4_of(forearm_chain, "forearm_chain", core::Mat4::Zero());
        rig.hand_chain = mat4_of(hand_chain, "hand_chain", core::Mat4::Zero());
        auto rows = [](const Array& a, const char* field) {
          if (a.ndim() != 2) bad(field, "expected a frames x channels array");
          core::RowMatrix v(a.shape(0), a.shape(1));
          if (a.size()) std::memcpy(v.data(), a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
          return v;
        };
        const core::RowMatrix u = rows(upper, "upper"), f = rows(forearm_rot, "forearm");
        const core::RowMatrix pp = matrices_of(parent_pose, "parent_pose");
        core::Positions w;
        {
          py::gil_scoped_release release;
          w = generate::wrist_positions(rig, pp, u, upper_mode, f, forearm_mode);
        }
        if (reference.is_none()) return to_array(w);
        const core::Positions ref = positions_of(py::cast<Array>(reference), "reference");
        if (ref.rows() != w.rows()) bad("reference", "must have as many rows as the rotations");
        const double largest = w.rows() ? (w - ref).rowwise().norm().maxCoeff() : 0.0;
        return py::make_tuple(to_array(w), largest);
      },
      py::arg("upper_arm"), py::arg("forearm"), py::arg("hand"), py::arg("upper"), py::arg("upper_mode"),
      py::arg("forearm_rotations"), py::arg("forearm_mode"), py::kw_only(), py::arg("parent") = py::none(),
      py::arg("parent_pose") = py::none(), py::arg("forearm_chain") = py::none(),
      py::arg("hand_chain") = py::none(), py::arg("reference") = py::none(),
      R"doc(Wrist (hand head) positions, frames x 3 armature space, for local rotations of the upper arm
and forearm (frames x 4 quaternions for mode "QUATERNION", frames x 3 Euler angles for an
order) through Blender's pose formula and the arm's chain; the rig arguments as solve_arm.
With reference (frames x 3): (positions, largest distance to it).)doc");

  m.def(
      "check_follow",
      [](py::object expected, py::object evaluated, double tolerance, double tolerance_deg,
         py::object expected_parent, py::object evaluated_parent) {
        const core::RowMatrix e = matrices_of(expected, "expected");
        const core::RowMatrix v = matrices_of(evaluated, "evaluated");
        const core::RowMatrix ep = matrices_of(expected_parent, "expected_parent");
        const core::RowMatrix vp = matrices_of(evaluated_parent, "evaluated_parent");
        generate::FollowCheck c;
        {
          py::gil_scoped_release release;
          c = generate::check_follow(e, v, tolerance, tolerance_deg, ep, vp);
        }
        py::dict d;
        d["max_error"] = c.max_error;
        d["median_error"] = c.median_error;
        d["max_angle_deg"] = c.max_angle_deg;
        d["frames_off"] = c.frames_off;
        d["frames"] = c.frames;
        return d;
      },
      py::arg("expected"), py::arg("evaluated"), py::arg("tolerance"), py::arg("tolerance_deg"), py::kw_only(),
      py::arg("expected_parent") = py::none(), py::arg("evaluated_parent") = py::none(),
      R"doc(How well an evaluated rig follows its IK solution (ik.h, check_follow): expected and
evaluated are N x 4 x 4 armature-space pose matrices (the solution's <bone>_matrix at the
checked frames; the rig's PoseBone.matrix after constraints); with expected_parent and
evaluated_parent (N x 4 x 4, the upper arm's parent as assumed and as evaluated) both are
compared in that parent's frame. Returns dict max_error,
median_error (head distances, armature units), max_angle_deg, frames_off (beyond either
tolerance), frames.)doc");
}

// Linear key reduction and its bound at the wrist (generate/keys.h).
void bind_key_reduction(py::module_& m) {
  m.def(
      "reduce_keys",
      [](Array values, const std::string& mode, double tolerance_deg) {
        if (values.ndim() != 2) bad("values", "expected a frames x channels array");
        core::RowMatrix v(values.shape(0), values.shape(1));
        if (values.size())
          std::memcpy(v.data(), values.data(), sizeof(double) * static_cast<std::size_t>(values.size()));
        generate::KeyReduction r;
        {
          py::gil_scoped_release release;
          r = generate::reduce_keys(v, mode, tolerance_deg);
        }
        py::list kept;
        for (const auto& k : r.kept) {
          py::array_t<std::int64_t> a(static_cast<py::ssize_t>(k.size()));
          for (std::size_t i = 0; i < k.size(); ++i) a.mutable_data()[i] = static_cast<std::int64_t>(k[i]);
          kept.append(a);
        }
        py::dict d;
        d["kept"] = kept;
        d["max_error_deg"] = r.max_error_deg;
        d["max_channel_error"] = r.max_channel_error;
        d["total_keys"] = r.total_keys;
        return d;
      },
      py::arg("values"), py::arg("mode") = "QUATERNION", py::arg("tolerance_deg") = 0.5,
      R"doc(Key reduction for the Graph Editor (see generate/keys.h).

values: frames x channels sampled every frame (quaternion w x y z, or Euler x y z radians).
mode: "QUATERNION", an Euler order ("XYZ" ... "ZYX") or "SCALAR". tolerance_deg: the largest
rotation error (SCALAR: channel units). Keys are meant to be written with LINEAR
interpolation (what the bound is computed for). Returns dict: kept (one int64 array of
frame indices per channel, first and last always kept), max_error_deg (largest rotation
error of the rebuilt curves), max_channel_error, total_keys.)doc");

  m.def("wrist_error_bound", &generate::wrist_error_bound, py::arg("upper_deg"), py::arg("forearm_deg"),
        py::arg("upper_length"), py::arg("forearm_length"),
        "Largest wrist displacement (length units) for upper arm and forearm rotation errors in degrees "
        "(generate/keys.h).");
}

// Sparse Bezier keys (generate/keys.h).
void bind_sparse_keys(py::module_& m) {
  m.def(
      "fit_sparse_keys",
      [](Array values, const std::string& mode, double tolerance_deg, std::vector<double> control_times_s,
         double fps, double first_frame) {
        if (values.ndim() != 2) bad("values", "expected a frames x channels array");
        core::RowMatrix v(values.shape(0), values.shape(1));
        if (values.size())
          std::memcpy(v.data(), values.data(), sizeof(double) * static_cast<std::size_t>(values.size()));
        generate::SparseKeys r;
        std::vector<generate::BezierHandles> handles;
        {
          py::gil_scoped_release release;
          const auto structure = generate::structure_frames(control_times_s, fps, v.rows());
          r = generate::fit_sparse_keys(v, mode, tolerance_deg, structure);
          for (const auto& c : r.curves) handles.push_back(generate::bezier_handles(c, first_frame));
        }
        py::list curves;
        for (std::size_t j = 0; j < r.curves.size(); ++j) {
          py::dict c;
          c["co"] = to_array(handles[j].co);
          c["handle_left"] = to_array(handles[j].left);
          c["handle_right"] = to_array(handles[j].right);
          c["frames"] = to_numpy(std::vector<long long>(r.curves[j].frames.begin(), r.curves[j].frames.end()));
          curves.append(c);
        }
        py::dict d;
        d["curves"] = curves;
        d["rebuilt"] = to_array(r.rebuilt);
        d["max_error_deg"] = r.max_error_deg;
        d["max_channel_error"] = r.max_channel_error;
        d["total_keys"] = r.total_keys;
        d["structural_keys"] = r.structural_keys;
        return d;
      },
      py::arg("values"), py::arg("mode"), py::arg("tolerance_deg"), py::arg("control_times_s"),
      py::arg("fps"), py::kw_only(), py::arg("first_frame") = 0.0,
      R"doc(Sparse Bezier keys from the generator's structure (see generate/keys.h).

values: frames x channels sampled every frame at fps (quaternion w x y z, or Euler x y z
radians); mode as reduce_keys; control_times_s: the hand's control times (generate_hand's
control_times_s), which become keys on every channel, with keys added where needed to stay
within tolerance_deg. Returns dict: curves (per channel: co, handle_left, handle_right as
keys x 2 arrays of (scene frame, value) with keys at first_frame + index, for 'FREE'
handles and 'BEZIER' interpolation; frames, the key indices), max_error_deg (largest
rotation error of the rebuilt curves), max_channel_error, total_keys, structural_keys, rebuilt
(frames x channels: the curves evaluated at every frame).)doc");
}

// The body frame, armature space and chain transforms (generate/ik.h); the BVH of a take's arms.
void bind_frames(py::module_& m) {
  m.def(
      "chain_offset",
      [](py::object ancestor_pose, py::object parent_rest, py::object parent_pose, py::object bone_rest) {
        return to_array(core::RowMatrix(generate::chain_offset(
            mat4_of(ancestor_pose, "ancestor_pose", core::Mat4::Identity()),
            mat4_of(parent_rest, "parent_rest", core::Mat4::Identity()),
            mat4_of(parent_pose, "parent_pose", core::Mat4::Identity()),
            mat4_of(bone_rest, "bone_rest", core::Mat4::Identity()))));
      },
      py::arg("ancestor_pose"), py::arg("parent_rest"), py::arg("parent_pose"), py::arg("bone_rest"),
      R"doc(Chain transform C = ancestor_pose^-1 parent_pose parent_rest^-1 bone_rest (4x4, armature
space): where a bone sits in its mapped ancestor's pose frame, through its real parent, when
its own local transform is the identity (ik.h, "Bones in between").)doc");

  m.def(
      "write_bvh",
      [](const std::string& path, const core::Take& take, double wrist_exaggeration, double reach_margin) {
        take.validate();
        int unreachable = 0;
        {
          py::gil_scoped_release release;
          io::Clip clip = generate::take_arms_clip(take, wrist_exaggeration, reach_margin, &unreachable);
          io::write_bvh(clip, path);
        }
        return unreachable;
      },
      py::arg("path"), py::arg("take"), py::arg("wrist_exaggeration") = 0.05, py::arg("reach_margin") = 1e-3,
      R"doc(Writes the take's arms, solved by the IK, as BVH on a small skeleton (Chest, then per
side UpperArm, Forearm, Hand, Tip; body frame axes: x left, y up, z forward, metres; rotations
Zrotation Xrotation Yrotation in degrees). Segment lengths from the take's arm lengths
(0.6 m when unknown). Atomic write. Returns the number of targets clamped to reach.)doc");

  m.def(
      "body_frame_from_shoulders",
      [](py::object left, py::object right, py::object up) {
        auto f = generate::body_frame_from_shoulders(vec3_of(left, "left_shoulder", core::Vec3::Zero()),
                                                     vec3_of(right, "right_shoulder", core::Vec3::Zero()),
                                                     vec3_of(up, "up", core::Vec3(0, 0, 1)));
        core::RowMatrix r = f.rotation;
        return py::make_tuple(py::array_t<double>(3, f.origin.data()), to_array(r));
      },
      py::arg("left_shoulder"), py::arg("right_shoulder"), py::arg("up") = py::none(),
      "(origin (3,), rotation (3,3)) of the body frame in armature space: origin the shoulders' "
      "midpoint, x towards the left shoulder, y = up made perpendicular to x (default +Z; pass the "
      "chest bone's Y axis), z = x cross y (forward). armature = origin + rotation @ body.");

  m.def(
      "body_to_armature",
      [](Array positions, py::object origin, py::object rotation) {
        generate::BodyFrame f;
        f.origin = vec3_of(origin, "origin", core::Vec3::Zero());
        f.rotation = mat3_of(rotation, "rotation", generate::blender_body_rotation());
        return to_array(generate::body_to_armature(positions_of(positions, "positions"), f));
      },
      py::arg("positions"), py::arg("origin"), py::arg("rotation") = py::none(),
      "Body-frame positions (N x 3) to armature space: origin + rotation @ p.");
  m.def(
      "armature_to_body",
      [](Array positions, py::object origin, py::object rotation) {
        generate::BodyFrame f;
        f.origin = vec3_of(origin, "origin", core::Vec3::Zero());
        f.rotation = mat3_of(rotation, "rotation", generate::blender_body_rotation());
        return to_array(generate::armature_to_body(positions_of(positions, "positions"), f));
      },
      py::arg("positions"), py::arg("origin"), py::arg("rotation") = py::none(),
      "Armature-space positions (N x 3) to the body frame: rotation^T @ (p - origin).");
}

// Euler conversions in bulk (core/rotation.h).
void bind_euler(py::module_& m) {
  m.def(
      "euler_to_matrix",
      [](Array angles, const std::string& order) {
        const auto o = generate::euler_order_from_name(order);
        if (angles.ndim() != 2 || angles.shape(1) != 3) bad("angles", "expected an N x 3 array");
        const py::ssize_t n = angles.shape(0);
        py::array_t<double> out({n, py::ssize_t{3}, py::ssize_t{3}});
        double* o_ptr = out.mutable_data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const core::Vec3 e(angles.data()[3 * i], angles.data()[3 * i + 1], angles.data()[3 * i + 2]);
          const core::Mat3 r = generate::euler_to_matrix(e, o);
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) o_ptr[9 * i + 3 * a + b] = r(a, b);
        }
        return out;
      },
      py::arg("angles"), py::arg("order") = "XYZ",
      "Rotation matrices (N x 3 x 3) of Euler angles (N x 3, x y z by axis, radians) in a Blender order.");
  m.def(
      "matrix_to_euler",
      [](Array matrices, const std::string& order) {
        const auto o = generate::euler_order_from_name(order);
        if (matrices.ndim() != 3 || matrices.shape(1) != 3 || matrices.shape(2) != 3)
          bad("matrices", "expected N x 3 x 3 rotations");
        const py::ssize_t n = matrices.shape(0);
        core::Positions out(n, 3);
        core::Vec3 prev;
        for (py::ssize_t i = 0; i < n; ++i) {
          core::Mat3 r;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) r(a, b) = matrices.data()[9 * i + 3 * a + b];
          prev = generate::matrix_to_euler(r, o, i == 0 ? nullptr : &prev);
          out.row(i) = prev.transpose();
        }
        return to_array(out);
      },
      py::arg("matrices"), py::arg("order") = "XYZ",
      "Continuous Euler angles (N x 3, x y z by axis) of rotations (N x 3 x 3) in a Blender order.");
}

}  // namespace

void bind_generate(py::module_& m) {
  bind_generate_rig(m);
  bind_live(m);
  m.attr("QUARTIC_SPEED_FACTOR") = generate::kQuarticSpeedFactor;
  m.attr("QUARTIC_ACCEL_FACTOR") = generate::kQuarticAccelFactor;
  m.attr("EULER_ORDERS") = py::make_tuple("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX");
  bind_quartic(m);
  bind_hand_generation(m);
  bind_model_generation(m);
  bind_arm_ik(m);
  bind_ik_checks(m);
  bind_key_reduction(m);
  bind_sparse_keys(m);
  bind_frames(m);
  bind_euler(m);
}

}  // namespace midimotion::python
