#include "midimotion/core/types.h"

#include <cmath>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/limits.h"

namespace midimotion::core {

void NoteArrays::reserve(std::size_t n) {
  onset_s.reserve(n);
  offset_s.reserve(n);
  pitch.reserve(n);
  velocity.reserve(n);
  channel.reserve(n);
}

void NoteArrays::push_back(double on, double off, int p, int v, int c) {
  onset_s.push_back(on);
  offset_s.push_back(off);
  pitch.push_back(static_cast<std::uint8_t>(p));
  velocity.push_back(static_cast<std::uint8_t>(v));
  channel.push_back(static_cast<std::uint8_t>(c));
}

void Take::validate() const {
  auto fail = [this](const std::string& field, const std::string& rule) {
    Location where;
    where.path = source;
    where.field = field;
    throw Error(ErrorKind::kInvalidData, rule, where);
  };
  auto at = [this](const std::string& field) {
    Location where;
    where.path = source;
    where.field = field;
    return where;
  };
  check_frame_rate(fps, ErrorKind::kInvalidData, at("fps"));
  check_frame_count(left.rows(), ErrorKind::kInvalidData, at("left"));
  if (!std::isfinite(start_s)) fail("start_s", "must be finite");
  if (left.rows() != right.rows())
    fail("right", "has " + std::to_string(right.rows()) + " frames but left has " +
                      std::to_string(left.rows()));
  if (!left.allFinite()) fail("left", "contains a non-finite position");
  if (!right.allFinite()) fail("right", "contains a non-finite position");
  if (!(left_arm_length >= 0.0) || !std::isfinite(left_arm_length))
    fail("left_arm_length", "must be finite and >= 0");
  if (!(right_arm_length >= 0.0) || !std::isfinite(right_arm_length))
    fail("right_arm_length", "must be finite and >= 0");
}

}  // namespace midimotion::core
