// The quartic segment and the chained curve (SPEC 5 step 7).
#include "midimotion/generate/quartic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"

namespace mg = midimotion::generate;

TEST(QuarticSegment, MeetsItsEndConditions) {
  for (double d : {1.0, -0.7, 2.5}) {
    for (double a : {0.0, 3.0 * d, 12.0 * d, -5.0, 40.0}) {
      const mg::QuarticSegment s{0.3, d, a};
      EXPECT_NEAR(s.value(0.0), 0.3, 1e-15);
      EXPECT_NEAR(s.value(1.0), 0.3 + d, 1e-12);
      EXPECT_NEAR(s.d1(0.0), 0.0, 1e-15);
      EXPECT_NEAR(s.d1(1.0), 0.0, 1e-12);
      EXPECT_NEAR(s.d2(0.0), a, 1e-12);
      EXPECT_NEAR(s.d2(1.0), a - 12.0 * d, 1e-12);
      // Derivatives agree with finite differences of the value.
      for (double u : {0.2, 0.5, 0.9}) {
        const double h = 1e-5;
        EXPECT_NEAR(s.d1(u), (s.value(u + h) - s.value(u - h)) / (2 * h), 1e-7);
        EXPECT_NEAR(s.d2(u), (s.d1(u + h) - s.d1(u - h)) / (2 * h), 1e-6);
      }
    }
  }
}

// The 1.78 and 12 of SPEC 5 step 2: over the whole no-overshoot range of a,
// the peak |p'| is 16/9 |D| and the peak |p''| is 12 |D|.
TEST(QuarticSegment, PeakSpeedAndAccelerationFactors) {
  double vmax_all = 0.0, amax_all = 0.0, vmax_at0 = 0.0;
  for (int ia = 0; ia <= 24; ++ia) {
    const double a = 12.0 * ia / 24.0;
    const mg::QuarticSegment s{0.0, 1.0, a};
    for (int k = 0; k <= 6000; ++k) {
      const double u = k / 6000.0;
      vmax_all = std::max(vmax_all, std::abs(s.d1(u)));
      amax_all = std::max(amax_all, std::abs(s.d2(u)));
      if (ia == 0) vmax_at0 = std::max(vmax_at0, std::abs(s.d1(u)));
    }
  }
  EXPECT_NEAR(vmax_at0, 16.0 / 9.0, 1e-6);  // at u = 2/3
  EXPECT_NEAR(vmax_all, 16.0 / 9.0, 1e-6);
  EXPECT_NEAR(amax_all, 12.0, 1e-9);
  EXPECT_NEAR(mg::kQuarticSpeedFactor, 1.78, 0.003);
  EXPECT_DOUBLE_EQ(mg::kQuarticAccelFactor, 12.0);
}

TEST(QuarticSegment, NoOvershootExactlyInsideTheClampRange) {
  for (double d : {1.0, -1.0}) {
    for (double a : {-0.5 * std::abs(d), 0.0, 6.0 * d, 12.0 * d, 13.0 * d, -1.0 * d}) {
      const mg::QuarticSegment s{0.0, d, a};
      double lo = 0.0, hi = 0.0;
      for (int k = 0; k <= 2000; ++k) {
        const double v = s.value(k / 2000.0);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const bool inside = (d > 0 ? (a >= 0 && a <= 12 * d) : (a <= 0 && a >= 12 * d));
      const bool overshoots = lo < std::min(0.0, d) - 1e-12 || hi > std::max(0.0, d) + 1e-12;
      EXPECT_EQ(inside, !overshoots) << "d=" << d << " a=" << a;
      bool clamped = false;
      const double c = mg::clamp_start_accel(a, d, &clamped);
      EXPECT_EQ(clamped, !inside);
      if (inside) EXPECT_EQ(c, a);
      else EXPECT_TRUE(c == 0.0 || c == 12.0 * d);
    }
  }
  bool clamped = false;
  EXPECT_EQ(mg::clamp_start_accel(0.5, 0.0, &clamped), 0.0);
  EXPECT_TRUE(clamped);
}

// A random oscillating curve: C1 everywhere, C2 except at the counted
// clamps, and never beyond its neighbouring control points.
TEST(QuarticCurve, ContinuityAndNoOvershoot) {
  midimotion::core::Rng rng(7);
  std::vector<double> t{0.0}, p{0.0};
  for (int i = 1; i < 60; ++i) {
    t.push_back(t.back() + rng.uniform(0.15, 0.9));
    p.push_back((i % 2 ? 1.0 : -1.0) * rng.uniform(0.05, 0.4) + rng.uniform(-0.1, 0.1));
  }
  const mg::QuarticCurve c(t, p);
  ASSERT_EQ(c.segments(), t.size() - 1);
  int clamps = 0, c2_breaks = 0;
  for (std::size_t k = 0; k < c.segments(); ++k) {
    clamps += c.clamped()[k];
    const double h = 1e-9;
    // C0, C1 at every control point.
    EXPECT_NEAR(c.value(t[k]), p[k], 1e-12);
    EXPECT_NEAR(c.velocity(t[k] + h), 0.0, 1e-6);
    if (k > 0) {
      EXPECT_NEAR(c.velocity(t[k] - h), 0.0, 1e-6);
      const double left = c.acceleration(t[k] - 1e-9), right = c.acceleration(t[k] + 1e-9);
      const bool c2 = std::abs(left - right) < 1e-5 * (1.0 + std::abs(left));
      if (!c2) ++c2_breaks;
      EXPECT_EQ(!c2, c.clamped()[k] != 0) << "control point " << k;
    }
    // No overshoot: each segment stays between its two control points.
    const double lo = std::min(p[k], p[k + 1]), hi = std::max(p[k], p[k + 1]);
    for (int j = 0; j <= 50; ++j) {
      const double v = c.value(t[k] + (t[k + 1] - t[k]) * j / 50.0);
      EXPECT_GE(v, lo - 1e-12);
      EXPECT_LE(v, hi + 1e-12);
    }
  }
  EXPECT_EQ(clamps, c.clamps());
  EXPECT_EQ(c2_breaks, c.clamps() - c.clamped()[0]);
  EXPECT_GT(c.clamps(), 0);  // this curve does need clamps
  EXPECT_LT(c.clamps(), static_cast<int>(c.segments()));
  // Holds outside its control times.
  EXPECT_EQ(c.value(-1.0), p.front());
  EXPECT_EQ(c.value(t.back() + 5.0), p.back());
}

TEST(QuarticCurve, CarriesAccelerationInTimeUnits) {
  // Two segments of different durations, the first starting from rest: the
  // second's start acceleration per s^2 equals the first's end acceleration.
  const mg::QuarticCurve c({0.0, 1.0, 1.5}, {0.0, 1.0, 0.2});
  EXPECT_EQ(c.clamps(), 0);
  EXPECT_NEAR(c.segment_accel()[1], (0.0 - 12.0) * 0.25, 1e-12);
  EXPECT_NEAR(c.acceleration(1.0 - 1e-12), c.acceleration(1.0), 1e-6);
}

TEST(QuarticCurve, SampleMatchesPointwiseEvaluation) {
  const mg::QuarticCurve c({0.1, 0.6, 1.3, 2.0}, {0.0, 0.5, -0.2, 0.3});
  std::vector<double> v(150), dv(150);
  c.sample(60.0, 150, v.data(), dv.data());
  for (int i = 0; i < 150; ++i) {
    EXPECT_NEAR(v[i], c.value(i / 60.0), 1e-14);
    EXPECT_NEAR(dv[i], c.velocity(i / 60.0), 1e-12);
  }
}

TEST(QuarticCurve, RejectsBadControlPoints) {
  EXPECT_THROW(mg::QuarticCurve({}, {}), midimotion::core::Error);
  EXPECT_THROW(mg::QuarticCurve({0.0, 0.0}, {1.0, 2.0}), midimotion::core::Error);
  EXPECT_THROW(mg::QuarticCurve({0.0, 1.0}, {1.0}), midimotion::core::Error);
  EXPECT_THROW(mg::QuarticCurve({0.0, NAN}, {1.0, 2.0}), midimotion::core::Error);
}
