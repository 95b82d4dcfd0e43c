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
  core::Location where;
  where.field = "stop_reason";
  throw core::Error(core::ErrorKind::kInvalidArgument,
                    "'" + name + "' is not one of max_iterations, error_threshold, converged, cancelled",
                    where);
}

namespace {
[[noreturn]] void invalid(const char* field, const std::string& message) {
  core::Location where;
  where.field = field;
  throw core::Error(core::ErrorKind::kInvalidArgument, message, where);
}
}  // namespace

ScgReport minimise_scg(const Objective& f, core::Vector& w, const ScgOptions& opt) {
  if (opt.max_iterations < 1) invalid("max_iterations", "must be >= 1");
  if (!(opt.step_tolerance >= 0.0)) invalid("step_tolerance", "must be >= 0");
  if (!(opt.error_tolerance >= 0.0)) invalid("error_tolerance", "must be >= 0");
  if (w.size() == 0) invalid("weights", "there is nothing to optimise");

  // Constants as in Moller's paper: sigma0 sets the finite-difference step
  // of the curvature estimate, lambda (here `scale`) starts at 1 and is kept
  // in [1e-15, 1e100].
  constexpr double kSigma0 = 1e-4;
  constexpr double kScaleMin = 1e-15, kScaleMax = 1e100;
  const Eigen::Index n = w.size();

  ScgReport rep;
  core::Vector g_new, g_old, g_plus, d, w_plus, w_new, g_try;
  double f_old = f(w, &g_new);
  ++rep.function_evaluations;
  ++rep.gradient_evaluations;
  if (!std::isfinite(f_old) || !g_new.allFinite())
    throw core::Error(core::ErrorKind::kInvalidData,
                      "the objective is not finite at the starting point");
  rep.initial_error = rep.final_error = f_old;
  if (opt.error_threshold > 0.0 && f_old < opt.error_threshold) {
    rep.reason = StopReason::kErrorThreshold;
    return rep;
  }
  d = -g_new;
  bool success = true;
  long since_restart = 0;
  double scale = 1.0;
  double mu = 0.0, kappa = 0.0, theta = 0.0;

  for (int it = 1; it <= opt.max_iterations; ++it) {
    rep.iterations = it;
    if (success) {
      mu = d.dot(g_new);
      if (mu >= 0.0) {  // not a descent direction: restart along -g
        d = -g_new;
        mu = d.dot(g_new);
      }
      kappa = d.squaredNorm();
      if (kappa < std::numeric_limits<double>::epsilon()) {
        rep.reason = StopReason::kConverged;
        break;
      }
      const double sigma = kSigma0 / std::sqrt(kappa);
      w_plus = w + sigma * d;
      f(w_plus, &g_plus);
      ++rep.function_evaluations;
      ++rep.gradient_evaluations;
      theta = d.dot(g_plus - g_new) / sigma;  // d' H d, estimated
    }
    // Make the curvature positive by raising the scale when needed.
    double delta = theta + scale * kappa;
    if (delta <= 0.0) {
      delta = scale * kappa;
      scale -= theta / kappa;
    }
    const double alpha = -mu / delta;
    w_new = w + alpha * d;
    // The gradient at the new point is needed only when the step succeeds,
    // which is the common case: compute it with the value in one pass.
    const double f_new = f(w_new, &g_try);
    ++rep.function_evaluations;
    ++rep.gradient_evaluations;
    // Ratio of actual to predicted reduction.
    const double comparison = std::isfinite(f_new) ? 2.0 * (f_new - f_old) / (alpha * mu) : -1.0;
    double step_max = 0.0;
    if (comparison >= 0.0) {
      success = true;
      ++rep.successful_steps;
      ++since_restart;
      step_max = (alpha * d).cwiseAbs().maxCoeff();
      w.swap(w_new);
      const double change = std::abs(f_new - f_old);
      const double f_prev = f_old;
      f_old = f_new;
      g_old.swap(g_new);
      g_new.swap(g_try);
      rep.final_error = f_new;
      if (opt.error_threshold > 0.0 && f_new < opt.error_threshold) {
        rep.reason = StopReason::kErrorThreshold;
        if (opt.progress) opt.progress(it, opt.max_iterations, f_new);
        return rep;
      }
      if (step_max < opt.step_tolerance &&
          change <= opt.error_tolerance * std::max(std::abs(f_prev), 1e-12)) {
        rep.reason = StopReason::kConverged;
        if (opt.progress) opt.progress(it, opt.max_iterations, f_new);
        return rep;
      }
      if (g_new.squaredNorm() == 0.0) {
        rep.reason = StopReason::kConverged;
        if (opt.progress) opt.progress(it, opt.max_iterations, f_new);
        return rep;
      }
    } else {
      success = false;
    }
    if (opt.progress && !opt.progress(it, opt.max_iterations, f_old)) {
      rep.reason = StopReason::kCancelled;
      return rep;
    }
    // Adjust the scale from how well the quadratic model predicted.
    if (comparison < 0.25) scale = std::min(4.0 * scale, kScaleMax);
    if (comparison > 0.75) scale = std::max(0.5 * scale, kScaleMin);
    // New direction: Polak-Ribiere, restarting every n successful steps.
    if (since_restart == n) {
      d = -g_new;
      since_restart = 0;
    } else if (success) {
      const double gamma = (g_old - g_new).dot(g_new) / mu;
      d = gamma * d - g_new;
    }
    rep.reason = StopReason::kMaxIterations;
  }
  return rep;
}

}  // namespace midimotion::learn
