// The size policy and the checked float-to-integer conversion (core/limits.h).
#include "midimotion/core/limits.h"
#include "midimotion/core/types.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mm = midimotion;
using mm::core::Error;
using mm::core::ErrorKind;

namespace {

std::string message_of(void (*f)()) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Limits, FrameRateErrorsNameTheValueAndTheLimit) {
  mm::core::Location where;
  where.field = "fps";
  EXPECT_NO_THROW(mm::core::check_frame_rate(1000.0, ErrorKind::kCorrupt, where));
  const std::string m = message_of([] { mm::core::check_frame_rate(1e7, ErrorKind::kCorrupt, {}); });
  EXPECT_NE(m.find("1e+07"), std::string::npos) << m;
  EXPECT_NE(m.find("1000 fps"), std::string::npos) << m;
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(mm::core::check_frame_rate(bad, ErrorKind::kCorrupt, where), Error) << bad;
}

TEST(Limits, FrameCountOfASpanIsBoundedBeforeAnyAllocation) {
  // The grid from t = 0 to t = 10 s at 60 fps has 601 frames.
  EXPECT_EQ(mm::core::frame_count(10.0, 60.0, ErrorKind::kCorrupt, {}), 601);
  EXPECT_EQ(mm::core::frame_count(0.0, 60.0, ErrorKind::kCorrupt, {}), 1);
  // A 90-byte CSV spanning 1e6 s at 60 fps would be 60 M frames.
  EXPECT_THROW(mm::core::frame_count(1e6, 60.0, ErrorKind::kCorrupt, {}), Error);
  // Under the duration limit but over the frame limit: 6 h at 1000 fps.
  const std::string m = message_of([] { mm::core::frame_count(21600.0, 1000.0, ErrorKind::kCorrupt, {}); });
  EXPECT_NE(m.find("16777216"), std::string::npos) << m;
  EXPECT_THROW(mm::core::frame_count(std::nan(""), 60.0, ErrorKind::kCorrupt, {}), Error);
  EXPECT_THROW(mm::core::frame_count(-1.0, 60.0, ErrorKind::kCorrupt, {}), Error);
}

TEST(Limits, GeneratedFramesStopAtSixHoursAtSixtyFps) {
  // 6 hours at 60 fps (the grid's 1,296,001 frames) is the most one
  // generation makes; a frame more is refused with the span, the rate and
  // what to lower.
  EXPECT_EQ(mm::core::kMaxGeneratedFrames, 21600 * 60 + 1);
  EXPECT_NO_THROW(mm::core::check_generated_frames(mm::core::kMaxGeneratedFrames, 60.0, ErrorKind::kCorrupt, {}));
  const std::string m = message_of(
      [] { mm::core::check_generated_frames(mm::core::kMaxGeneratedFrames + 1, 240.0, ErrorKind::kCorrupt, {}); });
  EXPECT_NE(m.find("1296002 frames"), std::string::npos) << m;
  EXPECT_NE(m.find("1.50 hours at 240 fps"), std::string::npos) << m;
  EXPECT_NE(m.find("limit of 1296001"), std::string::npos) << m;
  EXPECT_NE(m.find("lower the frame rate or the duration"), std::string::npos) << m;
  EXPECT_THROW(mm::core::check_generated_frames(-1, 60.0, ErrorKind::kCorrupt, {}), Error);
}

TEST(Limits, ToIntegerRejectsWhatDoesNotFitInsteadOfWrapping) {
  using mm::core::to_integer;
  EXPECT_EQ(to_integer<int>(42.0, ErrorKind::kCorrupt, {}, "id"), 42);
  EXPECT_EQ(to_integer<long>(-7.0, ErrorKind::kCorrupt, {}, "frame"), -7L);
  EXPECT_THROW(to_integer<int>(1e20, ErrorKind::kCorrupt, {}, "id"), Error);
  EXPECT_THROW(to_integer<long>(1e30, ErrorKind::kCorrupt, {}, "frame"), Error);
  EXPECT_THROW(to_integer<long>(9223372036854775808.0, ErrorKind::kCorrupt, {}, "frame"), Error);
  EXPECT_EQ(to_integer<long>(-9223372036854775808.0, ErrorKind::kCorrupt, {}, "frame"),
            std::numeric_limits<long>::min());
  EXPECT_THROW(to_integer<int>(std::nan(""), ErrorKind::kCorrupt, {}, "id"), Error);
  EXPECT_THROW(to_integer<int>(1.5, ErrorKind::kCorrupt, {}, "id"), Error);
  EXPECT_THROW(to_integer<unsigned>(-1.0, ErrorKind::kCorrupt, {}, "n"), Error);
  EXPECT_EQ(to_integer<std::uint64_t>(1e18, ErrorKind::kCorrupt, {}, "n"), 1000000000000000000ULL);
  EXPECT_THROW(to_integer<int>(5.0, ErrorKind::kCorrupt, {}, "n", 0, 4), Error);
  try {
    to_integer<int>(1e20, ErrorKind::kCorrupt, {}, "bone id");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bone id 1e+20"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2147483647"), std::string::npos) << e.what();
  }
}

TEST(Limits, SaturatingRoundClampsAndNeverOverflows) {
  using mm::core::saturating_round;
  EXPECT_EQ(saturating_round(2.4, 0, 10), 2);
  EXPECT_EQ(saturating_round(2.6, 0, 10), 3);
  EXPECT_EQ(saturating_round(1e300, 0, 10), 10);
  EXPECT_EQ(saturating_round(-1e300, 0, 10), 0);
  EXPECT_EQ(saturating_round(std::nan(""), 3, 10), 3);
  const auto big = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(saturating_round(1e19, 0, big), big);
}

TEST(Limits, TakeValidateAppliesThePolicy) {
  mm::core::Take t;
  t.left = mm::core::Positions::Zero(2, 3);
  t.right = mm::core::Positions::Zero(2, 3);
  t.fps = 60.0;
  EXPECT_NO_THROW(t.validate());
  t.fps = 1e7;
  EXPECT_THROW(t.validate(), Error);
  t.fps = std::nan("");
  EXPECT_THROW(t.validate(), Error);
}
