// Times one error + gradient evaluation of the 41-6-4 network on N rows
// against the memory-bandwidth bound (best of `repeats`, thread CPU time) (one streaming read of the same N x 41
// doubles), and SCG iterations on the same data. Prints one JSON object.
//
// usage: bench_train_native [rows=130000] [iterations=200] [repeats=20]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "midimotion/core/rng.h"
#include "midimotion/learn/mlp.h"
#include "midimotion/learn/scg.h"

using namespace midimotion;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
// CPU time of this thread: on a shared, loaded machine wall time mostly
// measures the other processes; CPU time measures this code.
double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
template <class F>
double best_of(int repeats, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpu_now();
    f();
    best = std::min(best, cpu_now() - t0);
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const long rows = argc > 1 ? std::atol(argv[1]) : 130000;
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 200;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 20;
  core::Rng rng(1);
  core::RowMatrix x(rows, 41), t(rows, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.normal();
  // Targets from a teacher network, so that training has something to find.
  learn::Network teacher(41, 6, 4);
  teacher.initialise(rng);
  t = teacher.evaluate(x);

  // Bandwidth bound: one pass summing every input (the least any evaluation
  // must do). The result is printed so the compiler keeps the loop.
  double sink = 0.0;
  const double t_read = best_of(repeats, [&] {
    const double* p = x.data();
    const Eigen::Index n = x.size();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    Eigen::Index i = 0;
    for (; i + 4 <= n; i += 4) {
      s0 += p[i];
      s1 += p[i + 1];
      s2 += p[i + 2];
      s3 += p[i + 3];
    }
    for (; i < n; ++i) s0 += p[i];
    sink += s0 + s1 + s2 + s3;
  });

  learn::CrossEntropyObjective f(41, 6, 4, x, t, 0.0);
  learn::Network net(41, 6, 4);
  net.initialise(rng);
  const core::Vector w0 = net.pack();
  core::Vector g;
  const double t_value = best_of(repeats, [&] { sink += f(w0, nullptr); });
  const double t_grad = best_of(repeats, [&] { sink += f(w0, &g); });

  core::Vector w = w0;
  learn::ScgOptions opt;
  opt.max_iterations = iterations;
  opt.step_tolerance = 0.0;
  opt.error_tolerance = 0.0;
  const double t0 = now(), c0 = cpu_now();
  const learn::ScgReport rep = learn::minimise_scg(f.as_function(), w, opt);
  const double t_scg = now() - t0, c_scg = cpu_now() - c0;

  std::printf(
      "{\"rows\": %ld, \"bytes\": %ld, \"read_ms\": %.3f, \"read_gb_s\": %.2f, "
      "\"value_ms\": %.3f, \"value_grad_ms\": %.3f, \"grad_over_read\": %.2f, "
      "\"scg_iterations\": %d, \"scg_wall_s\": %.3f, \"scg_cpu_s\": %.3f, \"scg_evaluations\": %ld, "
      "\"initial_error\": %.6g, \"final_error\": %.6g, \"sink\": %g}\n",
      rows, static_cast<long>(x.size() * 8), t_read * 1e3, x.size() * 8 / t_read / 1e9,
      t_value * 1e3, t_grad * 1e3, t_grad / t_read, rep.iterations, t_scg, c_scg,
      rep.gradient_evaluations, rep.initial_error, rep.final_error, sink);
  return 0;
}
