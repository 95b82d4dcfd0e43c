// Numeric types shared by the native modules.
//
// Matrices are row-major doubles so that numpy arrays pass through pybind11
// without copies (one row per frame, one column per feature or axis).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "midimotion/core/meter.h"
#include "midimotion/core/pedal.h"

namespace midimotion::core {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// N x 3 positions, one row per frame (x, y, z), metres unless stated.
using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Vector = Eigen::VectorXd;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

// Notes of one MIDI track as parallel arrays (struct of arrays), sorted by
// onset then pitch. Times in seconds from the start of the song. `meter` is
// the track's beat grid on the same timeline (empty when none is known; the
// SMF reader fills it from the tempo map and time signatures).
struct NoteArrays {
  std::vector<double> onset_s;
  std::vector<double> offset_s;
  std::vector<std::uint8_t> pitch;     // 0..127
  std::vector<std::uint8_t> velocity;  // 1..127
  std::vector<std::uint8_t> channel;   // 0..15
  Meter meter;
  Pedal pedal;  // the sustain pedal (core/pedal.h); empty when none is known

  std::size_t size() const { return onset_s.size(); }
  bool empty() const { return onset_s.empty(); }
  void reserve(std::size_t n);
  void push_back(double on, double off, int pitch, int velocity, int channel);
};

// One take: each hand's position per frame in the performer's body frame
// (SPEC 1.2: origin at the shoulders' midpoint, x to the performer's left,
// y up, z forward, metres). Frame i is at time start_s + i / fps.
struct Take {
  double fps = 60.0;
  double start_s = 0.0;
  Positions left;   // N x 3
  Positions right;  // N x 3
  double left_arm_length = 0.0;   // shoulder to wrist, metres (0 = unknown)
  double right_arm_length = 0.0;  // shoulder to wrist, metres (0 = unknown)
  std::string source;             // where it came from, free text

  Eigen::Index frames() const { return left.rows(); }
  double duration_s() const { return fps > 0 ? static_cast<double>(frames()) / fps : 0.0; }
  // Throws InvalidData naming the field when sizes or values are inconsistent
  // or beyond the size policy of core/limits.h (frame rate, frame count).
  void validate() const;
};

}  // namespace midimotion::core
