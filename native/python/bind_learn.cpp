// Python bindings of the native 'learn' module (submodule midimotion._core.learn):
// networks, the SCG solver (over any Python objective, for tests and
// experiments), models with their JSON, and training with the GIL released
// from native training input (PieceData, MotionStats: built from the music
// features and the motion analysis without copies through numpy).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "bind_util.h"
#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"
#include "midimotion/generate/model_generation.h"
#include "midimotion/learn/mlp.h"
#include "midimotion/learn/model.h"
#include "midimotion/learn/scg.h"
#include "midimotion/learn/train.h"
#include "midimotion/learn/training_input.h"
#include "midimotion/motion/analysis.h"
#include "midimotion/music/features.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;

using learn::HandModel;
using learn::Model;
using learn::Network;

int hand_index(const py::object& hand) {
  if (py::isinstance<py::str>(hand)) {
    const auto s = hand.cast<std::string>();
    if (s == "left") return 0;
    if (s == "right") return 1;
    bad("hand", "must be 'left', 'right', 0 or 1");
  }
  const int i = hand.cast<int>();
  if (i != 0 && i != 1) bad("hand", "must be 'left', 'right', 0 or 1");
  return i;
}

learn::HandTargetData hand_targets(const py::object& obj, const std::string& field) {
  learn::HandTargetData out;
  if (obj.is_none()) return out;
  const py::dict d = obj.cast<py::dict>();
  py::object valid = item(d, "valid");
  if (valid.is_none()) bad(field + ".valid", "is missing");
  auto v = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(valid);
  if (!v || v.ndim() != 1) bad(field + ".valid", "must be a 1-D array");
  out.valid.assign(v.data(), v.data() + v.size());
  py::object targets = item(d, "targets");
  if (!targets.is_none()) {
    out.targets = matrix_arg(targets, field + ".targets", 5);
  } else {
    const char* names[] = {"mu_m", "sigma_m", "mu_v", "sigma_v", "peak"};
    out.targets.resize(static_cast<Eigen::Index>(out.valid.size()), 5);
    for (int k = 0; k < 5; ++k) {
      py::object col = item(d, names[k]);
      if (col.is_none()) bad(field + "." + names[k], "is missing");
      const auto c = vector_arg(col, field + "." + names[k]);
      if (c.size() != out.valid.size())
        bad(field + "." + names[k], "must have one entry per frame (as valid)");
      for (std::size_t i = 0; i < c.size(); ++i) out.targets(static_cast<Eigen::Index>(i), k) = c[i];
    }
  }
  py::object onset_peak = item(d, "onset_peak");  // optional: learn.peak_targets 1
  if (!onset_peak.is_none()) {
    const auto c = vector_arg(onset_peak, field + ".onset_peak");
    out.onset_peak = Eigen::Map<const core::Vector>(c.data(), static_cast<Eigen::Index>(c.size()));
  }
  return out;
}

learn::HandMotionStats hand_stats(const py::object& obj, const std::string& field) {
  learn::HandMotionStats s;
  if (obj.is_none()) return s;
  const py::dict d = obj.cast<py::dict>();
  if (d.contains("arm_length")) s.arm_length = d["arm_length"].cast<double>();
  if (d.contains("v_max")) s.v_max = d["v_max"].cast<double>();
  if (d.contains("a_max")) s.a_max = d["a_max"].cast<double>();
  if (d.contains("depth_mean_rad")) s.depth_mean_rad = d["depth_mean_rad"].cast<double>();
  if (d.contains("depth_sd_rad")) s.depth_sd_rad = d["depth_sd_rad"].cast<double>();
  if (d.contains("centre")) {
    const auto c = vector_arg(d["centre"], field + ".centre");
    if (c.size() != 3) bad(field + ".centre", "must have 3 entries");
    s.centre = core::Vec3(c[0], c[1], c[2]);
  }
  return s;
}

py::dict network_report_dict(const learn::NetworkReport& r) {
  py::dict d;
  d["trained"] = r.trained;
  d["rows"] = r.rows;
  d["iterations"] = r.iterations;
  d["successful_steps"] = r.successful_steps;
  d["initial_error"] = r.initial_error;
  d["final_error"] = r.final_error;
  d["function_evaluations"] = r.function_evaluations;
  d["gradient_evaluations"] = r.gradient_evaluations;
  d["stop_reason"] = r.stop_reason;
  d["seconds"] = r.seconds;
  return d;
}

py::dict report_dict(const learn::TrainingReport& r) {
  py::dict d;
  d["pieces"] = r.pieces;
  d["frames"] = r.frames;
  d["threads"] = r.threads;
  d["seconds"] = r.seconds;
  for (int h = 0; h < 2; ++h) {
    const learn::HandReport& hr = h == 0 ? r.left : r.right;
    py::dict hd;
    hd["temporal"] = network_report_dict(hr.temporal);
    hd["spatial"] = network_report_dict(hr.spatial);
    hd["usable_frames"] = hr.usable_frames;
    d[h == 0 ? "left" : "right"] = hd;
  }
  return d;
}

py::dict scg_report_dict(const learn::ScgReport& r) {
  py::dict d;
  d["iterations"] = r.iterations;
  d["successful_steps"] = r.successful_steps;
  d["initial_error"] = r.initial_error;
  d["final_error"] = r.final_error;
  d["function_evaluations"] = r.function_evaluations;
  d["gradient_evaluations"] = r.gradient_evaluations;
  d["reason"] = learn::stop_reason_name(r.reason);
  return d;
}

// A Python callable f(w) -> (value, gradient) as an Objective (GIL held).
learn::Objective python_objective(py::object f) {
  return [f](const core::Vector& w, core::Vector* grad) -> double {
    py::object r = f(w);
    py::tuple t = r.cast<py::tuple>();
    if (t.size() != 2) bad("objective", "must return (value, gradient)");
    const double v = t[0].cast<double>();
    if (grad) {
      const auto g = vector_arg(t[1], "objective gradient");
      if (static_cast<Eigen::Index>(g.size()) != w.size())
        bad("objective", "the gradient must have as many entries as the weights");
      *grad = Eigen::Map<const core::Vector>(g.data(), w.size());
    }
    return v;
  };
}


py::dict prediction_dict(const learn::Prediction& p) {
  py::dict d;
  d["peak"] = p.peak;
  d["mu_m"] = p.mu_m;
  d["sigma_m"] = p.sigma_m;
  d["mu_v"] = p.mu_v;
  d["sigma_v"] = p.sigma_v;
  return d;
}

// One piece's training input from a PieceData object or a dict (see train).
learn::PieceData piece_arg(const py::handle& obj, std::size_t index) {
  if (py::isinstance<learn::PieceData>(obj)) return obj.cast<const learn::PieceData&>();
  const std::string at = "pieces[" + std::to_string(index) + "]";
  const py::dict d = obj.cast<py::dict>();
  learn::PieceData pd;
  if (!d.contains("spatial")) bad(at + ".spatial", "is missing");
  if (!d.contains("temporal")) bad(at + ".temporal", "is missing");
  pd.spatial = matrix_arg(d["spatial"], at + ".spatial", -1);  // widths checked by train()
  pd.temporal = matrix_arg(d["temporal"], at + ".temporal", -1);
  pd.left = hand_targets(item(d, "left"), at + ".left");
  pd.right = hand_targets(item(d, "right"), at + ".right");
  if (d.contains("onset_frames"))
    for (const double i : vector_arg(d["onset_frames"], at + ".onset_frames")) {
      if (!(i >= 0.0 && i < 1e15) || i != std::floor(i)) bad(at + ".onset_frames", "must be frame indices");
      pd.onset_frames.push_back(static_cast<Eigen::Index>(i));  // order and range checked by train()
    }
  return pd;
}

// The motion statistics from a MotionStats object or a dict (see train).
learn::MotionStats stats_arg(const py::object& obj) {
  if (py::isinstance<learn::MotionStats>(obj)) return obj.cast<const learn::MotionStats&>();
  const py::dict stats = obj.cast<py::dict>();
  learn::MotionStats ms;
  if (stats.contains("window_frames")) ms.window_frames = stats["window_frames"].cast<int>();
  ms.left = hand_stats(item(stats, "left"), "stats.left");
  ms.right = hand_stats(item(stats, "right"), "stats.right");
  return ms;
}

// The training input of one piece: its music features and the motion
// analysis' targets on the same frames.
learn::PieceData piece_data(const music::Features& f, const motion::PieceTargets& t, double peak_dt_s) {
  learn::PieceData pd;
  pd.spatial = f.spatial;
  pd.temporal = f.temporal;
  auto hand = [&](const motion::HandTargets& h) {
    learn::HandTargetData d =
        learn::hand_target_data({h.mu_m, h.sigma_m, h.mu_v, h.sigma_v, h.peak, h.valid}, f.frames());
    if (!d.valid.empty())
      d.onset_peak = learn::onset_peak_targets(f.onset_groups_s, f.fps, f.frames(), h.peak_times_s, h.takes_covering,
                                               peak_dt_s);
    return d;
  };
  pd.left = hand(t.left);
  pd.right = hand(t.right);
  pd.onset_frames = learn::onset_frames(f.onset_groups_s, f.fps, f.frames());
  return pd;
}

learn::MotionStats motion_stats(const motion::Analysis& a) {
  learn::MotionStats ms;
  ms.window_frames = a.window_frames;
  auto hand = [](const motion::HandStats& s) {
    learn::HandMotionStats h;
    h.arm_length = s.arm_length;
    h.v_max = s.v_max;
    h.a_max = s.a_max;
    h.centre = s.centre;
    h.depth_mean_rad = s.depth_mean_rad;
    h.depth_sd_rad = s.depth_sd_rad;
    return h;
  };
  ms.left = hand(a.left);
  ms.right = hand(a.right);
  return ms;
}

// A hand's targets for plots and tests: None when it has none on the piece,
// else {mu_m, sigma_m, mu_v, sigma_v, peak: float64, valid: uint8} per frame.
py::object hand_targets_dict(const learn::HandTargetData& t) {
  if (t.valid.empty()) return py::none();
  const char* names[] = {"mu_m", "sigma_m", "mu_v", "sigma_v", "peak"};
  py::dict d;
  for (int k = 0; k < 5; ++k) d[names[k]] = core::Vector(t.targets.col(k));
  d["valid"] = to_numpy(t.valid);
  return d;
}

std::vector<std::uint8_t> mask_arg(const py::handle& obj) {
  auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1) bad("mask", "must be a 1-D array (one entry per frame)");
  return std::vector<std::uint8_t>(a.data(), a.data() + a.size());
}

void bind_network(py::module_& m) {
  py::class_<Network>(m, "Network",
                      "One-hidden-layer network: tanh hidden units, logistic outputs (SPEC 4).")
      .def(py::init<int, int, int>(), py::arg("inputs"), py::arg("hidden"), py::arg("outputs"))
      .def_readwrite("w1", &Network::w1)
      .def_readwrite("b1", &Network::b1)
      .def_readwrite("w2", &Network::w2)
      .def_readwrite("b2", &Network::b2)
      .def_property_readonly("inputs", &Network::inputs)
      .def_property_readonly("hidden", &Network::hidden)
      .def_property_readonly("outputs", &Network::outputs)
      .def_property_readonly("weight_count", &Network::weight_count)
      .def("pack", &Network::pack, "All weights as one vector: w1 (row by row), b1, w2, b2.")
      .def("unpack", &Network::unpack, py::arg("weights"))
      .def("initialise", [](Network& n, std::uint64_t seed) {
        core::Rng rng(seed);
        n.initialise(rng);
      }, py::arg("seed"))
      .def("evaluate", [](const Network& n, const py::object& x) {
        const core::RowMatrix xm = matrix_arg(x, "x", n.inputs());
        core::RowMatrix y;
        {
          py::gil_scoped_release release;
          y = n.evaluate(xm);
        }
        return y;
      }, py::arg("x"), "Outputs in (0, 1), one row per row of x.");

  m.def("network_error", [](const Network& net, const py::object& x, const py::object& t,
                            double weight_decay, bool gradient) -> py::object {
    const core::RowMatrix xm = matrix_arg(x, "x", net.inputs());
    const core::RowMatrix tm = matrix_arg(t, "t", net.outputs());
    learn::CrossEntropyObjective f(net.inputs(), net.hidden(), net.outputs(), xm, tm, weight_decay);
    const core::Vector w = net.pack();
    core::Vector g;
    double e;
    {
      py::gil_scoped_release release;
      e = f(w, gradient ? &g : nullptr);
    }
    if (!gradient) return py::float_(e);
    return py::make_tuple(e, g);
  }, py::arg("network"), py::arg("x"), py::arg("t"), py::arg("weight_decay") = 0.0,
     py::arg("gradient") = false,
     "The error of SPEC 4 (mean relative cross-entropy + weight decay) of a network on (x, t); "
     "with gradient=True, (error, gradient over pack()'s layout).");

}

// The SCG solver over any objective, and one network trained on given data.
void bind_solver(py::module_& m) {
  m.def("minimise_scg", [](py::object f, const core::Vector& w0, int max_iterations,
                           double error_threshold, double step_tolerance, double error_tolerance,
                           py::object progress) {
    learn::ScgOptions opt;
    opt.max_iterations = max_iterations;
    opt.error_threshold = error_threshold;
    opt.step_tolerance = step_tolerance;
    opt.error_tolerance = error_tolerance;
    if (!progress.is_none()) {
      opt.progress = [progress](long step, long total, double value) -> bool {
        py::object r = progress(step, total, value);
        return r.is_none() ? true : r.cast<bool>();
      };
    }
    core::Vector w = w0;
    const learn::ScgReport rep = learn::minimise_scg(python_objective(f), w, opt);
    return py::make_tuple(w, scg_report_dict(rep));
  }, py::arg("f"), py::arg("w0"), py::arg("max_iterations") = 300,
     py::arg("error_threshold") = 0.0, py::arg("step_tolerance") = 1e-7,
     py::arg("error_tolerance") = 1e-9, py::arg("progress") = py::none(),
     "Minimises f(w) -> (value, gradient) by scaled conjugate gradients from w0; returns "
     "(w, report dict).");

  m.def("train_network", [](const Network& net, const py::object& x, const py::object& t,
                            double weight_decay, int max_iterations, double error_threshold,
                            double step_tolerance, double error_tolerance) {
    const core::RowMatrix xm = matrix_arg(x, "x", net.inputs());
    const core::RowMatrix tm = matrix_arg(t, "t", net.outputs());
    learn::CrossEntropyObjective f(net.inputs(), net.hidden(), net.outputs(), xm, tm, weight_decay);
    learn::ScgOptions opt;
    opt.max_iterations = max_iterations;
    opt.error_threshold = error_threshold;
    opt.step_tolerance = step_tolerance;
    opt.error_tolerance = error_tolerance;
    Network out = net;
    core::Vector w = net.pack();
    learn::ScgReport rep;
    {
      py::gil_scoped_release release;
      rep = learn::minimise_scg(f.as_function(), w, opt);
    }
    out.unpack(w);
    return py::make_tuple(out, scg_report_dict(rep));
  }, py::arg("network"), py::arg("x"), py::arg("t"), py::arg("weight_decay") = 0.0,
     py::arg("max_iterations") = 300, py::arg("error_threshold") = 0.0,
     py::arg("step_tolerance") = 1e-7, py::arg("error_tolerance") = 1e-9,
     "Trains one network on (x, t) by SCG from its current weights (GIL released); returns "
     "(trained network, report dict). x is used as given (standardise it first).");

  m.def("check_gradient", [](py::object f, const core::Vector& w, double step) {
    const learn::GradientCheck c = learn::check_gradient(python_objective(f), w, step);
    py::dict d;
    d["max_abs_error"] = c.max_abs_error;
    d["max_rel_error"] = c.max_rel_error;
    d["worst_index"] = c.worst_index;
    d["analytic"] = c.analytic;
    d["numeric"] = c.numeric;
    return d;
  }, py::arg("f"), py::arg("w"), py::arg("step") = 1e-5);

}

void bind_model(py::module_& m) {
  py::class_<HandModel>(m, "HandModel",
                        "The networks and motion statistics of one hand (with learn.peak_model 1 the peak model is "
                        "temporal_trees and temporal is an empty network).")
      .def_readonly("temporal", &HandModel::temporal)
      .def_property_readonly("temporal_trees", [](const HandModel& h) -> py::object {
        if (h.temporal_trees.empty()) return py::none();
        py::dict d;
        d["inputs"] = h.temporal_trees.inputs;
        d["base"] = h.temporal_trees.base;
        d["trees"] = h.temporal_trees.trees.size();
        std::size_t nodes = 0;
        for (const auto& t : h.temporal_trees.trees) nodes += t.size();
        d["nodes"] = nodes;
        d["context_trees"] = h.temporal_context.trees.size();  // learn.peak_context 1: the second stage
        return d;
      }, "The peak model of learn.peak_model 1 in brief {inputs, base, trees, nodes, context_trees}; None with "
         "a network.")
      .def_readonly("spatial", &HandModel::spatial)
      .def_property_readonly("temporal_mean", [](const HandModel& h) { return h.temporal_norm.mean; })
      .def_property_readonly("temporal_scale", [](const HandModel& h) { return h.temporal_norm.scale; })
      .def_property_readonly("spatial_mean", [](const HandModel& h) { return h.spatial_norm.mean; })
      .def_property_readonly("spatial_scale", [](const HandModel& h) { return h.spatial_norm.scale; })
      .def_property_readonly("target_scale", [](const HandModel& h) { return core::Vector(h.target_scale); })
      .def_readonly("arm_length", &HandModel::arm_length)
      .def_readonly("v_max", &HandModel::v_max)
      .def_readonly("a_max", &HandModel::a_max)
      .def_property_readonly("centre", [](const HandModel& h) { return core::Vector(h.centre); })
      .def_readonly("depth_mean_rad", &HandModel::depth_mean_rad, "the examples' peaks out of the frontal plane, rad")
      .def_readonly("depth_sd_rad", &HandModel::depth_sd_rad, "their spread, rad")
      .def_readonly("trained", &HandModel::trained);

  py::class_<Model>(m, "Model", "A trained model (SPEC 4); plain versioned JSON.")
      .def(py::init<>())
      .def_readonly("version", &Model::version)
      .def_readonly("window_frames", &Model::window_frames)
      .def_property_readonly("music", [](const Model& mo) { return mo.music; })
      .def_property_readonly("motion", [](const Model& mo) { return mo.motion; })
      .def_property_readonly("learn", [](const Model& mo) { return mo.learn; })
      .def_property_readonly("left", [](const Model& mo) -> const HandModel& { return mo.left; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("right", [](const Model& mo) -> const HandModel& { return mo.right; },
                             py::return_value_policy::reference_internal)
      .def("hand", [](const Model& mo, const py::object& h) -> const HandModel& {
        return mo.hand(hand_index(h));
      }, py::arg("hand"), py::return_value_policy::reference_internal)
      .def_property_readonly("report", [](const Model& mo) { return report_dict(mo.report); })
      .def("to_json", [](const Model& mo) { return learn::model_to_json(mo); })
      .def_static("from_json", [](const std::string& text, const std::string& source) {
        return learn::model_from_json(text, source);
      }, py::arg("text"), py::arg("source") = "")
      .def("save", [](const Model& mo, const std::string& path) {
        py::gil_scoped_release release;
        learn::save_model(mo, path);
      }, py::arg("path"), "Writes the JSON atomically (temporary file, then rename).")
      .def("predict", [](const Model& mo, const py::object& hand, const py::object& spatial,
                         const py::object& temporal) {
        const int h = hand_index(hand);
        const core::RowMatrix s = matrix_arg(spatial, "spatial", learn::spatial_inputs(mo.music));
        const core::RowMatrix t = matrix_arg(temporal, "temporal", learn::temporal_inputs(mo.music));
        learn::Prediction p;
        {
          py::gil_scoped_release release;
          p = mo.predict(h, s, t);
        }
        return prediction_dict(p);
      }, py::arg("hand"), py::arg("spatial"), py::arg("temporal"),
         "The networks' outputs per frame {peak, mu_m, sigma_m, mu_v, sigma_v} (metres, metres^2) for "
         "hand 'left'/'right' (or 0/1) from frames x 41 spatial and frames x 22 temporal inputs (each + 13 note cues when model.music.note_cues).")
      .def("onset_peaks", [](const Model& mo, const py::object& hand, const py::object& temporal,
                             const std::vector<long long>& frames, double fps) {
        const int h = hand_index(hand);
        const core::RowMatrix t = matrix_arg(temporal, "temporal", learn::temporal_inputs(mo.music));
        const std::vector<Eigen::Index> f(frames.begin(), frames.end());
        py::gil_scoped_release release;
        return mo.onset_peaks(h, t, f, fps);
      }, py::arg("hand"), py::arg("temporal"), py::arg("frames"), py::arg("fps"),
         "The peak trees' output at the onset frames (ascending rows of temporal), with "
         "learn.peak_context 1 the second stage's (learn/model.h).")
      .def("predicted_curves", [](const Model& mo, const py::object& hand, const music::Features& features) {
        const int h = hand_index(hand);
        if (!mo.hand(h).trained) bad("hand", "this hand of the model was not trained");
        learn::Prediction p;
        {
          py::gil_scoped_release release;
          p = generate::predicted_curves(mo, h, features);
        }
        return prediction_dict(p);
      }, py::arg("hand"), py::arg("features"),
         "The curves generation follows, per frame {peak, mu_m, sigma_m, mu_v, sigma_v}, from music.Features: "
         "predict(), except that a model trained at onset groups (learn.peak_rows 1) gives peak(t) at the "
         "onsets (generate/model_generation.h).")
      .def("__repr__", [](const Model& mo) {
        return "<Model v" + std::to_string(mo.version) + ", " + std::to_string(mo.learn.hidden_units) +
               " hidden units, left " + (mo.left.trained ? "trained" : "untrained") + ", right " +
               (mo.right.trained ? "trained" : "untrained") + ">";
      });

  m.def("load_model", [](const std::string& path) {
    py::gil_scoped_release release;
    return learn::load_model(path);
  }, py::arg("path"));
}

// Training input kept native from the analysis to train(); Python sees it
// through array accessors only.
void bind_training_input(py::module_& m) {
  py::class_<learn::PieceData>(m, "PieceData",
                               "The training input of one piece: music features and per-hand targets.")
      .def(py::init(&piece_data), py::arg("features"), py::arg("targets"), py::arg("peak_dt_s") = 0.1,
           "From music.Features and the motion analysis' PieceTargets of the same frames (a hand "
           "without a valid frame has no targets); peak_dt_s (MotionParams.peak_dt_s) for the onset "
           "groups' peak targets (learn.peak_targets 1).")
      .def_property_readonly("frames", [](const learn::PieceData& p) { return p.spatial.rows(); })
      .def_readonly("spatial", &learn::PieceData::spatial)
      .def_readonly("temporal", &learn::PieceData::temporal)
      .def_property_readonly("onset_frames", [](const learn::PieceData& p) {
        std::vector<long long> v(p.onset_frames.begin(), p.onset_frames.end());
        return to_numpy(v);
      }, "The frames of the music's onset groups (the temporal rows under learn.peak_rows 1).")
      .def("hand_targets", [](const learn::PieceData& p, const py::object& hand) {
        return hand_targets_dict(hand_index(hand) == 0 ? p.left : p.right);
      }, py::arg("hand"), "None, or {mu_m, sigma_m, mu_v, sigma_v, peak, valid} arrays (copies).")
      .def("onset_peak", [](const learn::PieceData& p, const py::object& hand) -> py::object {
        const learn::HandTargetData& t = hand_index(hand) == 0 ? p.left : p.right;
        if (t.valid.empty()) return py::none();
        return py::cast(core::Vector(t.onset_peak));
      }, py::arg("hand"), "None, or the peak target of each onset frame under learn.peak_targets 1.")
      .def("keep_frames", [](const learn::PieceData& p, const py::object& mask) {
        return learn::keep_frames(p, mask_arg(mask));
      }, py::arg("mask"), "A copy whose frames stay valid only where mask (one entry per frame) is true.");
  py::class_<learn::MotionStats>(m, "MotionStats", "The window S and per-hand limits, centre and arm length.")
      .def(py::init(&motion_stats), py::arg("analysis"), "From a motion.Analysis.")
      .def_readonly("window_frames", &learn::MotionStats::window_frames);
}

void bind_train(py::module_& m) {
  m.def("train", [](const py::list& pieces, const py::object& stats, py::object music,
                    py::object motion, py::object learn_params, py::object progress) {
    std::vector<learn::PieceData> data;
    data.reserve(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) data.push_back(piece_arg(pieces[i], i));
    const learn::MotionStats ms = stats_arg(stats);
    const core::MusicParams mp = music.is_none() ? core::MusicParams{} : music.cast<core::MusicParams>();
    const core::MotionParams mop =
        motion.is_none() ? core::MotionParams{} : motion.cast<core::MotionParams>();
    const core::LearnParams lp =
        learn_params.is_none() ? core::LearnParams{} : learn_params.cast<core::LearnParams>();
    const core::ProgressFn fn = wrap_progress(progress);
    py::gil_scoped_release release;
    return learn::train(data, ms, mp, mop, lp, fn);
  }, py::arg("pieces"), py::arg("stats"), py::arg("music") = py::none(),
     py::arg("motion") = py::none(), py::arg("learn") = py::none(),
     py::arg("progress") = py::none(),
     "Trains all networks of a model with the GIL released.\n\n"
     "pieces: list of PieceData, or of dicts {spatial: frames x 41, temporal: frames x 22 (each + 13 with "
     "music.note_cues), optional onset_frames (the temporal rows under learn.peak_rows 1), left/right: None or "
     "{valid: frames, targets: frames x 5 (mu_m, sigma_m, mu_v, sigma_v, peak) or those five "
     "arrays by name}}. stats: a MotionStats, or {window_frames, left/right: {arm_length, v_max, a_max, "
     "centre}}. "
     "progress(step, total, error) -> bool, called from worker threads; False cancels "
     "(MidiMotionError kind 'cancelled').");
}

}  // namespace

void bind_learn(py::module_& m) {
  m.attr("TEMPORAL_INPUTS") = learn::kTemporalInputs;
  m.attr("SPATIAL_INPUTS") = learn::kSpatialInputs;
  m.attr("MODEL_VERSION") = learn::kModelVersion;
  m.attr("MODEL_FORMAT") = learn::kModelFormat;
  m.attr("AT_PEAK") = learn::kAtPeak;
  bind_network(m);
  bind_solver(m);
  bind_model(m);
  bind_training_input(m);
  bind_train(m);
}

}  // namespace midimotion::python
