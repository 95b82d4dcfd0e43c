// core::find_extrema: prominence as the topographic definition (SciPy's
// peak_prominences), plateaus, ends and the threshold.
#include "midimotion/core/peaks.h"

#include <gtest/gtest.h>

#include <vector>

namespace mm = midimotion;

namespace {
mm::core::ExtremaResult run(const std::vector<double>& x, double p = 0.0) {
  return mm::core::find_extrema(x.data(), static_cast<Eigen::Index>(x.size()), p);
}
}  // namespace

TEST(FindExtrema, ProminencesByHand) {
  const auto r = run({0, 3, 1, 2, 1, 4, 0});
  ASSERT_EQ(r.maxima.size(), 3u);
  EXPECT_EQ(r.maxima[0].position, 1.0);
  EXPECT_EQ(r.maxima[0].prominence, 2.0);  // bases 0 (left end) and 1 (up to the 4)
  EXPECT_EQ(r.maxima[1].prominence, 1.0);  // bases 1 and 1
  EXPECT_EQ(r.maxima[2].prominence, 4.0);  // the highest: bases are the lowest samples
  ASSERT_EQ(r.minima.size(), 2u);           // the ends are never extrema
  EXPECT_EQ(r.minima[0].position, 2.0);
  EXPECT_EQ(r.minima[0].prominence, 2.0);
  EXPECT_EQ(r.minima[1].value, 1.0);
  EXPECT_EQ(r.minima[1].prominence, 2.0);
}

TEST(FindExtrema, PlateausEndsAndThreshold) {
  EXPECT_EQ(run({0, 2, 2, 2, 0}).maxima.at(0).position, 2.0);
  EXPECT_EQ(run({0, 2, 2, 0}).maxima.at(0).position, 1.5);
  EXPECT_TRUE(run({3, 2, 1, 0}).maxima.empty());
  EXPECT_TRUE(run({1, 1, 1}).maxima.empty());
  EXPECT_TRUE(run({}).minima.empty());
  const auto r = run({0, 3, 1, 2, 1, 4, 0}, 2.0);
  ASSERT_EQ(r.maxima.size(), 2u);
  EXPECT_EQ(r.maxima[1].value, 4.0);
  // Equal neighbouring peaks: the search passes an equal peak (only a
  // strictly higher sample stops it).
  const auto e = run({0, 2, 1, 2, 0});
  ASSERT_EQ(e.maxima.size(), 2u);
  EXPECT_EQ(e.maxima[0].prominence, 2.0);
  EXPECT_EQ(e.maxima[1].prominence, 2.0);
}
