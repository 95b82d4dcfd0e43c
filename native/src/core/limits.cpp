#include "midimotion/core/limits.h"

#include <charconv>
#include <cstdio>

namespace midimotion::core {

namespace {

std::string number(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

void check_frame_rate(double fps, ErrorKind kind, const Location& where) {
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw Error(kind, "frame rate " + number(fps) + " is not a finite number > 0", where);
  if (fps > kMaxFrameRate)
    throw Error(kind, "frame rate " + number(fps) + " fps is above the limit of " + number(kMaxFrameRate) + " fps",
                where);
}

void check_frame_count(std::int64_t frames, ErrorKind kind, const Location& where) {
  if (frames < 0 || frames > kMaxFrames)
    throw Error(kind,
                std::to_string(frames) + " frames is outside the limit of 0 to " + std::to_string(kMaxFrames) +
                    " frames",
                where);
}

void check_generated_frames(std::int64_t frames, double fps, ErrorKind kind, const Location& where) {
  if (frames < 0) check_frame_count(frames, kind, where);
  if (frames > kMaxGeneratedFrames) {
    char hours[32];
    std::snprintf(hours, sizeof hours, "%.2f", static_cast<double>(frames) / fps / 3600.0);
    throw Error(kind,
                std::to_string(frames) + " frames of motion (" + hours + " hours at " + number(fps) +
                    " fps) are above the limit of " +
                    std::to_string(kMaxGeneratedFrames) +
                    " frames of one generation (6 hours at 60 fps, about 2.4 GB): lower the frame rate or the "
                    "duration",
                where);
  }
}

void check_duration(double span_s, ErrorKind kind, const Location& where) {
  if (!(span_s >= 0.0) || !std::isfinite(span_s))
    throw Error(kind, "time span " + number(span_s) + " s is not a finite number >= 0", where);
  if (span_s > kMaxDurationS)
    throw Error(kind,
                "time span " + number(span_s) + " s is above the limit of " + number(kMaxDurationS) + " s (6 hours)",
                where);
}

std::int64_t frame_count(double span_s, double fps, ErrorKind kind, const Location& where) {
  check_frame_rate(fps, kind, where);
  check_duration(span_s, kind, where);
  // Both bounded: the product is at most 2.2e7, exactly convertible.
  const auto n = static_cast<std::int64_t>(std::floor(span_s * fps + 1e-9)) + 1;
  check_frame_count(n, kind, where);
  return n;
}

std::int64_t checked_integer(double x, std::int64_t lo, std::int64_t hi, ErrorKind kind, const Location& where,
                             const std::string& what) {
  // [-2^63, 2^63) is exactly the doubles that convert to int64 without UB.
  constexpr double kTwo63 = 9223372036854775808.0;
  const bool representable = std::isfinite(x) && x >= -kTwo63 && x < kTwo63;
  const std::int64_t v = representable ? static_cast<std::int64_t>(x) : 0;
  if (!representable || v < lo || v > hi || static_cast<double>(v) != x)
    throw Error(kind,
                what + " " + number(x) + " is not a whole number from " + std::to_string(lo) + " to " +
                    std::to_string(hi),
                where);
  return v;
}

std::int64_t saturating_round(double x, std::int64_t lo, std::int64_t hi) {
  if (!(x >= static_cast<double>(lo))) return lo;  // also NaN
  if (x >= static_cast<double>(hi)) return hi;
  const double r = std::round(x);
  // lo <= r <= hi as doubles, inside int64's range unless hi is 2^63 - 1.
  if (r >= 9223372036854775808.0) return hi;
  const auto v = static_cast<std::int64_t>(r);
  return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace midimotion::core
