// A built pose map: every frame's 2-D point and posture, and the query that
// turns a 2-D point into a blended posture (SPEC 6, thesis B.3).
//
// [D] Query. The k frames whose points are nearest (Euclidean, in the map's
//     own units) to the query point, found with a 2-D kd-tree (leaves of at
//     most 8 points; O(log N + k) per query). Their weights are inverse
//     distances, w_i = 1 / d_i^power normalised to sum 1; when the query
//     point lies on frames (d <= 1e-12 times the map's extent) those frames
//     share the weight equally and the others get 0, so k = 1 (or any k) at
//     an embedded frame gives exactly that frame's posture.
#pragma once

#include <vector>

#include "midimotion/core/types.h"

namespace midimotion::posemap {

// Static 2-D kd-tree over N points (N x 2), kept as a permutation of them.
class KdTree2 {
 public:
  KdTree2() = default;
  explicit KdTree2(const core::RowMatrix& points);
  // The k nearest points (k clamped to N), ascending distance; ties by index.
  void nearest(double x, double y, int k, std::vector<long>& index, std::vector<double>& dist) const;
  long size() const { return static_cast<long>(order_.size()); }

 private:
  struct Node {
    long begin, end;   // range of order_
    int axis;          // 0 = x, 1 = y; -1 for a leaf
    double split;
    int left, right;   // children, -1 for none
  };
  int build(long begin, long end, int depth);
  std::vector<double> xy_;    // points in order_'s order, x y x y ...
  std::vector<long> order_;   // original index of each stored point
  std::vector<Node> nodes_;
};

struct QueryResult {
  std::vector<long> frames;     // frame indices, nearest first
  std::vector<double> distance; // map units
  std::vector<double> weight;   // [D] Query; sum 1
};

// [D] Map units. The embedding's points (N x 2, finite) centred on the
// middle of their bounding box and scaled so its larger side spans 1, the
// units the map object is drawn in. All points equal: all at the origin.
// Throws kInvalidArgument naming "points" on a wrong shape or non-finite
// points.
core::RowMatrix to_map_units(const core::RowMatrix& points);

class PoseMap {
 public:
  // `points` N x 2 (finite), `quats` N x 4B postures (a quaternion off unit
  // length by more than 1e-12 is normalised; signs are kept as given). Throws kInvalidArgument
  // naming the field on mismatched shapes or non-finite points.
  PoseMap(core::RowMatrix points, core::RowMatrix quats);

  // The k nearest frames and their weights; power > 0 (1 = inverse distance).
  QueryResult query(double x, double y, int k, double power = 1.0) const;
  // The blended posture at (x, y): 4B values (postures.h [D] Blend).
  std::vector<double> blend(double x, double y, int k, double power = 1.0) const;

  const core::RowMatrix& points() const { return points_; }
  const core::RowMatrix& postures() const { return quats_; }
  int bones() const { return static_cast<int>(quats_.cols() / 4); }
  Eigen::Index frames() const { return points_.rows(); }

 private:
  core::RowMatrix points_;
  core::RowMatrix quats_;
  KdTree2 tree_;
  double extent_ = 0.0;
};

}  // namespace midimotion::posemap
