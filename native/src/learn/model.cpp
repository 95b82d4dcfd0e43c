#include "midimotion/learn/model.h"

#include <cmath>
#include <string>

#include "midimotion/core/error.h"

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
  if (!h.trained) {
    core::Location where;
    where.field = index == 0 ? "hands.left" : "hands.right";
    throw core::Error(core::ErrorKind::kInvalidData,
                      "the model has no trained networks for this hand (its examples had no "
                      "motion of it)",
                      where);
  }
  Prediction p;
  if (learn.peak_model == 1 && h.temporal_trees.inputs != temporal.cols()) {
    core::Location where;
    where.field = index == 0 ? "hands.left.temporal" : "hands.right.temporal";
    throw core::Error(core::ErrorKind::kInvalidData, "learn.peak_model is 1 but this hand has no peak trees of its inputs",
                      where);
  }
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
