// Run-time selected x86 kernels for the network error and gradient: the
// same code (mlp_kernel_body.inc) compiled for AVX-512 and for AVX2+FMA in
// `#pragma GCC target` regions, so the library itself needs no -march flag
// and runs anywhere (other CPUs and compilers use the portable Eigen path).
// Each kernel sums in a fixed order: the same CPU gives the same bits.
#include "mlp_kernel.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#define MIDIMOTION_X86_KERNELS 1
#include <immintrin.h>
#endif

namespace midimotion::learn::detail {

#ifdef MIDIMOTION_X86_KERNELS

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {
using V = __m256d;
constexpr int kW = 4;
inline V vset1(double x) { return _mm256_set1_pd(x); }
inline V vzero() { return _mm256_setzero_pd(); }
inline V vload(const double* p) { return _mm256_loadu_pd(p); }
inline void vstore(double* p, V v) { _mm256_storeu_pd(p, v); }
inline V vadd(V a, V b) { return _mm256_add_pd(a, b); }
inline V vsub(V a, V b) { return _mm256_sub_pd(a, b); }
inline V vmul(V a, V b) { return _mm256_mul_pd(a, b); }
inline V vdiv(V a, V b) { return _mm256_div_pd(a, b); }
inline V vfma(V a, V b, V c) { return _mm256_fmadd_pd(a, b, c); }
inline V vmax(V a, V b) { return _mm256_max_pd(a, b); }
inline V vmin(V a, V b) { return _mm256_min_pd(a, b); }
inline V vabs(V a) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a); }
inline V vneg(V a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
inline V vround(V a) { return _mm256_round_pd(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
inline V vselect_ge(V a, V x, V y) {
  return _mm256_blendv_pd(y, x, _mm256_cmp_pd(a, _mm256_setzero_pd(), _CMP_GE_OQ));
}
inline V vselect_gt(V a, V b, V x, V y) { return _mm256_blendv_pd(y, x, _mm256_cmp_pd(a, b, _CMP_GT_OQ)); }
// 2^n for integral n in [-1022, 1023]: (n + 1023) << 52 as the bits of a double.
inline V vexp2i(V n) {
  const __m128i ni = _mm256_cvtpd_epi32(n);
  const __m256i e = _mm256_slli_epi64(_mm256_add_epi64(_mm256_cvtepi32_epi64(ni), _mm256_set1_epi64x(1023)), 52);
  return _mm256_castsi256_pd(e);
}
#include "mlp_kernel_body.inc"
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx2,fma")
namespace avx512 {
using V = __m512d;
constexpr int kW = 8;
inline V vset1(double x) { return _mm512_set1_pd(x); }
inline V vzero() { return _mm512_setzero_pd(); }
inline V vload(const double* p) { return _mm512_loadu_pd(p); }
inline void vstore(double* p, V v) { _mm512_storeu_pd(p, v); }
inline V vadd(V a, V b) { return _mm512_add_pd(a, b); }
inline V vsub(V a, V b) { return _mm512_sub_pd(a, b); }
inline V vmul(V a, V b) { return _mm512_mul_pd(a, b); }
inline V vdiv(V a, V b) { return _mm512_div_pd(a, b); }
inline V vfma(V a, V b, V c) { return _mm512_fmadd_pd(a, b, c); }
inline V vmax(V a, V b) { return _mm512_max_pd(a, b); }
inline V vmin(V a, V b) { return _mm512_min_pd(a, b); }
inline V vabs(V a) { return _mm512_abs_pd(a); }
inline V vneg(V a) { return _mm512_xor_pd(a, _mm512_set1_pd(-0.0)); }
inline V vround(V a) { return _mm512_roundscale_pd(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
inline V vselect_ge(V a, V x, V y) {
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, _mm512_setzero_pd(), _CMP_GE_OQ), y, x);
}
inline V vselect_gt(V a, V b, V x, V y) {
  return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_GT_OQ), y, x);
}
inline V vexp2i(V n) {
  const __m512i e = _mm512_slli_epi64(_mm512_add_epi64(_mm512_cvtpd_epi64(n), _mm512_set1_epi64(1023)), 52);
  return _mm512_castsi512_pd(e);
}
#include "mlp_kernel_body.inc"
}  // namespace avx512
#pragma GCC pop_options

KernelFn select_kernel(int nin, int nh, int nout) {
  (void)nin;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) {
    if (KernelFn f = avx512::pick(nh, nout)) return f;
  }
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return avx2::pick(nh, nout);
  return nullptr;
}

#else

KernelFn select_kernel(int, int, int) { return nullptr; }

#endif

}  // namespace midimotion::learn::detail
