// Times one error + gradient evaluation of the 41-6-4 network on N rows
// against the memory-bandwidth bound (one streaming read of the same N x 41
// input doubles; the 4 target columns, a tenth of the bytes, are left out),
// on one core and on both, the core's multiply-add rate, and SCG iterations
// on the same data. Times are wall seconds: the best of `repeats` for the
// reads and evaluations, one run for SCG. Prints one JSON object.
//
// usage: bench_train_native [rows=130000] [iterations=200] [repeats=20]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include "midimotion/core/rng.h"
#include "midimotion/learn/mlp.h"
#include "midimotion/learn/scg.h"

using namespace midimotion;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
template <class F>
double best_of(int repeats, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now();
    f();
    best = std::min(best, now() - t0);
  }
  return best;
}
// The least work any evaluation must do: one pass summing the inputs.
double sum(const double* p, Eigen::Index n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += p[i];
    s1 += p[i + 1];
    s2 += p[i + 2];
    s3 += p[i + 3];
  }
  for (; i < n; ++i) s0 += p[i];
  return s0 + s1 + s2 + s3;
}
#if defined(__GNUC__) && defined(__x86_64__)
// The machine's multiply-add rate on one core, in vector instructions per
// ns: twelve independent chains with distinct values (enough to cover the
// latency at two per cycle), at the vector width the kernel uses here
// (256-bit under MIDIMOTION_KERNEL=avx2).
#define MIDIMOTION_FMA12(V, FMA)                                                             \
  for (long k = 0; k < n; ++k) {                                                            \
    a0 = FMA(a0, m, c); a1 = FMA(a1, m, c); a2 = FMA(a2, m, c); a3 = FMA(a3, m, c);        \
    a4 = FMA(a4, m, c); a5 = FMA(a5, m, c); a6 = FMA(a6, m, c); a7 = FMA(a7, m, c);        \
    a8 = FMA(a8, m, c); a9 = FMA(a9, m, c); a10 = FMA(a10, m, c); a11 = FMA(a11, m, c);    \
  }
__attribute__((target("avx512f"), noinline)) double fma_chains_512(long n, double seed) {
  __m512d a0 = _mm512_set1_pd(seed), a1 = _mm512_set1_pd(seed + 1e-9), a2 = _mm512_set1_pd(seed + 2e-9),
          a3 = _mm512_set1_pd(seed + 3e-9), a4 = _mm512_set1_pd(seed + 4e-9), a5 = _mm512_set1_pd(seed + 5e-9),
          a6 = _mm512_set1_pd(seed + 6e-9), a7 = _mm512_set1_pd(seed + 7e-9), a8 = _mm512_set1_pd(seed + 8e-9),
          a9 = _mm512_set1_pd(seed + 9e-9), a10 = _mm512_set1_pd(seed + 1e-8), a11 = _mm512_set1_pd(seed + 1.1e-8);
  const __m512d m = _mm512_set1_pd(0.9999999), c = _mm512_set1_pd(1e-7);
  MIDIMOTION_FMA12(__m512d, _mm512_fmadd_pd)
  const __m512d s = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(a0, a1), _mm512_add_pd(a2, a3)),
                                  _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(a4, a5), _mm512_add_pd(a6, a7)),
                                                _mm512_add_pd(_mm512_add_pd(a8, a9), _mm512_add_pd(a10, a11))));
  double lanes[8];
  _mm512_storeu_pd(lanes, s);
  double sum = 0.0;
  for (double l : lanes) sum += l;
  return sum;
}
__attribute__((target("avx2,fma"), noinline)) double fma_chains_256(long n, double seed) {
  __m256d a0 = _mm256_set1_pd(seed), a1 = _mm256_set1_pd(seed + 1e-9), a2 = _mm256_set1_pd(seed + 2e-9),
          a3 = _mm256_set1_pd(seed + 3e-9), a4 = _mm256_set1_pd(seed + 4e-9), a5 = _mm256_set1_pd(seed + 5e-9),
          a6 = _mm256_set1_pd(seed + 6e-9), a7 = _mm256_set1_pd(seed + 7e-9), a8 = _mm256_set1_pd(seed + 8e-9),
          a9 = _mm256_set1_pd(seed + 9e-9), a10 = _mm256_set1_pd(seed + 1e-8), a11 = _mm256_set1_pd(seed + 1.1e-8);
  const __m256d m = _mm256_set1_pd(0.9999999), c = _mm256_set1_pd(1e-7);
  MIDIMOTION_FMA12(__m256d, _mm256_fmadd_pd)
  const __m256d s = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(a0, a1), _mm256_add_pd(a2, a3)),
                                  _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(a4, a5), _mm256_add_pd(a6, a7)),
                                                _mm256_add_pd(_mm256_add_pd(a8, a9), _mm256_add_pd(a10, a11))));
  double lanes[4];
  _mm256_storeu_pd(lanes, s);
  return lanes[0] + lanes[1] + lanes[2] + lanes[3];
}
double fma_per_ns(int repeats, double& sink) {
  __builtin_cpu_init();
  const char* cap = std::getenv("MIDIMOTION_KERNEL");
  const bool wide = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                    !(cap != nullptr && std::string(cap) == "avx2");
  if (!wide && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) return 0.0;
  const long n = 10000000;
  const double t = best_of(repeats, [&] { sink += wide ? fma_chains_512(n, 1.0) : fma_chains_256(n, 1.0); });
  return 12.0 * n / t * 1e-9;
}
#else
double fma_per_ns(int, double&) { return 0.0; }
#endif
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

  // Bandwidth bound on one core, and on two (each core reads one half, as
  // the two-thread evaluation does). The sums are printed so that the
  // compiler keeps the loops.
  double sink = 0.0;
  const double read_1 = best_of(repeats, [&] { sink += sum(x.data(), x.size()); });
  const double read_2 = best_of(repeats, [&] {
    const Eigen::Index half = x.size() / 2;
    double other = 0.0;
    std::thread worker([&] { other = sum(x.data() + half, x.size() - half); });
    sink += sum(x.data(), half);
    worker.join();
    sink += other;
  });

  learn::CrossEntropyObjective f(41, 6, 4, x, t, 0.0);
  learn::Network net(41, 6, 4);
  net.initialise(rng);
  const core::Vector w0 = net.pack();
  core::Vector g;
  f.use_two_threads(false);
  const double value_1 = best_of(repeats, [&] { sink += f(w0, nullptr); });
  const double grad_1 = best_of(repeats, [&] { sink += f(w0, &g); });
  f.use_two_threads(true);
  const double value_2 = best_of(repeats, [&] { sink += f(w0, nullptr); });
  const double grad_2 = best_of(repeats, [&] { sink += f(w0, &g); });

  core::Vector w = w0;
  learn::ScgOptions opt;
  opt.max_iterations = iterations;
  opt.step_tolerance = 0.0;
  opt.error_tolerance = 0.0;
  const double t0 = now();
  const learn::ScgReport rep = learn::minimise_scg(f.as_function(), w, opt);
  const double t_scg = now() - t0;

  const double fma_rate = fma_per_ns(5, sink);
  const double bound = std::min(read_1, read_2);
  std::printf(
      "{\"rows\": %ld, \"bytes\": %ld, \"vector_kernel\": %s, "
      "\"read_ms_1_core\": %.3f, \"read_ms_2_cores\": %.3f, \"bound_ms\": %.3f, \"bound_gb_s\": %.2f, "
      "\"value_ms_1_core\": %.3f, \"value_grad_ms_1_core\": %.3f, "
      "\"value_ms_2_cores\": %.3f, \"value_grad_ms_2_cores\": %.3f, "
      "\"value_grad_over_bound\": %.2f, \"value_grad_1_core_over_read_1_core\": %.2f, "
      "\"vector_fma_per_ns_1_core\": %.2f, \"scg_iterations\": %d, \"scg_wall_s\": %.3f, \"scg_evaluations\": %ld, "
      "\"initial_error\": %.6g, \"final_error\": %.6g, \"sink\": %g}\n",
      rows, static_cast<long>(x.size() * 8), f.uses_vector_kernel() ? "true" : "false", read_1 * 1e3,
      read_2 * 1e3, bound * 1e3, x.size() * 8 / bound / 1e9, value_1 * 1e3, grad_1 * 1e3, value_2 * 1e3,
      grad_2 * 1e3, grad_2 / bound, grad_1 / read_1, fma_rate, rep.iterations, t_scg, rep.gradient_evaluations,
      rep.initial_error, rep.final_error, sink);
  return 0;
}
