#include "midimotion/learn/model.h"

#include <cmath>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/learn/peak_context.h"

namespace midimotion::learn {

Standardisation Standardisation::fit(const core::RowMatrix& x) {
  Standardisation s;
  const double n = static_cast<double>(std::max<Eigen::Index>(x.rows(), 1));
  s.mean = x.colwise().sum().transpose() / n;
  s.scale.resize(x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const double var = (x.col(j).array() - s.mean[j]).square().sum() / n;
    const double sd = std::sqrt(var);
    // A constant (or numerically constant) column keeps scale 1.
    s.scale[j] = (sd > 1e-12 * std::max(1.0, std::abs(s.mean[j])) && std::isfinite(sd)) ? sd : 1.0;
  }
  return s;
}

core::RowMatrix Standardisation::apply(const core::RowMatrix& x) const {
  if (x.cols() != mean.size())
    core::throw_invalid_argument(
        "inputs", "expected " + std::to_string(mean.size()) + " columns, got " + std::to_string(x.cols()));
  core::RowMatrix out = x.rowwise() - mean.transpose();
  out.array().rowwise() /= scale.transpose().array();
  return out;
}

HandModel& Model::hand(int index) {
  if (index == 0) return left;
  if (index == 1) return right;
  core::throw_invalid_argument("hand", "must be 0 (left) or 1 (right)");
}

const HandModel& Model::hand(int index) const {
  if (index == 0) return left;
  if (index == 1) return right;
  core::throw_invalid_argument("hand", "must be 0 (left) or 1 (right)");
}

// Throws kInvalidData naming the hand when it was not trained.
void Model::check_trained(int index) const {
  if (hand(index).trained) return;
  core::Location where;
  where.field = index == 0 ? "hands.left" : "hands.right";
  throw core::Error(core::ErrorKind::kInvalidData,
                    "the model has no trained networks for this hand (its examples had no motion of it)", where);
}

// Throws kInvalidData naming the hand's temporal model when its trees (and,
// with learn.peak_context 1, the second stage) do not take `inputs` columns.
void Model::check_trees(int index, Eigen::Index inputs) const {
  const HandModel& h = hand(index);
  const bool context = learn.peak_context == 1;
  if (h.temporal_trees.inputs == inputs && (!context || h.temporal_context.inputs == inputs + kPeakContextInputs))
    return;
  core::Location where;
  where.field = index == 0 ? "hands.left.temporal" : "hands.right.temporal";
  throw core::Error(core::ErrorKind::kInvalidData,
                    context ? "learn.peak_context is 1 but this hand has no two stages of peak trees of its inputs"
                            : "learn.peak_model is 1 but this hand has no peak trees of its inputs",
                    where);
}

core::Vector Model::onset_peaks(int index, const core::RowMatrix& temporal, const std::vector<Eigen::Index>& frames,
                                double fps) const {
  const HandModel& h = hand(index);
  if (learn.peak_model != 1) core::throw_invalid_argument("learn.peak_model", "onset_peaks needs the peak trees (1)");
  if (temporal.cols() != temporal_inputs(music))
    core::throw_invalid_argument("temporal", "expected " + std::to_string(temporal_inputs(music)) + " columns, got " +
                                                 std::to_string(temporal.cols()));
  check_trained(index);
  check_trees(index, temporal.cols());
  core::RowMatrix rows(static_cast<Eigen::Index>(frames.size()), temporal.cols());
  std::vector<double> times(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Eigen::Index i = frames[k];
    if (i < 0 || i >= temporal.rows() || (k > 0 && i <= frames[k - 1]))
      core::throw_invalid_argument("frames", "must be ascending rows of temporal (entry " + std::to_string(k) + ")");
    rows.row(static_cast<Eigen::Index>(k)) = temporal.row(i);
    times[k] = static_cast<double>(i) / fps;
  }
  const core::RowMatrix xt = h.temporal_norm.apply(rows);
  const core::Vector first = h.temporal_trees.evaluate(xt).cwiseMax(0.0).cwiseMin(1.0);
  if (learn.peak_context != 1) return first;
  core::RowMatrix x2(xt.rows(), xt.cols() + kPeakContextInputs);
  x2 << xt, peak_context_columns(times, first);
  return h.temporal_context.evaluate(x2).cwiseMax(0.0).cwiseMin(1.0);
}

Prediction Model::predict(int index, const core::RowMatrix& spatial,
                          const core::RowMatrix& temporal) const {
  const HandModel& h = hand(index);
  if (spatial.cols() != spatial_inputs(music))
    core::throw_invalid_argument("spatial", "expected " + std::to_string(spatial_inputs(music)) + " columns, got " +
                                                std::to_string(spatial.cols()));
  if (temporal.cols() != temporal_inputs(music))
    core::throw_invalid_argument("temporal", "expected " + std::to_string(temporal_inputs(music)) + " columns, got " +
                                                 std::to_string(temporal.cols()));
  if (spatial.rows() != temporal.rows())
    core::throw_invalid_argument("temporal", "spatial has " + std::to_string(spatial.rows()) + " frames but temporal " +
                                                 std::to_string(temporal.rows()));
  check_trained(index);
  Prediction p;
  if (learn.peak_model == 1) check_trees(index, temporal.cols());
  const core::RowMatrix xt = h.temporal_norm.apply(temporal);
  if (learn.peak_model == 1)
    p.peak = h.temporal_trees.evaluate(xt).cwiseMax(0.0).cwiseMin(1.0);  // a probability, as the targets
  else
    p.peak = h.temporal.evaluate(xt).col(0);
  const core::RowMatrix ys = h.spatial.evaluate(h.spatial_norm.apply(spatial));
  p.mu_m = ys.col(0) * h.target_scale[0];
  p.sigma_m = ys.col(1) * h.target_scale[1];
  p.mu_v = ys.col(2) * h.target_scale[2];
  p.sigma_v = ys.col(3) * h.target_scale[3];
  return p;
}

}  // namespace midimotion::learn
