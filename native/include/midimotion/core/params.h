// Parameters of every stage, with the SPEC's defaults.
//
// Each struct lists its fields once in visit(), which serialisers (the model
// JSON in learn/), the Python bindings and validate() use, so a field added
// here is saved, loaded and exposed without further edits. Every field's
// comment gives its unit and range; validate() throws core::Error
// (kInvalidArgument) naming the field and the rule it breaks.
#pragma once

#include <cstdint>
#include <string>

namespace midimotion::core {

// How a note's loudness behaves while it is held (SPEC 3, loudness).
enum class Sustain : int {
  kAuto = 0,         // from the General MIDI program: organ, strings, ensemble,
                     // brass, reed, pipe, synth lead and pad do not decay
  kDecaying = 1,     // l_j(t) = vel/127 * kappa^(t - on)
  kNonDecaying = 2,  // l_j(t) = vel/127 while held
};

// Number of note-level cue inputs appended to both networks' inputs when
// MusicParams::note_cues is 1 (music/features.h lists them).
inline constexpr int kNoteCueInputs = 13;
// Number of metric cue inputs appended after them when MusicParams::metric_cues is 1.
inline constexpr int kMetricCueInputs = 4;
// Number of sustain-pedal cue inputs appended after those when MusicParams::pedal_cues is 1.
inline constexpr int kPedalCueInputs = 2;

// Music analysis, SPEC 3. Times in seconds, pitches in semitones.
struct MusicParams {
  double window_s = 4.0;         // T_W: the whole window W = [t - T_W, t]; > 0
  double split2_s = 1.5;         // T_2: W1/W2 split at t - T_2; 0 < T_3 < T_2 < T_W
  double split3_s = 0.5;         // T_3: W2/W3 split at t - T_3
  double contour_smoothing_s = 0.3;  // width of the triangular moving average of p(t); >= 0
  double kappa = 0.5;            // loudness decay per second; 0 < kappa <= 1
  int sustain = static_cast<int>(Sustain::kAuto);  // a Sustain value
  double pitch_prominence = 1.0;     // semitones; > 0
  double loudness_prominence = 0.05; // loudness units; > 0
  double flag_dt_s = 0.1;        // dt: a flag is set within t +- dt; > 0
  double phrase_factor = 2.0;    // IOI above this times the mean IOI ends a phrase; > 1
  double missing_peak_cap_s = 8.0;   // value for a peak time that does not exist; > 0
  // 0: the thesis's inputs only (41 spatial, 22 temporal); 1: the note-level
  // cues of music/features.h appended to both. A model file without the
  // field is a thesis model (0).
  int note_cues = 0;
  // 1: each of the thesis's 41 + 22 inputs is standardised over the piece's
  // own frames (mean 0, sd 1; a constant column becomes 0), so a file's
  // tempo, register and velocity range do not read as style; 0: as the
  // thesis. A model file without the field: 0.
  int piece_normalise = 0;
  // 1: the metric cues of music/features.h (position in the beat and the
  // bar, metric strength, from the notes' beat grid) appended after the
  // note-level cues; 0: none. A model file without the field: 0.
  int metric_cues = 0;
  // 1: every input from the music heard up to the frame's time only
  // (music/causal_features.h lists each window that changes), for live
  // mode; 0: the whole file is known in advance. A model file without the
  // field: 0.
  int causal = 0;
  // 1: the sustain-pedal cues of music/features.h (the pedal held at the
  // nearest onset group, and the time from it to the nearest press)
  // appended to the temporal inputs after the metric cues; 0: none. Needs the whole file (causal
  // 0). A model file without the field: 0.
  int pedal_cues = 0;

  // Columns the cues add to the spatial and to the temporal inputs (the
  // pedal cues go to the temporal inputs only: music/features.h).
  int spatial_cue_inputs() const { return (note_cues ? kNoteCueInputs : 0) + (metric_cues ? kMetricCueInputs : 0); }
  int temporal_cue_inputs() const { return spatial_cue_inputs() + (pedal_cues ? kPedalCueInputs : 0); }

  template <class V>
  void visit(V&& v) {
    v("window_s", window_s);
    v("split2_s", split2_s);
    v("split3_s", split3_s);
    v("contour_smoothing_s", contour_smoothing_s);
    v("kappa", kappa);
    v("sustain", sustain);
    v("pitch_prominence", pitch_prominence);
    v("loudness_prominence", loudness_prominence);
    v("flag_dt_s", flag_dt_s);
    v("phrase_factor", phrase_factor);
    v("missing_peak_cap_s", missing_peak_cap_s);
    v("note_cues", note_cues);
    v("piece_normalise", piece_normalise);
    v("metric_cues", metric_cues);
    v("causal", causal);
    v("pedal_cues", pedal_cues);
  }
  void validate() const;
};

// Motion analysis, SPEC 2.
struct MotionParams {
  double peak_prominence = 0.05;  // fraction of the take's dist range; 0 < x < 1
  double peak_dt_s = 0.1;         // dt of peak_k(t): a peak within t +- dt; > 0
  double limit_percentile = 99.0; // percentile of speed/acceleration for v_max/a_max; (0, 100]
  int window_frames = 0;          // S in frames (even); 0 = derived from the examples
  // The window of the moments m_k, v_k (motion/analysis.h): 0 the frames
  // within S/2 (SPEC 2); 1 each peak's own oscillation, from the midpoint
  // to the take's peak before it to the midpoint to the one after [D,
  // issue 10]. A model file without the field was trained with 0.
  int hump_windows = 0;

  template <class V>
  void visit(V&& v) {
    v("peak_prominence", peak_prominence);
    v("peak_dt_s", peak_dt_s);
    v("limit_percentile", limit_percentile);
    v("window_frames", window_frames);
    v("hump_windows", hump_windows);
  }
  void validate() const;
};

// Learning, SPEC 4.
struct LearnParams {
  double fps = 60.0;              // frame rate of the training examples; (0, kMaxFrameRate] (limits.h)
  int hidden_units = 6;           // tanh units of each network's hidden layer; >= 1
  int max_iterations = 300;       // SCG iteration limit per network; >= 1
  double error_threshold = 0.0;   // stop when the mean error falls below this; >= 0
  double step_tolerance = 1e-7;   // with error_tolerance: stop when both changes fall below; >= 0
  double error_tolerance = 1e-9;  // relative change of the error per iteration; >= 0
  double weight_decay = 0.0;      // alpha in E + alpha/2 |w|^2 (biases excluded); >= 0
  double target_scale = 1.25;     // spatial targets divided by this times their maximum; >= 1
  double trim_start_s = 3.0;      // default start trim of a take; >= 0
  double trim_end_s = 2.0;        // default end trim of a take; >= 0
  std::uint64_t seed = 1;         // initial weights
  int threads = 0;                // networks trained at once; 0 = hardware threads
  // The preset the model was trained with (0 thesis, 1 fidelity, 2 causal:
  // fidelity on causal features, for live mode; see midimotion/presets.py);
  // generation follows it where GenerateParams says "as the model" (-1; 2
  // generates as 1). A model file without the field is a thesis model.
  int preset = 0;
  // The rows the peak model (temporal network or trees) trains on: 0 every
  // valid frame (the thesis); 1 the valid frames at the music's onset groups
  // only, and its peak(t) is then that model's output at each group spread over the
  // group's onset +- MotionParams::peak_dt_s (learn/train.h, generate/
  // model_generation.h; issue 10). A model file without the field trains and
  // generates per frame (0).
  int peak_rows = 0;
  // The peak model: 0 the temporal network (SPEC 4); 1 gradient-boosted
  // regression trees on the same standardised inputs (learn/trees.h; issue
  // 10), grown with the four tree_ fields below (used only then). A model
  // file without the fields has a network (0).
  int peak_model = 0;
  // The peak model's target at an onset group under peak_rows 1: 0 the
  // frame's peak(t) (SPEC 2: the fraction of takes with a peak within +-dt,
  // so one peak raises every group within dt of it); 1 each take's peak
  // counted once, for the group nearest to it (learn/training_input.h,
  // onset_peak_targets; issue 10). A model file without the field: 0.
  int peak_targets = 0;
  // 1: a second stage of trees sees, beside the inputs, the first stage's
  // outputs at the neighbouring onset groups (learn/peak_context.h: a
  // performer who has just moved does not move again at once), trained on
  // out-of-fold first-stage outputs; needs peak_rows 1 and peak_model 1.
  // 0: one stage. A model file without the field: 0.
  int peak_context = 0;
  // The rows the spatial network (mu_m, sigma_m, mu_v, sigma_v) trains on:
  // 0 every valid frame (the thesis); 1 the valid frames whose target
  // peak(t) is at least 1/2, i.e. within +-MotionParams::peak_dt_s of a
  // peak of most takes, every valid frame when there is none [D, issue
  // 10]. Generation reads the amplitudes at its peaks only; elsewhere the
  // targets are the window moments of dist between and across peaks (SPEC
  // 2, motion/analysis.h), which the network otherwise spends its fit on.
  // Its standardisation and target scales come from the same rows. A model
  // file without the field: 0.
  int amplitude_rows = 0;
  int tree_rounds = 200;         // trees; 1..100000
  int tree_depth = 3;            // levels of splits per tree; 1..16
  double tree_shrinkage = 0.05;  // each tree's weight; (0, 1]
  int tree_min_leaf = 20;        // rows on each side of a split; >= 1

  template <class V>
  void visit(V&& v) {
    v("fps", fps);
    v("hidden_units", hidden_units);
    v("max_iterations", max_iterations);
    v("error_threshold", error_threshold);
    v("step_tolerance", step_tolerance);
    v("error_tolerance", error_tolerance);
    v("weight_decay", weight_decay);
    v("target_scale", target_scale);
    v("trim_start_s", trim_start_s);
    v("trim_end_s", trim_end_s);
    v("seed", seed);
    v("threads", threads);
    v("preset", preset);
    v("peak_rows", peak_rows);
    v("peak_model", peak_model);
    v("peak_targets", peak_targets);
    v("peak_context", peak_context);
    v("amplitude_rows", amplitude_rows);
    v("tree_rounds", tree_rounds);
    v("tree_depth", tree_depth);
    v("tree_shrinkage", tree_shrinkage);
    v("tree_min_leaf", tree_min_leaf);
  }
  void validate() const;
};

// The speed setting s of SPEC 5 step 2.
enum class Speed : int { kFast = 0, kMedium = 1, kSlow = 2, kVerySlow = 3 };
double speed_factor(Speed s);          // 1, 1.5, 2.5, 4
const char* speed_name(Speed s);       // "fast", "medium", "slow", "very_slow"
Speed speed_from_name(const std::string& name);  // throws kInvalidArgument

// Half the width of GenerateParams::peak_threshold's ramp, peak(t) units
// [D, issue 10]: the draws between tau - 0.1 and tau + 0.1 keep variations
// different where the prediction is unsure.
inline constexpr double kPeakRampHalfWidth = 0.1;

// Generation, SPEC 5.
struct GenerateParams {
  double fps = 60.0;               // output frame rate; (0, kMaxFrameRate] (limits.h)
  // A Speed value. [D, issue 10] Fast (s = 1, the performer's own limits) by
  // default: trimming then drops only the peaks those limits do not allow,
  // and it won on the fidelity benchmark (bench/fidelity: peak F1 / reach
  // 0.95 / 0.94 against 0.88 / 0.90 at medium, 1.06 of the performer's
  // peaks against 0.91). The slower settings stay the animator's choice.
  int speed = static_cast<int>(Speed::kFast);
  std::uint64_t seed = 1;          // every random choice of one variation
  int primary_axes = 3;            // r: primary axes per hand; >= 1
  double axis_hold_s = 2.0;        // dT_theta when no phrase is known; > 0
  bool hold_axis_per_phrase = true;  // hold each axis for a musical phrase when known
  double axis_sigma_max_deg = 5.0; // sigma_theta drawn in (0, this); > 0
  double wrist_exaggeration = 0.05;  // C in phi_z = C v_x, radians per (m/s); any finite
  double reach_margin = 1e-3;      // fraction of the reach kept off the shell's ends; [0, 0.1]
  // Candidate peaks (generate/generator.h step 1): 0 thesis (one per hump
  // with probability its height, at a time drawn by peak(t)); 1 rate (as
  // many per hump as its mass of peak(t) predicts, at its mass quantiles);
  // -1 as the model's preset (thesis when generating from plain curves).
  int peak_sampling = -1;
  // Amplitudes at a peak (generator.h step 3): 0 thesis (m and v drawn from
  // the predicted normals); 1 means (m = mu_m, v = mu_v: the predicted
  // sigmas, noisy on new music, are left out); -1 as the model's preset.
  int amplitude_sampling = -1;
  // Rate sampling only: candidates follow peak(t)^peak_power, rescaled to
  // keep the curve's total mass (the predicted rate); > 1 concentrates the
  // peaks where the prediction is confident. 0 = as the model's preset (2
  // for fidelity, 1 otherwise); else >= 1.
  double peak_power = 0.0;
  // Rate sampling only (generator.h step 1): with a threshold tau each
  // frame's peak(t) p becomes clamp((p - tau) / (2 h) + 1/2, 0, 1) before
  // peak_power, h = kPeakRampHalfWidth (0.1): a peak wherever the prediction
  // is above tau + h, a draw between tau - h and tau + h, none below. 0 =
  // none (the curve as predicted); -1 = as the model's preset (0.3 for
  // fidelity and causal, 0 otherwise); else in [h, 1), so that a frame
  // without a prediction (p = 0) stays 0.
  double peak_threshold = -1.0;
  // Peaks out of the frontal plane (generator.h step 5): 0 thesis (z = 0,
  // the frontal plane), 1 each peak's elevation drawn from the examples'
  // (the model's depth_mean_rad, depth_sd_rad), -1 as the model's preset
  // (1 for fidelity, 0 otherwise).
  int depth = -1;
  // Sides of the held axis (generator.h steps 4 and 6): 0 thesis (every
  // peak towards theta(t_q), minima at m - sqrt(v) on the same side), 1
  // swing (consecutive peaks alternate between the axis's two ends, and the
  // hand passes through the centre between them), -1 as the model's preset
  // (1 for fidelity, 0 otherwise).
  int swing = -1;
  // Trimming's segment profile (generator.h step 2): 0 thesis (the quartic
  // of steepest start, factors 16/9 and 12), 1 ease (a half-cosine ease,
  // factors pi/2 and pi^2/2), -1 as the model's preset (1 for fidelity, 0
  // otherwise).
  int trim_profile = -1;

  template <class V>
  void visit(V&& v) {
    v("fps", fps);
    v("speed", speed);
    v("seed", seed);
    v("primary_axes", primary_axes);
    v("axis_hold_s", axis_hold_s);
    v("hold_axis_per_phrase", hold_axis_per_phrase);
    v("axis_sigma_max_deg", axis_sigma_max_deg);
    v("wrist_exaggeration", wrist_exaggeration);
    v("reach_margin", reach_margin);
    v("peak_sampling", peak_sampling);
    v("amplitude_sampling", amplitude_sampling);
    v("peak_power", peak_power);
    v("peak_threshold", peak_threshold);
    v("depth", depth);
    v("swing", swing);
    v("trim_profile", trim_profile);
  }
  void validate() const;
};

}  // namespace midimotion::core
