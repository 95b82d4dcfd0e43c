#include "midimotion/learn/scg.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "midimotion/core/error.h"

namespace midimotion::learn {

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::kMaxIterations: return "max_iterations";
    case StopReason::kErrorThreshold: return "error_threshold";
    case StopReason::kConverged: return "converged";
    case StopReason::kCancelled: return "cancelled";
  }
  return "unknown";
}

StopReason stop_reason_from_name(const std::string& name) {
  for (int i = 0; i <= 3; ++i) {
    const auto r = static_cast<StopReason>(i);
    if (name == stop_reason_name(r)) return r;
  }
  core::throw_invalid_argument("stop_reason",
                               "'" + name + "' is not one of max_iterations, error_threshold, converged, cancelled");
}

namespace {

// Constants as in Moller's paper: sigma0 sets the finite-difference step
// of the curvature estimate, lambda (here `scale`) starts at 1 and is kept
// in [1e-15, 1e100].
constexpr double kSigma0 = 1e-4;
constexpr double kScaleMin = 1e-15, kScaleMax = 1e100;

// The state of one minimisation and the steps of an iteration, in the order
// run() takes them.
class Scg {
 public:
  Scg(const Objective& f, core::Vector& w, const ScgOptions& opt) : f_(f), w_(w), opt_(opt), n_(w.size()) {}

  ScgReport run();

 private:
  // Evaluates the starting point; false when it already meets the error threshold.
  bool start();
  // Moller's step 2 after a successful step: mu = d'g, kappa = |d|^2 and
  // theta = d'Hd from a finite difference of the gradient. False when the
  // direction has vanished (converged).
  bool estimate_curvature();
  // Step length alpha along d, raising the scale until the curvature is positive.
  double step_length();
  // Evaluates w + alpha d and takes the step when it reduces the error.
  // Returns the ratio of actual to predicted reduction (-1 when not finite);
  // `stop` is set when a stopping rule holds after the step (rep_.reason says which).
  double try_step(double alpha, bool& stop);
  // Adjusts the scale from how well the quadratic model predicted.
  void adjust_scale(double comparison);
  // New direction: Polak-Ribiere, restarting every n successful steps.
  void next_direction();

  const Objective& f_;
  core::Vector& w_;
  const ScgOptions& opt_;
  const Eigen::Index n_;
  ScgReport rep_;
  core::Vector g_new_, g_old_, g_plus_, d_, w_plus_, w_new_, g_try_;
  double f_old_ = 0.0;
  bool success_ = true;
  long since_restart_ = 0;
  double scale_ = 1.0;
  double mu_ = 0.0, kappa_ = 0.0, theta_ = 0.0;
};

ScgReport Scg::run() {
  if (!start()) return rep_;
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    rep_.iterations = it;
    if (success_ && !estimate_curvature()) {
      rep_.reason = StopReason::kConverged;
      break;
    }
    const double alpha = step_length();
    bool stop = false;
    const double comparison = try_step(alpha, stop);
    if (stop) {
      if (opt_.progress) opt_.progress(it, opt_.max_iterations, f_old_);
      return rep_;
    }
    if (opt_.progress && !opt_.progress(it, opt_.max_iterations, f_old_)) {
      rep_.reason = StopReason::kCancelled;
      return rep_;
    }
    adjust_scale(comparison);
    next_direction();
    rep_.reason = StopReason::kMaxIterations;
  }
  return rep_;
}

bool Scg::start() {
  f_old_ = f_(w_, &g_new_);
  ++rep_.function_evaluations;
  ++rep_.gradient_evaluations;
  if (!std::isfinite(f_old_) || !g_new_.allFinite())
    throw core::Error(core::ErrorKind::kInvalidData, "the objective is not finite at the starting point");
  rep_.initial_error = rep_.final_error = f_old_;
  if (opt_.error_threshold > 0.0 && f_old_ < opt_.error_threshold) {
    rep_.reason = StopReason::kErrorThreshold;
    return false;
  }
  d_ = -g_new_;
  return true;
}

bool Scg::estimate_curvature() {
  mu_ = d_.dot(g_new_);
  if (mu_ >= 0.0) {  // not a descent direction: restart along -g
    d_ = -g_new_;
    mu_ = d_.dot(g_new_);
  }
  kappa_ = d_.squaredNorm();
  if (kappa_ < std::numeric_limits<double>::epsilon()) return false;
  const double sigma = kSigma0 / std::sqrt(kappa_);
  w_plus_ = w_ + sigma * d_;
  f_(w_plus_, &g_plus_);
  ++rep_.function_evaluations;
  ++rep_.gradient_evaluations;
  theta_ = d_.dot(g_plus_ - g_new_) / sigma;  // d' H d, estimated
  return true;
}

double Scg::step_length() {
  double delta = theta_ + scale_ * kappa_;
  if (delta <= 0.0) {
    delta = scale_ * kappa_;
    scale_ -= theta_ / kappa_;
  }
  return -mu_ / delta;
}

double Scg::try_step(double alpha, bool& stop) {
  w_new_ = w_ + alpha * d_;
  // The gradient at the new point is needed only when the step succeeds,
  // which is the common case: compute it with the value in one pass.
  const double f_new = f_(w_new_, &g_try_);
  ++rep_.function_evaluations;
  ++rep_.gradient_evaluations;
  const double comparison = std::isfinite(f_new) ? 2.0 * (f_new - f_old_) / (alpha * mu_) : -1.0;
  if (!(comparison >= 0.0)) {  // also when NaN
    success_ = false;
    return comparison;
  }
  success_ = true;
  ++rep_.successful_steps;
  ++since_restart_;
  const double step_max = (alpha * d_).cwiseAbs().maxCoeff();
  w_.swap(w_new_);
  const double change = std::abs(f_new - f_old_);
  const double f_prev = f_old_;
  f_old_ = f_new;
  g_old_.swap(g_new_);
  g_new_.swap(g_try_);
  rep_.final_error = f_new;
  if (opt_.error_threshold > 0.0 && f_new < opt_.error_threshold) {
    rep_.reason = StopReason::kErrorThreshold;
    stop = true;
  } else if (step_max < opt_.step_tolerance &&
             change <= opt_.error_tolerance * std::max(std::abs(f_prev), 1e-12)) {
    rep_.reason = StopReason::kConverged;
    stop = true;
  } else if (g_new_.squaredNorm() == 0.0) {
    rep_.reason = StopReason::kConverged;
    stop = true;
  }
  return comparison;
}

void Scg::adjust_scale(double comparison) {
  if (comparison < 0.25) scale_ = std::min(4.0 * scale_, kScaleMax);
  if (comparison > 0.75) scale_ = std::max(0.5 * scale_, kScaleMin);
}

void Scg::next_direction() {
  if (since_restart_ == n_) {
    d_ = -g_new_;
    since_restart_ = 0;
  } else if (success_) {
    const double gamma = (g_old_ - g_new_).dot(g_new_) / mu_;
    d_ = gamma * d_ - g_new_;
  }
}

}  // namespace

ScgReport minimise_scg(const Objective& f, core::Vector& w, const ScgOptions& opt) {
  if (opt.max_iterations < 1) core::throw_invalid_argument("max_iterations", "must be >= 1");
  if (!(opt.step_tolerance >= 0.0)) core::throw_invalid_argument("step_tolerance", "must be >= 0");
  if (!(opt.error_tolerance >= 0.0)) core::throw_invalid_argument("error_tolerance", "must be >= 0");
  if (w.size() == 0) core::throw_invalid_argument("weights", "there is nothing to optimise");
  return Scg(f, w, opt).run();
}

}  // namespace midimotion::learn
