// A trained model (SPEC 4): per hand a temporal network (22 music inputs ->
// peak probability; or boosted trees, learn.peak_model 1, trees.h) and a spatial network (41 inputs -> mu_m, sigma_m, mu_v,
// sigma_v), the normalisation of their inputs and outputs, the performer's
// motion statistics, every parameter of the analyses that produced the
// training data, and the training report. Saved as versioned plain JSON.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "midimotion/core/params.h"
#include "midimotion/core/types.h"
#include "midimotion/learn/mlp.h"
#include "midimotion/learn/trees.h"

namespace midimotion::learn {

constexpr int kTemporalInputs = 22;
constexpr int kSpatialInputs = 41;
constexpr int kSpatialOutputs = 4;  // mu_m, sigma_m, mu_v, sigma_v
constexpr int kModelVersion = 1;

// Inputs of each network under the music parameters: the thesis's, plus the
// note-level cues when music.note_cues is set.
inline int spatial_inputs(const core::MusicParams& music) { return kSpatialInputs + music.spatial_cue_inputs(); }
inline int temporal_inputs(const core::MusicParams& music) { return kTemporalInputs + music.temporal_cue_inputs(); }
constexpr const char* kModelFormat = "midimotion-model";

// x' = (x - mean) / scale per input column; a constant column has scale 1.
struct Standardisation {
  core::Vector mean;
  core::Vector scale;  // > 0
  // Mean and standard deviation of the columns of x (population deviation).
  static Standardisation fit(const core::RowMatrix& x);
  core::RowMatrix apply(const core::RowMatrix& x) const;
};

// How the training of one network went.
struct NetworkReport {
  bool trained = false;
  long rows = 0;               // training examples (frames)
  int iterations = 0;
  int successful_steps = 0;
  double initial_error = 0.0;  // error of the initial weights
  double final_error = 0.0;    // mean error per frame (relative cross-entropy + decay; trees: squared)
  long function_evaluations = 0;
  long gradient_evaluations = 0;
  std::string stop_reason;     // a stop_reason_name(), "" when not trained
  double seconds = 0.0;        // wall time of this network's training
};

struct HandReport {
  NetworkReport temporal, spatial;
  // The hand's usable frames (valid, after the takes' trims), from which
  // each network's rows are taken (all of them, or those that
  // learn.peak_rows / amplitude_rows select); -1 in a model file written
  // before the field (the spatial rows were all of them then, unless
  // amplitude_rows was 1).
  long usable_frames = -1;
};

struct TrainingReport {
  HandReport left, right;
  int pieces = 0;         // pieces of the example set
  long frames = 0;        // frames of all pieces (before masking)
  int threads = 0;        // worker threads used
  double seconds = 0.0;   // wall time of the whole training
};

struct HandModel {
  Network temporal;              // 22 -> H -> 1 (learn.peak_model 0)
  TreeEnsemble temporal_trees;   // the peak model instead, learn.peak_model 1 (then temporal is unused)
  // learn.peak_context 1: the second stage, on the standardised temporal
  // inputs and the kPeakContextInputs columns of learn/peak_context.h.
  TreeEnsemble temporal_context;
  Network spatial;               // 41 -> H -> 4
  Standardisation temporal_norm;  // of the 22 temporal inputs
  Standardisation spatial_norm;   // of the 41 spatial inputs
  // Spatial targets were divided by these (metres, metres, m^2, m^2) so they
  // lie in [0, 1]; predictions are multiplied back.
  Eigen::Vector4d target_scale = Eigen::Vector4d::Ones();
  double arm_length = 0.0;       // performer's shoulder-to-wrist length, metres (0 = unknown)
  double v_max = 0.0;            // speed percentile of the examples, m/s
  double a_max = 0.0;            // acceleration percentile, m/s^2
  core::Vec3 centre = core::Vec3::Zero();  // global motion centre, body frame, metres
  // Elevation of the examples' peaks out of the frontal plane (motion/
  // analysis.h): mean in [-pi/2, pi/2] and standard deviation >= 0, radians;
  // both 0 (flat, the thesis) in a model file without them.
  double depth_mean_rad = 0.0, depth_sd_rad = 0.0;
  bool trained = false;          // false when the examples had no motion of this hand
};

// Per frame predictions in the targets' units.
struct Prediction {
  core::Vector peak;     // probability of a motion peak within +- dt, [0, 1]
  core::Vector mu_m;     // metres
  core::Vector sigma_m;  // metres
  core::Vector mu_v;     // metres^2
  core::Vector sigma_v;  // metres^2
};

struct Model {
  int version = kModelVersion;
  core::MusicParams music;
  core::MotionParams motion;
  core::LearnParams learn;
  int window_frames = 0;  // S of the examples (frames at learn.fps)
  HandModel left, right;
  TrainingReport report;

  HandModel& hand(int index);  // 0 left, 1 right; kInvalidArgument otherwise
  const HandModel& hand(int index) const;

  // Predictions for hand 0 (left) or 1 (right) from the music features of a
  // piece (frames x 41 and frames x 22, same frame count): the models'
  // outputs on every frame. For a model trained at onset groups
  // (learn.peak_rows 1) the peak(t) that generation follows is
  // generate::predicted_curves, not this. Throws kInvalidArgument on wrong
  // shapes, kInvalidData if the hand is untrained (or, learn.peak_model 1,
  // has no trees of its inputs).
  Prediction predict(int hand, const core::RowMatrix& spatial, const core::RowMatrix& temporal) const;

  // The peak model's output in [0, 1] at the onset frames `frames`
  // (ascending rows of temporal, at frame / fps seconds) of a hand trained
  // with learn.peak_model 1: the trees' output there, or with
  // learn.peak_context 1 the second stage's, which also sees the first
  // stage's outputs at the neighbouring frames. Throws as predict, and
  // kInvalidArgument for a frame outside temporal.
  core::Vector onset_peaks(int hand, const core::RowMatrix& temporal, const std::vector<Eigen::Index>& frames,
                           double fps) const;

 private:
  void check_trained(int hand) const;
  void check_trees(int hand, Eigen::Index inputs) const;
};

// JSON (format "midimotion-model", version 1). model_from_json validates
// every field and throws core::Error (kNotFormat for a document that is not
// a model, kCorrupt otherwise) whose field is the JSON path of the offending
// value, e.g. "hands.left.spatial.w1[3][2]"; `source` becomes the path.
std::string model_to_json(const Model& model);
Model model_from_json(const std::string& text, const std::string& source = "");
// Atomic: writes a temporary file beside `path`, then renames it. kIo on failure.
void save_model(const Model& model, const std::string& path);
Model load_model(const std::string& path);

}  // namespace midimotion::learn
