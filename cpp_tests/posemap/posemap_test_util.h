// Helpers for the posemap suites, written independently of the module.
#pragma once

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

#include "midimotion/core/rng.h"
#include "midimotion/core/types.h"

namespace posemap_test {

namespace core = midimotion::core;
constexpr double kPi = 3.14159265358979323846;

// Procrustes disparity of two N x 2 embeddings: both centred and scaled to
// unit Frobenius norm, b rotated (or reflected) onto a; 0 = same shape.
inline double procrustes(const core::RowMatrix& a_in, const core::RowMatrix& b_in) {
  Eigen::MatrixXd a = a_in, b = b_in;
  a.rowwise() -= a.colwise().mean();
  b.rowwise() -= b.colwise().mean();
  a /= a.norm();
  b /= b.norm();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(b.transpose() * a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd r = svd.matrixU() * svd.matrixV().transpose();
  return (b * r - a).squaredNorm();
}

// A swiss roll: N x 3 points, and their true 2-D coordinates (N x 2): arc
// length along the spiral, and height.
inline void swiss_roll(int n, std::uint64_t seed, core::RowMatrix& points, core::RowMatrix& truth) {
  core::Rng rng(seed);
  points.resize(n, 3);
  truth.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 1.5 * kPi * (1.0 + 2.0 * rng.uniform());
    const double h = 21.0 * rng.uniform();
    points.row(i) << t * std::cos(t), h, t * std::sin(t);
    truth.row(i) << 0.5 * (t * std::sqrt(1.0 + t * t) + std::asinh(t)), h;
  }
}

inline Eigen::Quaterniond random_rotation(core::Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

}  // namespace posemap_test
