#include "midimotion/learn/scg.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>

#include "midimotion/core/error.h"
#include "midimotion/core/rng.h"

namespace midimotion::learn {
namespace {

// A convex quadratic 1/2 w'Aw - b'w: SCG reaches the exact minimiser A^-1 b.
TEST(Scg, QuadraticReachesExactMinimum) {
  core::Rng rng(5);
  const int n = 8;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = rng.uniform(-1, 1);
  const Eigen::MatrixXd a = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
  core::Vector b(n);
  for (int i = 0; i < n; ++i) b[i] = rng.uniform(-1, 1);
  Objective f = [&](const core::Vector& w, core::Vector* g) {
    if (g) *g = a * w - b;
    return 0.5 * w.dot(a * w) - b.dot(w);
  };
  core::Vector w = core::Vector::Zero(n);
  ScgOptions opt;
  opt.max_iterations = 200;
  opt.step_tolerance = 1e-12;
  opt.error_tolerance = 1e-15;
  const ScgReport rep = minimise_scg(f, w, opt);
  const core::Vector exact = a.ldlt().solve(b);
  EXPECT_LT((w - exact).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(rep.reason, StopReason::kConverged);
  EXPECT_NEAR(rep.final_error, f(exact, nullptr), 1e-12);
  EXPECT_LT(rep.final_error, rep.initial_error);
  EXPECT_GE(rep.gradient_evaluations, rep.iterations);
}

TEST(Scg, RosenbrockReachesOneOne) {
  Objective f = [](const core::Vector& w, core::Vector* g) {
    const double x = w[0], y = w[1];
    if (g) {
      g->resize(2);
      (*g)[0] = -2 * (1 - x) - 400 * x * (y - x * x);
      (*g)[1] = 200 * (y - x * x);
    }
    return (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
  };
  core::Vector w(2);
  w << -1.2, 1.0;
  ScgOptions opt;
  opt.max_iterations = 2000;
  opt.step_tolerance = 1e-12;
  opt.error_tolerance = 1e-16;
  const ScgReport rep = minimise_scg(f, w, opt);
  EXPECT_NEAR(w[0], 1.0, 1e-5);
  EXPECT_NEAR(w[1], 1.0, 1e-5);
  EXPECT_LT(rep.final_error, 1e-10);
}

// XOR with a 2-3-1 network: the error of SPEC 4 goes to (near) zero.
TEST(Scg, LearnsXor) {
  core::RowMatrix x(4, 2), t(4, 1);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  t << 0, 1, 1, 0;
  CrossEntropyObjective f(2, 3, 1, x, t);
  Network net(2, 3, 1);
  core::Rng rng(2);
  net.initialise(rng);
  core::Vector w = net.pack();
  ScgOptions opt;
  opt.max_iterations = 500;
  opt.error_threshold = 1e-4;
  const ScgReport rep = minimise_scg(f.as_function(), w, opt);
  EXPECT_EQ(rep.reason, StopReason::kErrorThreshold);
  EXPECT_LT(rep.final_error, 1e-4);
  net.unpack(w);
  const core::RowMatrix y = net.evaluate(x);
  EXPECT_LT(y(0, 0), 0.01);
  EXPECT_GT(y(1, 0), 0.99);
  EXPECT_GT(y(2, 0), 0.99);
  EXPECT_LT(y(3, 0), 0.01);
}

// Targets produced by a random 5-4-2 teacher are fitted by a student of the
// same shape to (near) zero relative cross-entropy.
TEST(Scg, RecoversTeacherNetwork) {
  core::Rng rng(11);
  Network teacher(5, 4, 2);
  teacher.initialise(rng);
  teacher.w1 *= 3.0;
  teacher.w2 *= 3.0;
  core::RowMatrix x(400, 5);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  const core::RowMatrix t = teacher.evaluate(x);
  CrossEntropyObjective f(5, 4, 2, x, t);
  Network student(5, 4, 2);
  student.initialise(rng);
  core::Vector w = student.pack();
  const double start = f(w, nullptr);
  ScgOptions opt;
  opt.max_iterations = 3000;
  opt.step_tolerance = 1e-10;
  opt.error_tolerance = 1e-14;
  const ScgReport rep = minimise_scg(f.as_function(), w, opt);
  EXPECT_GT(start, 0.1);
  EXPECT_LT(rep.final_error, 1e-6);
  student.unpack(w);
  EXPECT_LT((student.evaluate(x) - t).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(Scg, CancelStopsAtOnce) {
  Objective f = [](const core::Vector& w, core::Vector* g) {
    if (g) *g = 2.0 * w;
    return w.squaredNorm() + 1.0;
  };
  core::Vector w = core::Vector::Constant(3, 5.0);
  int calls = 0;
  ScgOptions opt;
  opt.progress = [&](long, long, double) { return ++calls < 1; };
  const ScgReport rep = minimise_scg(f, w, opt);
  EXPECT_EQ(rep.reason, StopReason::kCancelled);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_EQ(calls, 1);
}

TEST(Scg, MaxIterationsAndOptions) {
  Objective f = [](const core::Vector& w, core::Vector* g) {
    if (g) {
      g->resize(2);
      (*g)[0] = -2 * (1 - w[0]) - 400 * w[0] * (w[1] - w[0] * w[0]);
      (*g)[1] = 200 * (w[1] - w[0] * w[0]);
    }
    return (1 - w[0]) * (1 - w[0]) + 100 * std::pow(w[1] - w[0] * w[0], 2);
  };
  core::Vector w(2);
  w << -1.2, 1.0;
  ScgOptions opt;
  opt.max_iterations = 3;
  long last = 0;
  opt.progress = [&](long step, long total, double) {
    EXPECT_EQ(total, 3);
    last = step;
    return true;
  };
  const ScgReport rep = minimise_scg(f, w, opt);
  EXPECT_EQ(rep.reason, StopReason::kMaxIterations);
  EXPECT_EQ(rep.iterations, 3);
  EXPECT_EQ(last, 3);
  opt.max_iterations = 0;
  EXPECT_THROW(minimise_scg(f, w, opt), core::Error);
  EXPECT_STREQ(stop_reason_name(StopReason::kConverged), "converged");
  EXPECT_EQ(stop_reason_from_name("error_threshold"), StopReason::kErrorThreshold);
  EXPECT_THROW(stop_reason_from_name("bored"), core::Error);
}

}  // namespace
}  // namespace midimotion::learn
