// Scaled conjugate gradients (Moller 1993), the optimiser of SPEC 4.
//
// Minimises any differentiable objective without a line search: each
// iteration estimates the curvature along the search direction from one
// extra gradient at a nearby point, regularises it with a scale lambda that
// is raised when the quadratic model predicts the error badly and lowered
// when it predicts well (a trust-region-like rule), takes the step, and
// updates the direction with the Polak-Ribiere rule, restarting along the
// negative gradient every n successful steps (n = number of weights).
#pragma once

#include <string>

#include "midimotion/core/progress.h"
#include "midimotion/learn/mlp.h"

namespace midimotion::learn {

enum class StopReason : int {
  kMaxIterations = 0,   // the iteration limit was reached
  kErrorThreshold = 1,  // the error fell below error_threshold
  kConverged = 2,       // step and error change both below tolerance (or a zero gradient)
  kCancelled = 3,       // the progress callback returned false
};
const char* stop_reason_name(StopReason r);  // "max_iterations", "error_threshold", ...
StopReason stop_reason_from_name(const std::string& name);  // throws kInvalidArgument

struct ScgOptions {
  int max_iterations = 300;     // >= 1
  double error_threshold = 0.0; // stop when the error falls below this; <= 0 disables
  double step_tolerance = 1e-7; // max |step| of a weight ...
  double error_tolerance = 1e-9; // ... and |error change| / max(|error|, 1e-12), both below: stop
  // Called after every iteration with (iteration, max_iterations, error);
  // returning false stops the solver with kCancelled. May be empty.
  core::ProgressFn progress;
};

struct ScgReport {
  int iterations = 0;            // iterations run (successful or not)
  int successful_steps = 0;      // iterations whose step was taken
  double initial_error = 0.0;
  double final_error = 0.0;      // the objective at the returned weights
  long function_evaluations = 0; // objective values computed
  long gradient_evaluations = 0; // gradients computed (each with its value)
  StopReason reason = StopReason::kMaxIterations;
};

// Minimises f starting from w, which holds the result on return (the best
// point reached; also when cancelled). Throws kInvalidArgument on bad
// options or an empty w, kInvalidData when f returns a non-finite value at
// the start.
ScgReport minimise_scg(const Objective& f, core::Vector& w, const ScgOptions& options = {});

}  // namespace midimotion::learn
