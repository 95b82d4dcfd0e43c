#include "midimotion/core/params.h"

#include <cmath>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"

namespace midimotion::core {

namespace {
void positive(const char* s, const char* f, double x) {
  if (!(x > 0.0) || !std::isfinite(x)) throw_invalid_argument(s, f, "must be a finite number > 0");
}
void frame_rate(const char* s, const char* f, double x) {
  Location where;
  where.field = std::string(s) + "." + f;
  check_frame_rate(x, ErrorKind::kInvalidArgument, where);
}
void non_negative(const char* s, const char* f, double x) {
  if (!(x >= 0.0) || !std::isfinite(x)) throw_invalid_argument(s, f, "must be a finite number >= 0");
}
}  // namespace

void MusicParams::validate() const {
  const char* s = "MusicParams";
  positive(s, "window_s", window_s);
  positive(s, "split2_s", split2_s);
  positive(s, "split3_s", split3_s);
  if (!(split3_s < split2_s && split2_s < window_s))
    throw_invalid_argument(s, "split2_s", "the windows need 0 < split3_s < split2_s < window_s");
  non_negative(s, "contour_smoothing_s", contour_smoothing_s);
  if (!(kappa > 0.0 && kappa <= 1.0)) throw_invalid_argument(s, "kappa", "must be in (0, 1]");
  if (sustain < 0 || sustain > 2)
    throw_invalid_argument(s, "sustain", "must be 0 (auto), 1 (decaying) or 2 (non-decaying)");
  positive(s, "pitch_prominence", pitch_prominence);
  positive(s, "loudness_prominence", loudness_prominence);
  positive(s, "flag_dt_s", flag_dt_s);
  if (!(phrase_factor > 1.0) || !std::isfinite(phrase_factor))
    throw_invalid_argument(s, "phrase_factor", "must be > 1");
  positive(s, "missing_peak_cap_s", missing_peak_cap_s);
  if (note_cues != 0 && note_cues != 1)
    throw_invalid_argument(s, "note_cues", "must be 0 (thesis inputs) or 1 (with note-level cues)");
  if (piece_normalise != 0 && piece_normalise != 1) throw_invalid_argument(s, "piece_normalise", "must be 0 or 1");
  if (metric_cues != 0 && metric_cues != 1) throw_invalid_argument(s, "metric_cues", "must be 0 or 1");
  if (causal != 0 && causal != 1) throw_invalid_argument(s, "causal", "must be 0 or 1");
  if (pedal_cues != 0 && pedal_cues != 1) throw_invalid_argument(s, "pedal_cues", "must be 0 or 1");
  if (pedal_cues && causal)
    throw_invalid_argument(s, "pedal_cues", "needs the whole file: the causal (live) inputs have no pedal cues");
}

void MotionParams::validate() const {
  const char* s = "MotionParams";
  if (!(peak_prominence > 0.0 && peak_prominence < 1.0))
    throw_invalid_argument(s, "peak_prominence", "must be in (0, 1)");
  positive(s, "peak_dt_s", peak_dt_s);
  if (!(limit_percentile > 0.0 && limit_percentile <= 100.0))
    throw_invalid_argument(s, "limit_percentile", "must be in (0, 100]");
  if (window_frames < 0 || window_frames % 2 != 0)
    throw_invalid_argument(s, "window_frames", "must be 0 (derived) or an even number of frames");
  if (hump_windows != 0 && hump_windows != 1)
    throw_invalid_argument(s, "hump_windows", "must be 0 (the window S) or 1 (each peak's oscillation)");
}

void LearnParams::validate() const {
  const char* s = "LearnParams";
  frame_rate(s, "fps", fps);
  if (hidden_units < 1 || hidden_units > 1000) throw_invalid_argument(s, "hidden_units", "must be in 1..1000");
  if (max_iterations < 1) throw_invalid_argument(s, "max_iterations", "must be >= 1");
  non_negative(s, "error_threshold", error_threshold);
  non_negative(s, "step_tolerance", step_tolerance);
  non_negative(s, "error_tolerance", error_tolerance);
  non_negative(s, "weight_decay", weight_decay);
  if (!(target_scale >= 1.0) || !std::isfinite(target_scale)) throw_invalid_argument(s, "target_scale", "must be >= 1");
  non_negative(s, "trim_start_s", trim_start_s);
  non_negative(s, "trim_end_s", trim_end_s);
  if (threads < 0) throw_invalid_argument(s, "threads", "must be >= 0 (0 = all hardware threads)");
  if (preset < 0 || preset > 2)
    throw_invalid_argument(s, "preset", "must be 0 (thesis), 1 (fidelity) or 2 (causal)");
  if (peak_rows < 0 || peak_rows > 1)
    throw_invalid_argument(s, "peak_rows", "must be 0 (every frame) or 1 (onset groups)");
  if (peak_model < 0 || peak_model > 1)
    throw_invalid_argument(s, "peak_model", "must be 0 (network) or 1 (boosted trees)");
  if (peak_targets < 0 || peak_targets > 1)
    throw_invalid_argument(s, "peak_targets",
                           "must be 0 (the frame's peak(t)) or 1 (each peak at its nearest onset group)");
  if (peak_context < 0 || peak_context > 1)
    throw_invalid_argument(s, "peak_context", "must be 0 (one stage) or 1 (a second stage with the neighbours)");
  if (peak_context == 1 && (peak_rows != 1 || peak_model != 1))
    throw_invalid_argument(s, "peak_context", "1 needs peak_rows 1 and peak_model 1 (trees at onset groups)");
  if (peak_targets == 1 && peak_rows != 1)
    throw_invalid_argument(s, "peak_targets", "1 needs peak_rows 1 (the peak model trained at onset groups)");
  if (amplitude_rows < 0 || amplitude_rows > 1)
    throw_invalid_argument(s, "amplitude_rows", "must be 0 (every frame) or 1 (the frames at the performer's peaks)");
  if (tree_rounds < 1 || tree_rounds > 100000) throw_invalid_argument(s, "tree_rounds", "must be in 1..100000");
  if (tree_depth < 1 || tree_depth > 16) throw_invalid_argument(s, "tree_depth", "must be in 1..16");
  if (!(tree_shrinkage > 0.0 && tree_shrinkage <= 1.0))
    throw_invalid_argument(s, "tree_shrinkage", "must be in (0, 1]");
  if (tree_min_leaf < 1) throw_invalid_argument(s, "tree_min_leaf", "must be >= 1");
}

double speed_factor(Speed sp) {
  switch (sp) {
    case Speed::kFast: return 1.0;
    case Speed::kMedium: return 1.5;
    case Speed::kSlow: return 2.5;
    case Speed::kVerySlow: return 4.0;
  }
  return 1.0;
}

const char* speed_name(Speed sp) {
  switch (sp) {
    case Speed::kFast: return "fast";
    case Speed::kMedium: return "medium";
    case Speed::kSlow: return "slow";
    case Speed::kVerySlow: return "very_slow";
  }
  return "fast";
}

Speed speed_from_name(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    const auto sp = static_cast<Speed>(i);
    if (name == speed_name(sp)) return sp;
  }
  if (name == "very slow" || name == "very-slow") return Speed::kVerySlow;
  Location where;
  where.field = "speed";
  throw Error(ErrorKind::kInvalidArgument,
              "unknown speed '" + name + "'; expected fast, medium, slow or very_slow", where);
}

void GenerateParams::validate() const {
  const char* s = "GenerateParams";
  frame_rate(s, "fps", fps);
  if (speed < 0 || speed > 3)
    throw_invalid_argument(s, "speed", "must be 0 (fast), 1 (medium), 2 (slow) or 3 (very slow)");
  if (primary_axes < 1 || primary_axes > 64) throw_invalid_argument(s, "primary_axes", "must be in 1..64");
  positive(s, "axis_hold_s", axis_hold_s);
  positive(s, "axis_sigma_max_deg", axis_sigma_max_deg);
  if (!std::isfinite(wrist_exaggeration)) throw_invalid_argument(s, "wrist_exaggeration", "must be finite");
  if (!(reach_margin >= 0.0 && reach_margin <= 0.1)) throw_invalid_argument(s, "reach_margin", "must be in [0, 0.1]");
  if (peak_sampling < -1 || peak_sampling > 1)
    throw_invalid_argument(s, "peak_sampling", "must be -1 (as the model), 0 (thesis) or 1 (rate)");
  if (amplitude_sampling < -1 || amplitude_sampling > 1)
    throw_invalid_argument(s, "amplitude_sampling", "must be -1 (as the model), 0 (thesis) or 1 (means)");
  if (!(peak_power == 0.0 || (peak_power >= 1.0 && peak_power <= 16.0)))
    throw_invalid_argument(s, "peak_power", "must be 0 (as the model) or in [1, 16]");
  if (!(peak_threshold == -1.0 || peak_threshold == 0.0 ||
        (peak_threshold >= kPeakRampHalfWidth && peak_threshold < 1.0)))
    throw_invalid_argument(s, "peak_threshold", "must be -1 (as the model), 0 (none) or in [0.1, 1)");
  if (depth < -1 || depth > 1)
    throw_invalid_argument(s, "depth", "must be -1 (as the model), 0 (frontal plane) or 1 (the examples')");
  if (swing < -1 || swing > 1)
    throw_invalid_argument(s, "swing", "must be -1 (as the model), 0 (thesis) or 1 (through the centre)");
  if (trim_profile < -1 || trim_profile > 1)
    throw_invalid_argument(s, "trim_profile", "must be -1 (as the model), 0 (thesis quartic) or 1 (ease)");
}

}  // namespace midimotion::core
