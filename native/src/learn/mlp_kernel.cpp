// Run-time choice of the x86 kernels for the network error and gradient
// (mlp_kernel_avx512.cpp, mlp_kernel_avx2.cpp: the same code compiled for
// each instruction set), and the row-vector packing they read. Other CPUs
// and compilers use the portable Eigen path. Each kernel sums in a fixed
// order: the same CPU gives the same bits.
#include "mlp_kernel.h"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>

namespace midimotion::learn::detail {

void AlignedFree::operator()(double* p) const { std::free(p); }

AlignedDoubles allocate_aligned(std::size_t count) {
  const std::size_t bytes = std::max<std::size_t>(64, (count * sizeof(double) + 63) / 64 * 64);
  auto* p = static_cast<double*>(std::aligned_alloc(64, bytes));
  if (p == nullptr) throw std::bad_alloc();
  std::fill(p, p + bytes / sizeof(double), 0.0);
  return AlignedDoubles(p);
}

AlignedDoubles pack_rows(const double* src, Eigen::Index rows, int cols, int lanes) {
  const Eigen::Index vectors = (rows + lanes - 1) / lanes;
  AlignedDoubles out = allocate_aligned(static_cast<std::size_t>(vectors * lanes * cols));
  double* dst = out.get();
  for (Eigen::Index v = 0; v < vectors; ++v) {
    const Eigen::Index r0 = v * lanes;
    const int m = static_cast<int>(std::min<Eigen::Index>(lanes, rows - r0));
    double* block = dst + v * cols * lanes;
    for (int l = 0; l < m; ++l) {
      const double* row = src + (r0 + l) * cols;
      for (int c = 0; c < cols; ++c) block[c * lanes + l] = row[c];
    }
  }
  return out;
}

#ifdef MIDIMOTION_X86_KERNELS

Kernel select_kernel(int nin, int nh, int nout) {
  (void)nin;
  __builtin_cpu_init();
  // MIDIMOTION_KERNEL=avx2 or =portable caps the choice (to test and time
  // the other kernels on a CPU that has AVX-512); =avx512 or any other value
  // leaves it to the CPU.
  const char* cap = std::getenv("MIDIMOTION_KERNEL");
  const std::string ceiling = cap != nullptr ? cap : "";
  if (ceiling == "portable") return {};
  if (ceiling != "avx2" && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) {
    if (KernelFn f = avx512::pick(nh, nout)) return {f, avx512::kW};
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    if (KernelFn f = avx2::pick(nh, nout)) return {f, avx2::kW};
  }
  return {};
}

#else

Kernel select_kernel(int, int, int) { return {}; }

#endif

}  // namespace midimotion::learn::detail
