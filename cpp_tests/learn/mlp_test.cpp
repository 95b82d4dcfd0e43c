#include "midimotion/learn/mlp.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"

namespace midimotion::learn {
namespace {

core::RowMatrix random_matrix(core::Rng& rng, Eigen::Index r, Eigen::Index c, double lo, double hi) {
  core::RowMatrix m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(lo, hi);
  return m;
}

struct Shape {
  int inputs, outputs;
  double decay;
};

class GradientTest : public ::testing::TestWithParam<Shape> {};

// The analytic gradient of both network shapes of SPEC 4 (22 -> 6 -> 1 and
// 41 -> 6 -> 4) equals central differences, with and without weight decay;
// 700 rows span more than one evaluation block.
TEST_P(GradientTest, MatchesCentralDifferences) {
  const Shape s = GetParam();
  core::Rng rng(7);
  const core::RowMatrix x = random_matrix(rng, 700, s.inputs, -2.0, 2.0);
  const core::RowMatrix t = random_matrix(rng, 700, s.outputs, 0.0, 1.0);
  CrossEntropyObjective f(s.inputs, 6, s.outputs, x, t, s.decay);
  Network net(s.inputs, 6, s.outputs);
  net.initialise(rng);
  const GradientCheck check = check_gradient(f.as_function(), net.pack(), 1e-5);
  EXPECT_LT(check.max_abs_error, 1e-8) << "worst weight " << check.worst_index;
  EXPECT_GT(check.analytic.norm(), 1e-3);  // the check compares something
}

INSTANTIATE_TEST_SUITE_P(Shapes, GradientTest,
                         ::testing::Values(Shape{22, 1, 0.0}, Shape{41, 4, 0.0},
                                           Shape{22, 1, 0.01}, Shape{41, 4, 0.01}));

// A large set is evaluated as two halves: one thread or two give the same
// bits, and the halves' sum equals the portable path's single sum to rounding.
TEST(CrossEntropyObjective, SplitEvaluationIsThreadIndependent) {
  core::Rng rng(11);
  const Eigen::Index rows = CrossEntropyObjective::kSplitRows + 1001;
  const core::RowMatrix x = random_matrix(rng, rows, 41, -2.0, 2.0);
  const core::RowMatrix t = random_matrix(rng, rows, 4, 0.0, 1.0);
  Network net(41, 6, 4);
  net.initialise(rng);
  const core::Vector w = net.pack();
  CrossEntropyObjective f(41, 6, 4, x, t, 0.01);
  core::Vector g2, g1, gp;
  f.use_two_threads(true);
  const double e2 = f(w, &g2);
  f.use_two_threads(false);
  const double e1 = f(w, &g1);
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(g1, g2);
  f.use_portable_path(true);
  const double ep = f(w, &gp);
  EXPECT_NEAR(ep, e1, 1e-12 * std::max(1.0, std::abs(ep)));
  EXPECT_LT((gp - g1).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(g1.norm(), 1e-3);
}

// The error is the mean cross-entropy minus the targets' entropy, computed
// directly here for a tiny net.
TEST(CrossEntropyObjective, ValueEqualsDirectComputation) {
  core::Rng rng(3);
  const core::RowMatrix x = random_matrix(rng, 5, 3, -1.0, 1.0);
  core::RowMatrix t = random_matrix(rng, 5, 2, 0.0, 1.0);
  t(0, 0) = 0.0;
  t(1, 1) = 1.0;
  Network net(3, 4, 2);
  net.initialise(rng);
  const double alpha = 0.05;
  CrossEntropyObjective f(3, 4, 2, x, t, alpha);
  double expect = 0.0;
  for (int n = 0; n < 5; ++n) {
    for (int k = 0; k < 2; ++k) {
      double a = net.b2[k];
      for (int j = 0; j < 4; ++j) {
        double h = net.b1[j];
        for (int i = 0; i < 3; ++i) h += x(n, i) * net.w1(i, j);
        a += std::tanh(h) * net.w2(j, k);
      }
      const double y = 1.0 / (1.0 + std::exp(-a));
      const double tt = t(n, k);
      double e = -(tt * std::log(y) + (1 - tt) * std::log(1 - y));
      if (tt > 0) e += tt * std::log(tt);
      if (tt < 1) e += (1 - tt) * std::log(1 - tt);
      expect += e / 5.0;
    }
  }
  expect += 0.5 * alpha * (net.w1.squaredNorm() + net.w2.squaredNorm());
  EXPECT_NEAR(f(net.pack(), nullptr), expect, 1e-12);
  // evaluate() agrees with the objective's forward pass.
  const core::RowMatrix y = net.evaluate(x);
  EXPECT_EQ(y.rows(), 5);
  EXPECT_EQ(y.cols(), 2);
  // A perfect fit has error 0: targets equal to the network's own outputs.
  CrossEntropyObjective self(3, 4, 2, x, y, 0.0);
  EXPECT_NEAR(self(net.pack(), nullptr), 0.0, 1e-12);
}

TEST(Network, PackUnpackRoundTrip) {
  core::Rng rng(1);
  Network a(41, 6, 4);
  a.initialise(rng);
  EXPECT_EQ(a.weight_count(), 42 * 6 + 7 * 4);
  Network b(41, 6, 4);
  b.unpack(a.pack());
  EXPECT_EQ(a.pack(), b.pack());
  EXPECT_EQ(a.w1, b.w1);
  EXPECT_THROW(b.unpack(core::Vector::Zero(3)), core::Error);
}

TEST(Network, SameSeedSameWeights) {
  core::Rng r1(99), r2(99), r3(100);
  Network a(22, 6, 1), b(22, 6, 1), c(22, 6, 1);
  a.initialise(r1);
  b.initialise(r2);
  c.initialise(r3);
  EXPECT_EQ(a.pack(), b.pack());
  EXPECT_NE(a.pack(), c.pack());
}

TEST(Network, SaturatedActivationsStayFinite) {
  Network net(1, 1, 1);
  net.w1(0, 0) = 1000.0;
  net.w2(0, 0) = 1000.0;
  core::RowMatrix x(2, 1);
  x << 5.0, -5.0;
  core::RowMatrix t(2, 1);
  t << 1.0, 0.0;
  CrossEntropyObjective f(1, 1, 1, x, t);
  core::Vector g;
  const double e = f(net.pack(), &g);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_NEAR(e, 0.0, 1e-12);
  EXPECT_TRUE(g.allFinite());
}

TEST(CrossEntropyObjective, RefusesBadData) {
  core::RowMatrix x = core::RowMatrix::Zero(4, 3), t = core::RowMatrix::Zero(4, 1);
  EXPECT_THROW(CrossEntropyObjective(3, 2, 1, x, core::RowMatrix::Zero(3, 1)), core::Error);
  EXPECT_THROW(CrossEntropyObjective(2, 2, 1, x, t), core::Error);
  EXPECT_THROW(CrossEntropyObjective(3, 2, 2, x, t), core::Error);
  core::RowMatrix bad = t;
  bad(1, 0) = 1.5;
  EXPECT_THROW(CrossEntropyObjective(3, 2, 1, x, bad), core::Error);
  core::RowMatrix nan = x;
  nan(0, 0) = std::nan("");
  EXPECT_THROW(CrossEntropyObjective(3, 2, 1, nan, t), core::Error);
  EXPECT_THROW(CrossEntropyObjective(3, 2, 1, x, t, -1.0), core::Error);
  EXPECT_THROW(CrossEntropyObjective(3, 2, 1, core::RowMatrix(0, 3), core::RowMatrix(0, 1)),
               core::Error);
  EXPECT_THROW(Network(0, 2, 1), core::Error);
}

}  // namespace
}  // namespace midimotion::learn

namespace midimotion::learn {
namespace {

// The vectorised kernel (when this CPU has one) and the portable path agree
// to rounding, on both network shapes, other hidden and output counts, and
// row counts that leave the last row-vector partial (or hold one row only).
// Each kernel is tried in turn (MIDIMOTION_KERNEL caps the choice; on a CPU
// without AVX-512 the two runs test the same kernel).
class KernelTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (const char* old = std::getenv("MIDIMOTION_KERNEL")) saved_ = old;
    setenv("MIDIMOTION_KERNEL", GetParam(), 1);
  }
  void TearDown() override {
    if (saved_.empty()) {
      unsetenv("MIDIMOTION_KERNEL");
    } else {
      setenv("MIDIMOTION_KERNEL", saved_.c_str(), 1);
    }
  }
  // The lanes the kernel asked for should have on this CPU (0: portable path).
  static int expected_lanes(const std::string& kernel, int nh) {
#if defined(__x86_64__)
    if (nh > 16) return 0;
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    if (kernel == "avx512" && avx512) return 8;
    return avx2 ? 4 : 0;
#else
    (void)kernel;
    (void)nh;
    return 0;
#endif
  }
  std::string saved_;
};

TEST_P(KernelTest, VectorKernelMatchesPortablePath) {
  struct Case {
    int nin, nh, nout;
    Eigen::Index rows;
    double weight_scale;  // large scales reach the saturated ends of tanh and logistic
    double weight_decay = 0.01;
  };
  for (const Case c : {Case{22, 6, 1, 1003, 4.0}, Case{41, 6, 4, 1003, 4.0}, Case{41, 13, 3, 1003, 4.0},
                       Case{3, 1, 1, 1003, 4.0}, Case{5, 16, 2, 77, 4.0}, Case{41, 9, 4, 1, 4.0},
                       Case{7, 6, 4, 13, 1000.0},
                       Case{7, 6, 4, 13, 1e200, 0.0}}) {  // exp arguments far past overflow
    SCOPED_TRACE(::testing::Message() << c.nin << "-" << c.nh << "-" << c.nout << " x " << c.rows
                                      << " rows, weights x" << c.weight_scale);
    core::Rng rng(21);
    core::RowMatrix x(c.rows, c.nin), t(c.rows, c.nout);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal() * 2.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = rng.uniform();
    Network net(c.nin, c.nh, c.nout);
    net.initialise(rng);
    net.w1 *= c.weight_scale;
    net.w2 *= c.weight_scale;
    CrossEntropyObjective fast(c.nin, c.nh, c.nout, x, t, c.weight_decay),
        slow(c.nin, c.nh, c.nout, x, t, c.weight_decay);
    EXPECT_EQ(fast.vector_lanes(), expected_lanes(GetParam(), c.nh));
    slow.use_portable_path(true);
    core::Vector gf, gs;
    const double ef = fast(net.pack(), &gf), es = slow(net.pack(), &gs);
    ASSERT_TRUE(std::isfinite(ef));
    ASSERT_TRUE(gf.allFinite());
    EXPECT_NEAR(ef, es, 1e-12 * std::max(1.0, std::abs(es)));
    EXPECT_LT((gf - gs).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, gs.cwiseAbs().maxCoeff()));
    EXPECT_EQ(fast(net.pack(), nullptr), ef);  // value alone = value with gradient
  }
}

// A NaN weight gives a NaN error on every path (SCG rejects a step by it).
TEST_P(KernelTest, NaNWeightGivesNaN) {
  core::Rng rng(8);
  core::RowMatrix x(40, 5), t(40, 2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = rng.uniform();
  Network net(5, 6, 2);
  net.initialise(rng);
  net.w1(2, 3) = std::nan("");
  CrossEntropyObjective fast(5, 6, 2, x, t), slow(5, 6, 2, x, t);
  slow.use_portable_path(true);
  core::Vector g;
  EXPECT_TRUE(std::isnan(fast(net.pack(), &g)));
  EXPECT_TRUE(std::isnan(fast(net.pack(), nullptr)));
  EXPECT_TRUE(std::isnan(slow(net.pack(), nullptr)));
}

// Large sets split into two halves: one thread or two give the same bits
// with each kernel.
TEST_P(KernelTest, SplitIsThreadIndependent) {
  core::Rng rng(12);
  const Eigen::Index rows = CrossEntropyObjective::kSplitRows + 77;
  core::RowMatrix x(rows, 22), t(rows, 1);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = rng.uniform();
  Network net(22, 6, 1);
  net.initialise(rng);
  CrossEntropyObjective f(22, 6, 1, x, t, 0.01);
  core::Vector g1, g2;
  f.use_two_threads(false);
  const double e1 = f(net.pack(), &g1);
  f.use_two_threads(true);
  const double e2 = f(net.pack(), &g2);
  EXPECT_EQ(e1, e2);
  EXPECT_EQ(g1, g2);
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest, ::testing::Values("avx512", "avx2"));

// More hidden units than the compiled kernels cover use the portable path.
TEST(CrossEntropyObjective, WideHiddenLayerUsesPortablePath) {
  core::Rng rng(5);
  core::RowMatrix x(50, 4), t(50, 2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = rng.uniform();
  CrossEntropyObjective wide(4, 17, 2, x, t);
  EXPECT_FALSE(wide.uses_vector_kernel());
  Network net(4, 17, 2);
  net.initialise(rng);
  core::Vector g;
  EXPECT_TRUE(std::isfinite(wide(net.pack(), &g)));
  EXPECT_EQ(g.size(), net.weight_count());
}

}  // namespace
}  // namespace midimotion::learn
