// The size policy of every take, clip and frame grid, and the one checked
// conversion from floating point to integers.
//
// Every reader and command that turns a time span and a frame rate into a
// number of frames asks frame_count() (or check_frame_rate() and
// check_frame_count()) before it allocates, so no input can ask for more
// memory than kMaxFrames frames. The errors name the value and the limit.
//
// Decisions:
// [D] kMaxFrameRate = 1000 frames per second: the fastest tracker we read
//     (Razer Hydra) sends 250 records per second, mocap files rarely exceed
//     480; 1000 leaves room without letting a rate of 1e7 through.
// [D] kMaxDurationS = 6 hours: longer than any performance we learn from.
// [D] kMaxFrames = 2^24 (16,777,216) frames per take or clip: a take of that
//     length holds 2 x 3 doubles per frame (805 MB); 6 hours at 60 fps is
//     1.3 M frames, 6 hours at 240 fps 5.2 M.
// [D] kMaxGeneratedFrames = 6 hours at 60 fps + 1 (1,296,001) frames of
//     generated motion: generation holds the music features, the predicted
//     curves and both hands' motion for every output frame, about 1.9 KB a
//     frame (measured: 1,851 B at 60 fps and 1,843 B at 240 fps over an
//     hour), so at most about 2.4 GB; kMaxFrames frames would be 31 GB. The
//     longest music at 60 fps fits; higher rates generate shorter spans
//     (240 fps: 90 minutes). Checked (check_generated_frames) before the
//     features are extracted, for offline causal runs (generate::causal_run)
//     too. Live Dance stops at its own 4 hours (midimotion.live.MAX_S); it
//     and the causal run keep about 0.1 KB a frame (measured: 111 B at 60
//     fps, 100 B at 240 fps over 20 minutes), so 4 hours at 240 fps is
//     about 0.35 GB.
// [D] One training, counted on the pieces' grids at the training's rate
//     and checked (midimotion.training.prepare) before any piece's features:
//     kMaxTrainingFrames = 2^20 (1,048,576) frames of music, the pieces'
//     frames in all: training holds the music features and the networks'
//     and trees' rows for each, about 4 KB a frame whatever the takes
//     (measured at 60 fps: 4.0 KB with 1 take a piece, 4 and 8 pieces; the
//     same with 4 takes), so at most about 4.2 GB; 4.9 hours of music at
//     60 fps. kMaxTrainingTakeFrames = 2^22 (4,194,304) frames of takes,
//     each piece's frames times its takes: each take's positions (48 B a
//     frame) and the analysis's curves of it, about 0.1 KB a frame (4 takes
//     a piece instead of 1 added nothing measurable at 114 k take frames),
//     so under 0.5 GB.
// [D] to_integer() takes an already rounded (floor, ceil, round) value and
//     throws when it is not finite or not in [lo, hi]; it never wraps and
//     never relies on undefined conversions.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

#include "midimotion/core/error.h"

namespace midimotion::core {

inline constexpr double kMaxFrameRate = 1000.0;         // frames per second
inline constexpr double kMaxDurationS = 6.0 * 3600.0;   // seconds
inline constexpr std::int64_t kMaxFrames = std::int64_t{1} << 24;  // frames
inline constexpr std::int64_t kMaxGeneratedFrames = 21600 * 60 + 1;  // frames of one generation
inline constexpr std::int64_t kMaxTrainingFrames = std::int64_t{1} << 20;      // music frames of one training
inline constexpr std::int64_t kMaxTrainingTakeFrames = std::int64_t{1} << 22;  // take frames of one training

// Throws `kind` at `where` unless 0 < fps <= kMaxFrameRate (finite).
void check_frame_rate(double fps, ErrorKind kind, const Location& where);
// Throws `kind` at `where` unless 0 <= frames <= kMaxFrames.
void check_frame_count(std::int64_t frames, ErrorKind kind, const Location& where);
// Throws `kind` at `where` unless 0 <= frames <= kMaxGeneratedFrames; the
// message gives the frames' span at `fps` and says what to lower.
void check_generated_frames(std::int64_t frames, double fps, ErrorKind kind, const Location& where);
// Throws unless 0 <= span_s <= kMaxDurationS (finite).
void check_duration(double span_s, ErrorKind kind, const Location& where);
// Frames of a grid at `fps` from t0 to t0 + span_s inclusive:
// floor(span_s * fps + 1e-9) + 1, after checking fps, the span and the count.
std::int64_t frame_count(double span_s, double fps, ErrorKind kind, const Location& where);

// The integer `x` names, for x already rounded by the caller: throws `kind`
// at `where` (the message names `what`, the value and the range) unless x is
// finite and lo <= x <= hi.
std::int64_t checked_integer(double x, std::int64_t lo, std::int64_t hi, ErrorKind kind, const Location& where,
                             const std::string& what);

template <class Int>
Int to_integer(double x, ErrorKind kind, const Location& where, const std::string& what,
               Int lo = std::numeric_limits<Int>::min(), Int hi = std::numeric_limits<Int>::max()) {
  static_assert(std::numeric_limits<Int>::is_integer && sizeof(Int) <= 8, "an integer type of at most 64 bits");
  std::int64_t h = std::numeric_limits<std::int64_t>::max();  // unsigned 64-bit tops out here
  if constexpr (!(std::is_unsigned_v<Int> && sizeof(Int) == 8)) h = static_cast<std::int64_t>(hi);
  else if (hi < static_cast<Int>(h)) h = static_cast<std::int64_t>(hi);
  const auto l = static_cast<std::int64_t>(lo);
  return static_cast<Int>(checked_integer(x, l, h, kind, where, what));
}

// A value that need not throw: x rounded to nearest and clamped to [lo, hi]
// (NaN gives lo). For counters where a saturated value is the right answer.
std::int64_t saturating_round(double x, std::int64_t lo, std::int64_t hi);

}  // namespace midimotion::core
