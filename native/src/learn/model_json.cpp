// The model file: plain JSON, versioned, validated field by field on load.
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>

#include "midimotion/core/error.h"
#include "midimotion/core/file_io.h"
#include "midimotion/learn/model.h"
#include "midimotion/learn/peak_context.h"

namespace midimotion::learn {

namespace {

using json = nlohmann::json;

// ---- writing ---------------------------------------------------------------

[[noreturn]] void not_finite(const std::string& path) {
  core::Location where;
  where.field = path;
  throw core::Error(core::ErrorKind::kInvalidData, "is not a finite number; the model cannot be saved",
                    where);
}

json number(double v, const std::string& path) {
  if (!std::isfinite(v)) not_finite(path);
  return v;
}

json vector_json(const Eigen::Ref<const core::Vector>& v, const std::string& path) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(number(v[i], path + "[" + std::to_string(i) + "]"));
  return a;
}

json matrix_json(const core::RowMatrix& m, const std::string& path) {
  json a = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      row.push_back(number(m(i, j), path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]"));
    a.push_back(std::move(row));
  }
  return a;
}

template <class P>
json params_json(P p, const std::string& path) {
  json o = json::object();
  p.visit([&](const char* field, auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_floating_point_v<T>)
      o[field] = number(value, path + "." + field);
    else
      o[field] = value;
  });
  return o;
}

json network_json(const Network& net, const Standardisation& norm, const std::string& path) {
  json o = json::object();
  o["inputs"] = net.inputs();
  o["hidden"] = net.hidden();
  o["outputs"] = net.outputs();
  o["mean"] = vector_json(norm.mean, path + ".mean");
  o["scale"] = vector_json(norm.scale, path + ".scale");
  o["w1"] = matrix_json(net.w1, path + ".w1");
  o["b1"] = vector_json(net.b1, path + ".b1");
  o["w2"] = matrix_json(net.w2, path + ".w2");
  o["b2"] = vector_json(net.b2, path + ".b2");
  return o;
}

// {inputs, base, trees}: an ensemble whose inputs come standardised already.
json ensemble_json(const TreeEnsemble& e, const std::string& path) {
  json o = json::object();
  o["inputs"] = e.inputs;
  o["base"] = number(e.base, path + ".base");
  json trees = json::array();
  for (std::size_t k = 0; k < e.trees.size(); ++k) {
    const RegressionTree& t = e.trees[k];
    const std::string at = path + ".trees[" + std::to_string(k) + "]";
    json tj = json::object();
    tj["feature"] = t.feature;
    tj["left"] = t.left;
    tj["right"] = t.right;
    tj["threshold"] = vector_json(Eigen::Map<const core::Vector>(t.threshold.data(), static_cast<Eigen::Index>(t.size())),
                                  at + ".threshold");
    tj["value"] = vector_json(Eigen::Map<const core::Vector>(t.value.data(), static_cast<Eigen::Index>(t.size())),
                              at + ".value");
    trees.push_back(std::move(tj));
  }
  o["trees"] = std::move(trees);
  return o;
}

// The peak trees with their standardisation, and with learn.peak_context 1
// the second stage as "context".
json trees_json(const HandModel& h, bool context, const std::string& path) {
  json o = ensemble_json(h.temporal_trees, path);
  o["mean"] = vector_json(h.temporal_norm.mean, path + ".mean");
  o["scale"] = vector_json(h.temporal_norm.scale, path + ".scale");
  if (context) o["context"] = ensemble_json(h.temporal_context, path + ".context");
  return o;
}

json network_report_json(const NetworkReport& r, const std::string& path) {
  json o = json::object();
  o["trained"] = r.trained;
  o["rows"] = r.rows;
  o["iterations"] = r.iterations;
  o["successful_steps"] = r.successful_steps;
  o["initial_error"] = number(r.initial_error, path + ".initial_error");
  o["final_error"] = number(r.final_error, path + ".final_error");
  o["function_evaluations"] = r.function_evaluations;
  o["gradient_evaluations"] = r.gradient_evaluations;
  o["stop_reason"] = r.stop_reason;
  o["seconds"] = number(r.seconds, path + ".seconds");
  return o;
}

json hand_json(const HandModel& h, const core::LearnParams& learn, int temporal_inputs, const std::string& path) {
  const int peak_model = learn.peak_model;
  const bool context = learn.peak_context == 1;
  json o = json::object();
  o["trained"] = h.trained;
  o["arm_length"] = number(h.arm_length, path + ".arm_length");
  o["v_max"] = number(h.v_max, path + ".v_max");
  o["a_max"] = number(h.a_max, path + ".a_max");
  o["centre"] = vector_json(h.centre, path + ".centre");
  o["target_scale"] = vector_json(h.target_scale, path + ".target_scale");
  if (h.depth_mean_rad != 0.0 || h.depth_sd_rad != 0.0) {  // absent: flat (files of earlier builds)
    o["depth_mean_rad"] = number(h.depth_mean_rad, path + ".depth_mean_rad");
    o["depth_sd_rad"] = number(h.depth_sd_rad, path + ".depth_sd_rad");
  }
  if (h.trained) {
    const TreeEnsemble& trees = h.temporal_trees;
    const TreeEnsemble& second = h.temporal_context;
    if (peak_model == 1 && (trees.inputs != temporal_inputs || trees.trees.empty() ||
                            h.temporal_norm.mean.size() != temporal_inputs ||
                            (context && (second.inputs != temporal_inputs + kPeakContextInputs ||
                                         second.trees.empty())))) {
      core::Location where;
      where.field = path + ".temporal";
      throw core::Error(core::ErrorKind::kInvalidData,
                        "learn.peak_model is 1 but the hand has no peak trees of its " +
                            std::to_string(temporal_inputs) + " inputs; the model cannot be saved",
                        where);
    }
    o["temporal"] = peak_model == 1 ? trees_json(h, context, path + ".temporal")
                                    : network_json(h.temporal, h.temporal_norm, path + ".temporal");
    o["spatial"] = network_json(h.spatial, h.spatial_norm, path + ".spatial");
  }
  return o;
}

// ---- reading ---------------------------------------------------------------

// Where the parser is, as a JSON path ("hands.left.spatial.w1[3][2]"), kept
// from the parser's callbacks so that an error inside the text (a number
// beyond double's range) names the element it happened in.
class PathTracker {
 public:
  bool on(int /*depth*/, json::parse_event_t event, const json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start: stack_.push_back({false, {}, 0}); break;
      case E::array_start: stack_.push_back({true, {}, 0}); break;
      case E::key: if (!stack_.empty()) stack_.back().key = parsed.is_string() ? parsed.get<std::string>() : ""; break;
      case E::object_end:
      case E::array_end:
        if (!stack_.empty()) stack_.pop_back();
        completed();
        break;
      case E::value: completed(); break;
    }
    return true;
  }
  std::string path() const {
    std::string out;
    for (const auto& f : stack_) {
      if (f.array) {
        out += "[" + std::to_string(f.count) + "]";
      } else if (!f.key.empty()) {
        if (!out.empty()) out += ".";
        out += f.key;
      }
    }
    return out;
  }

 private:
  struct Level {
    bool array;
    std::string key;   // objects: the member being read
    long long count;   // arrays: elements completed, so the index of the one being read
  };
  void completed() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().count;
  }
  std::vector<Level> stack_;
};

json parse_document(const std::string& text, const std::string& source) {
  PathTracker tracker;
  try {
    return json::parse(text, [&tracker](int depth, json::parse_event_t event, json& parsed) {
      return tracker.on(depth, event, parsed);
    });
  } catch (const json::exception& e) {
    // parse_error (bad syntax) carries the byte; out_of_range (1e999) does not.
    core::Location where;
    where.path = source;
    where.field = tracker.path();
    if (const auto* pe = dynamic_cast<const json::parse_error*>(&e))
      where.byte_offset = static_cast<std::int64_t>(pe->byte) - (pe->byte > 0 ? 1 : 0);
    const bool syntax = dynamic_cast<const json::parse_error*>(&e) != nullptr;
    throw core::Error(syntax ? core::ErrorKind::kNotFormat : core::ErrorKind::kCorrupt,
                      syntax ? std::string("not a model file: the text is not JSON (") + e.what() + ")"
                             : std::string("the model file holds a value this build cannot read (") + e.what() + ")",
                      where);
  }
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message,
                         core::ErrorKind kind = core::ErrorKind::kCorrupt) const {
    core::Location where;
    where.path = source_;
    where.field = path;
    throw core::Error(kind, message, where);
  }

  const json& member(const json& obj, const std::string& path, const char* key) const {
    const std::string at = path.empty() ? key : path + "." + key;
    if (!obj.is_object()) fail(path, "must be an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(at, "is missing");
    return *it;
  }

  void only_keys(const json& obj, const std::string& path,
                 std::initializer_list<const char*> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known = known || it.key() == k;
      if (!known) fail(path.empty() ? it.key() : path + "." + it.key(), "is not a field of this object");
    }
  }

  double real(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "must be a finite number");
    return d;
  }

  long long integer(const json& v, const std::string& path, long long lo, long long hi) const {
    if (!v.is_number_integer()) fail(path, "must be an integer");
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail(path, "must be at most " + std::to_string(hi));
    const long long i = v.get<long long>();
    if (i < lo || i > hi)
      fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return i;
  }

  bool boolean(const json& v, const std::string& path) const {
    if (!v.is_boolean()) fail(path, "must be true or false");
    return v.get<bool>();
  }

  std::string string(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "must be a string");
    return v.get<std::string>();
  }

  core::Vector vector(const json& v, const std::string& path, Eigen::Index size) const {
    if (!v.is_array()) fail(path, "must be an array of " + std::to_string(size) + " numbers");
    if (static_cast<Eigen::Index>(v.size()) != size)
      fail(path, "must have " + std::to_string(size) + " entries, has " + std::to_string(v.size()));
    core::Vector out(size);
    for (Eigen::Index i = 0; i < size; ++i) out[i] = real(v[i], path + "[" + std::to_string(i) + "]");
    return out;
  }

  core::RowMatrix matrix(const json& v, const std::string& path, Eigen::Index rows,
                         Eigen::Index cols) const {
    const std::string shape = std::to_string(rows) + " x " + std::to_string(cols);
    if (!v.is_array()) fail(path, "must be an array of " + std::to_string(rows) + " rows (" + shape + ")");
    if (static_cast<Eigen::Index>(v.size()) != rows)
      fail(path, "must have " + std::to_string(rows) + " rows (" + shape + "), has " +
                     std::to_string(v.size()));
    core::RowMatrix out(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      const json& row = v[i];
      if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
        fail(at, "must be an array of " + std::to_string(cols) + " numbers (" + shape + ")");
      for (Eigen::Index j = 0; j < cols; ++j)
        out(i, j) = real(row[j], at + "[" + std::to_string(j) + "]");
    }
    return out;
  }

  template <class P>
  P params(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "must be an object");
    P p;
    p.visit([&](const char* field, auto& value) {
      using T = std::decay_t<decltype(value)>;
      // [D] Fields added after version 1 keep their struct default (the
      // thesis's behaviour) when a file written before them lacks them.
      const std::string name(field);
      if ((name == "note_cues" || name == "piece_normalise" || name == "preset" ||
           name == "peak_sampling" || name == "amplitude_sampling" ||
           name == "peak_power" || name == "metric_cues" || name == "causal" || name == "pedal_cues" ||
           name == "peak_rows" || name == "peak_model" || name == "peak_targets" || name == "peak_context" ||
           name == "amplitude_rows" || name == "hump_windows" || name == "tree_rounds" ||
           name == "tree_depth" || name == "tree_shrinkage" || name == "tree_min_leaf") &&
          !v.contains(field))
        return;
      const json& f = member(v, path, field);
      const std::string at = path + "." + field;
      if constexpr (std::is_same_v<T, bool>) {
        value = boolean(f, at);
      } else if constexpr (std::is_same_v<T, std::uint64_t>) {
        if (!f.is_number_unsigned() && !(f.is_number_integer() && f.get<long long>() >= 0))
          fail(at, "must be a non-negative integer");
        value = f.get<std::uint64_t>();
      } else if constexpr (std::is_integral_v<T>) {
        value = static_cast<T>(integer(f, at, std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
      } else {
        value = real(f, at);
      }
    });
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool known = false;
      p.visit([&](const char* field, auto&) { known = known || it.key() == field; });
      if (!known) fail(path + "." + it.key(), "is not a parameter of this stage");
    }
    try {
      p.validate();
    } catch (const core::Error& e) {
      std::string field = e.where().field;
      const auto dot = field.find('.');
      if (dot != std::string::npos) field = field.substr(dot + 1);
      fail(path + "." + field, e.message());
    }
    return p;
  }

  void network(const json& v, const std::string& path, int inputs, int hidden, int outputs,
               Network& net, Standardisation& norm) const {
    if (!v.is_object()) fail(path, "must be an object");
    only_keys(v, path, {"inputs", "hidden", "outputs", "mean", "scale", "w1", "b1", "w2", "b2"});
    if (integer(member(v, path, "inputs"), path + ".inputs", 1, 1 << 20) != inputs)
      fail(path + ".inputs", "must be " + std::to_string(inputs));
    if (integer(member(v, path, "hidden"), path + ".hidden", 1, 1 << 20) != hidden)
      fail(path + ".hidden", "must equal learn.hidden_units (" + std::to_string(hidden) + ")");
    if (integer(member(v, path, "outputs"), path + ".outputs", 1, 1 << 20) != outputs)
      fail(path + ".outputs", "must be " + std::to_string(outputs));
    net = Network(inputs, hidden, outputs);
    norm.mean = vector(member(v, path, "mean"), path + ".mean", inputs);
    norm.scale = vector(member(v, path, "scale"), path + ".scale", inputs);
    for (Eigen::Index i = 0; i < inputs; ++i)
      if (!(norm.scale[i] > 0.0)) fail(path + ".scale[" + std::to_string(i) + "]", "must be > 0");
    net.w1 = matrix(member(v, path, "w1"), path + ".w1", inputs, hidden);
    net.b1 = vector(member(v, path, "b1"), path + ".b1", hidden);
    net.w2 = matrix(member(v, path, "w2"), path + ".w2", hidden, outputs);
    net.b2 = vector(member(v, path, "b2"), path + ".b2", outputs);
  }

  // The peak trees (and, with `context`, their second stage) of a hand.
  void trees(const json& v, const std::string& path, int inputs, bool context, HandModel& h) const {
    if (!v.is_object()) fail(path, "must be an object");
    only_keys(v, path, {"inputs", "mean", "scale", "base", "trees", "context"});
    ensemble(v, path, inputs, h.temporal_trees);
    h.temporal_norm.mean = vector(member(v, path, "mean"), path + ".mean", inputs);
    h.temporal_norm.scale = vector(member(v, path, "scale"), path + ".scale", inputs);
    for (Eigen::Index i = 0; i < inputs; ++i)
      if (!(h.temporal_norm.scale[i] > 0.0)) fail(path + ".scale[" + std::to_string(i) + "]", "must be > 0");
    if (context) {
      const json& c = member(v, path, "context");
      if (!c.is_object()) fail(path + ".context", "must be an object");
      only_keys(c, path + ".context", {"inputs", "base", "trees"});
      ensemble(c, path + ".context", inputs + kPeakContextInputs, h.temporal_context);
    } else if (v.contains("context")) {
      fail(path + ".context", "is present but learn.peak_context is 0");
    }
  }

  // inputs, base and the trees of one ensemble of boosted trees: every
  // node's children come after it and inside its tree, so evaluation always
  // ends at a leaf.
  void ensemble(const json& v, const std::string& path, int inputs, TreeEnsemble& e) const {
    if (integer(member(v, path, "inputs"), path + ".inputs", 1, 1 << 20) != inputs)
      fail(path + ".inputs", "must be " + std::to_string(inputs));
    e.inputs = inputs;
    e.base = real(member(v, path, "base"), path + ".base");
    const json& list = member(v, path, "trees");
    if (!list.is_array() || list.empty()) fail(path + ".trees", "must be a non-empty array of trees");
    e.trees.clear();
    for (std::size_t k = 0; k < list.size(); ++k)
      e.trees.push_back(tree(list[k], path + ".trees[" + std::to_string(k) + "]", inputs));
  }

  RegressionTree tree(const json& v, const std::string& path, int inputs) const {
    if (!v.is_object()) fail(path, "must be an object");
    only_keys(v, path, {"feature", "threshold", "left", "right", "value"});
    const json& feature = member(v, path, "feature");
    if (!feature.is_array() || feature.empty()) fail(path + ".feature", "must be a non-empty array");
    const auto n = static_cast<Eigen::Index>(feature.size());
    const core::Vector threshold = vector(member(v, path, "threshold"), path + ".threshold", n);
    const core::Vector value = vector(member(v, path, "value"), path + ".value", n);
    const json& left = member(v, path, "left");
    const json& right = member(v, path, "right");
    for (const auto& [a, name] : {std::pair<const json*, const char*>{&left, "left"}, {&right, "right"}})
      if (!a->is_array() || static_cast<Eigen::Index>(a->size()) != n)
        fail(path + "." + name, "must have " + std::to_string(n) + " entries");
    RegressionTree t;
    for (Eigen::Index k = 0; k < n; ++k) {
      const std::string at = "[" + std::to_string(k) + "]";
      const int f = static_cast<int>(integer(feature[k], path + ".feature" + at, -1, inputs - 1));
      const long long lo = f < 0 ? -1 : k + 1, hi = f < 0 ? -1 : n - 1;
      t.feature.push_back(f);
      t.left.push_back(static_cast<int>(integer(left[k], path + ".left" + at, lo, hi)));
      t.right.push_back(static_cast<int>(integer(right[k], path + ".right" + at, lo, hi)));
      t.threshold.push_back(threshold[k]);
      t.value.push_back(value[k]);
    }
    return t;
  }

  NetworkReport network_report(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "must be an object");
    only_keys(v, path, {"trained", "rows", "iterations", "successful_steps", "initial_error",
                        "final_error", "function_evaluations", "gradient_evaluations",
                        "stop_reason", "seconds"});
    NetworkReport r;
    constexpr long long kBig = 1LL << 50;
    r.trained = boolean(member(v, path, "trained"), path + ".trained");
    r.rows = static_cast<long>(integer(member(v, path, "rows"), path + ".rows", 0, kBig));
    r.iterations = static_cast<int>(integer(member(v, path, "iterations"), path + ".iterations", 0, 1 << 30));
    r.successful_steps = static_cast<int>(
        integer(member(v, path, "successful_steps"), path + ".successful_steps", 0, 1 << 30));
    r.initial_error = real(member(v, path, "initial_error"), path + ".initial_error");
    r.final_error = real(member(v, path, "final_error"), path + ".final_error");
    r.function_evaluations = static_cast<long>(
        integer(member(v, path, "function_evaluations"), path + ".function_evaluations", 0, kBig));
    r.gradient_evaluations = static_cast<long>(
        integer(member(v, path, "gradient_evaluations"), path + ".gradient_evaluations", 0, kBig));
    r.stop_reason = string(member(v, path, "stop_reason"), path + ".stop_reason");
    if (!r.stop_reason.empty() && r.stop_reason != "max_iterations" &&
        r.stop_reason != "error_threshold" && r.stop_reason != "converged" &&
        r.stop_reason != "cancelled")
      fail(path + ".stop_reason", "'" + r.stop_reason + "' is not a stop reason");
    r.seconds = real(member(v, path, "seconds"), path + ".seconds");
    if (r.seconds < 0) fail(path + ".seconds", "must be >= 0");
    return r;
  }

  // The peaks' elevation, optional (0 and 0 without it).
  void depth(const json& v, const std::string& path, HandModel& h) const {
    if (v.contains("depth_mean_rad")) h.depth_mean_rad = real(v["depth_mean_rad"], path + ".depth_mean_rad");
    if (v.contains("depth_sd_rad")) h.depth_sd_rad = real(v["depth_sd_rad"], path + ".depth_sd_rad");
    if (std::abs(h.depth_mean_rad) > 1.5707963267948966)
      fail(path + ".depth_mean_rad", "must be within [-pi/2, pi/2]");
    if (!(h.depth_sd_rad >= 0.0) || h.depth_sd_rad > 3.2) fail(path + ".depth_sd_rad", "must be within [0, pi]");
  }

  void hand(const json& v, const std::string& path, const core::LearnParams& learn, const core::MusicParams& music,
            HandModel& h) const {
    const int hidden = learn.hidden_units;
    if (!v.is_object()) fail(path, "must be an object");
    only_keys(v, path, {"trained", "arm_length", "v_max", "a_max", "centre", "target_scale",
                        "depth_mean_rad", "depth_sd_rad", "temporal", "spatial"});
    h.trained = boolean(member(v, path, "trained"), path + ".trained");
    h.arm_length = real(member(v, path, "arm_length"), path + ".arm_length");
    if (h.arm_length < 0) fail(path + ".arm_length", "must be >= 0");
    h.v_max = real(member(v, path, "v_max"), path + ".v_max");
    if (h.v_max < 0) fail(path + ".v_max", "must be >= 0");
    h.a_max = real(member(v, path, "a_max"), path + ".a_max");
    if (h.a_max < 0) fail(path + ".a_max", "must be >= 0");
    h.centre = vector(member(v, path, "centre"), path + ".centre", 3);
    depth(v, path, h);
    h.target_scale = vector(member(v, path, "target_scale"), path + ".target_scale", 4);
    for (int k = 0; k < 4; ++k)
      if (!(h.target_scale[k] > 0.0))
        fail(path + ".target_scale[" + std::to_string(k) + "]", "must be > 0");
    if (h.trained) {
      if (learn.peak_model == 1)
        trees(member(v, path, "temporal"), path + ".temporal", temporal_inputs(music), learn.peak_context == 1, h);
      else
        network(member(v, path, "temporal"), path + ".temporal", temporal_inputs(music), hidden, 1,
                h.temporal, h.temporal_norm);
      network(member(v, path, "spatial"), path + ".spatial", spatial_inputs(music), hidden,
              kSpatialOutputs, h.spatial, h.spatial_norm);
    } else if (v.contains("temporal") || v.contains("spatial")) {
      fail(path + ".trained", "is false but networks are present");
    }
  }

 private:
  std::string source_;
};

Model model_from_document(const json& doc, const Reader& rd);

}  // namespace

std::string model_to_json(const Model& m) {
  json o = json::object();
  o["format"] = kModelFormat;
  o["version"] = kModelVersion;
  o["music"] = params_json(m.music, "music");
  o["motion"] = params_json(m.motion, "motion");
  o["learn"] = params_json(m.learn, "learn");
  o["window_frames"] = m.window_frames;
  o["hands"] = json::object();
  o["hands"]["left"] = hand_json(m.left, m.learn, temporal_inputs(m.music), "hands.left");
  o["hands"]["right"] = hand_json(m.right, m.learn, temporal_inputs(m.music), "hands.right");
  json r = json::object();
  r["pieces"] = m.report.pieces;
  r["frames"] = m.report.frames;
  r["threads"] = m.report.threads;
  r["seconds"] = number(m.report.seconds, "report.seconds");
  for (int h = 0; h < 2; ++h) {
    const HandReport& hr = h == 0 ? m.report.left : m.report.right;
    const std::string name = h == 0 ? "left" : "right";
    r[name]["temporal"] = network_report_json(hr.temporal, "report." + name + ".temporal");
    r[name]["spatial"] = network_report_json(hr.spatial, "report." + name + ".spatial");
    r[name]["usable_frames"] = hr.usable_frames;
  }
  o["report"] = std::move(r);
  return o.dump(1);
}

Model model_from_json(const std::string& text, const std::string& source) {
  const Reader rd(source);
  const json doc = parse_document(text, source);
  try {
    return model_from_document(doc, rd);
  } catch (const json::exception& e) {
    // Every access is checked before it is made; this is the net under them.
    core::Location where;
    where.path = source;
    throw core::Error(core::ErrorKind::kCorrupt, std::string("unexpected model content (") + e.what() + ")", where);
  }
}

namespace {

Model model_from_document(const json& doc, const Reader& rd) {
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != kModelFormat)
    rd.fail("format", std::string("not a model file: expected \"format\": \"") + kModelFormat + "\"",
            core::ErrorKind::kNotFormat);
  const long long version = rd.integer(rd.member(doc, "", "version"), "version", 0, 1 << 30);
  if (version != kModelVersion)
    rd.fail("version", "model format version " + std::to_string(version) +
                           " is not supported (this build reads version " +
                           std::to_string(kModelVersion) + ")",
            core::ErrorKind::kUnsupported);
  rd.only_keys(doc, "", {"format", "version", "music", "motion", "learn", "window_frames", "hands", "report"});
  Model m;
  m.version = static_cast<int>(version);
  m.music = rd.params<core::MusicParams>(rd.member(doc, "", "music"), "music");
  m.motion = rd.params<core::MotionParams>(rd.member(doc, "", "motion"), "motion");
  m.learn = rd.params<core::LearnParams>(rd.member(doc, "", "learn"), "learn");
  m.window_frames = static_cast<int>(
      rd.integer(rd.member(doc, "", "window_frames"), "window_frames", 0, 1 << 30));
  const json& hands = rd.member(doc, "", "hands");
  rd.only_keys(hands, "hands", {"left", "right"});
  rd.hand(rd.member(hands, "hands", "left"), "hands.left", m.learn, m.music, m.left);
  rd.hand(rd.member(hands, "hands", "right"), "hands.right", m.learn, m.music, m.right);
  const json& r = rd.member(doc, "", "report");
  rd.only_keys(r, "report", {"pieces", "frames", "threads", "seconds", "left", "right"});
  m.report.pieces = static_cast<int>(rd.integer(rd.member(r, "report", "pieces"), "report.pieces", 0, 1 << 30));
  m.report.frames = static_cast<long>(rd.integer(rd.member(r, "report", "frames"), "report.frames", 0, 1LL << 50));
  m.report.threads = static_cast<int>(rd.integer(rd.member(r, "report", "threads"), "report.threads", 0, 1 << 20));
  m.report.seconds = rd.real(rd.member(r, "report", "seconds"), "report.seconds");
  for (int h = 0; h < 2; ++h) {
    const std::string name = h == 0 ? "left" : "right";
    const std::string at = "report." + name;
    const json& hr = rd.member(r, "report", name.c_str());
    rd.only_keys(hr, at, {"temporal", "spatial", "usable_frames"});
    HandReport& out = h == 0 ? m.report.left : m.report.right;
    out.temporal = rd.network_report(rd.member(hr, at, "temporal"), at + ".temporal");
    out.spatial = rd.network_report(rd.member(hr, at, "spatial"), at + ".spatial");
    if (hr.contains("usable_frames"))  // optional: files written before it have none (-1)
      out.usable_frames = static_cast<long>(
          rd.integer(hr["usable_frames"], at + ".usable_frames", -1, 1LL << 50));
  }
  return m;
}

}  // namespace

void save_model(const Model& model, const std::string& path) {
  core::write_file_atomically(path, model_to_json(model));
}

Model load_model(const std::string& path) { return model_from_json(core::read_file(path), path); }

}  // namespace midimotion::learn
