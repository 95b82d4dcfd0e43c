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
  auto at = [this](const std::string& field) {
    Location where;
    where.path = source;
    where.field = field;
    return where;
  };
  check_frame_rate(fps, ErrorKind::kInvalidData, at("fps"));
  check_frame_count(left.rows(), ErrorKind::kInvalidData, at("left"));
  if (!std::isfinite(start_s)) throw field_error(ErrorKind::kInvalidData, "start_s", "must be finite", source);
  if (left.rows() != right.rows())
    throw field_error(ErrorKind::kInvalidData, "right",
                      "has " + std::to_string(right.rows()) + " frames but left has " + std::to_string(left.rows()),
                      source);
  if (!left.allFinite()) throw field_error(ErrorKind::kInvalidData, "left", "contains a non-finite position", source);
  if (!right.allFinite()) throw field_error(ErrorKind::kInvalidData, "right", "contains a non-finite position", source);
  if (!(left_arm_length >= 0.0) || !std::isfinite(left_arm_length))
    throw field_error(ErrorKind::kInvalidData, "left_arm_length", "must be finite and >= 0", source);
  if (!(right_arm_length >= 0.0) || !std::isfinite(right_arm_length))
    throw field_error(ErrorKind::kInvalidData, "right_arm_length", "must be finite and >= 0", source);
}

}  // namespace midimotion::core
