// The second stage's neighbour columns against values worked out by hand.
#include "midimotion/learn/peak_context.h"

#include <gtest/gtest.h>

#include <vector>

#include "midimotion/core/error.h"
#include "test_util.h"

namespace midimotion::learn {
namespace {

TEST(PeakContext, ColumnsAreOwnOutputAndTheLargestBeforeAndAfterInEachWindow) {
  // Groups at 0, 0.15, 0.3, 0.7 and 1.5 s.
  const std::vector<double> t{0.0, 0.15, 0.3, 0.7, 1.5};
  core::Vector p(5);
  p << 0.9, 0.2, 0.6, 0.4, 0.8;
  const core::RowMatrix c = peak_context_columns(t, p);
  ASSERT_EQ(c.rows(), 5);
  ASSERT_EQ(c.cols(), kPeakContextInputs);
  EXPECT_EQ(c.col(0), p);
  // Windows 0.2, 0.4, 0.8 s: (before, after) for each, group at 0.3 s:
  // before within 0.2: 0.15 (0.2); within 0.4 and 0.8: 0 and 0.15 (0.9);
  // after within 0.2: none; within 0.4: 0.7 (0.4); within 0.8: 0.7 (0.4).
  const std::vector<double> at03{0.6, 0.2, 0.0, 0.9, 0.4, 0.9, 0.4};
  for (int k = 0; k < kPeakContextInputs; ++k) EXPECT_DOUBLE_EQ(c(2, k), at03[static_cast<std::size_t>(k)]) << k;
  // The first group has nothing before it; the last nothing after, and
  // 1.5 - 0.7 = 0.8 lies inside the widest window.
  EXPECT_EQ(c(0, 1), 0.0);
  EXPECT_EQ(c(0, 3), 0.0);
  EXPECT_DOUBLE_EQ(c(0, 2), 0.2);  // 0.15 within 0.2
  EXPECT_DOUBLE_EQ(c(0, 4), 0.6);  // 0.3 within 0.4
  EXPECT_EQ(c(4, 2), 0.0);
  EXPECT_EQ(c(4, 4), 0.0);
  EXPECT_EQ(c(4, 5), 0.4);
  EXPECT_EQ(c(4, 6), 0.0);
  EXPECT_EQ(testing::thrown_error([&] { peak_context_columns(t, core::Vector::Zero(3)); }).where().field, "p");
  EXPECT_EQ(peak_context_columns({}, core::Vector()).rows(), 0);
}

}  // namespace
}  // namespace midimotion::learn
