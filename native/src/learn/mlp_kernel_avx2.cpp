// The AVX2+FMA kernels (mlp_kernel_body.inc with 4-lane vectors), compiled
// in a `#pragma GCC target` region so the library needs no -march flag;
// mlp_kernel.cpp calls them only on CPUs that have AVX2 and FMA.
#include "mlp_kernel.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#ifdef MIDIMOTION_X86_KERNELS
#include <immintrin.h>

namespace midimotion::learn::detail {

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {
using V = __m256d;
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
// p 2^n for integral n in [-1022, 1023]: 2^n is (n + 1023) << 52 as the bits of a double.
inline V vscale2(V p, V n) {
  const __m128i ni = _mm256_cvtpd_epi32(n);
  const __m256i e = _mm256_slli_epi64(_mm256_add_epi64(_mm256_cvtepi32_epi64(ni), _mm256_set1_epi64x(1023)), 52);
  return vmul(p, _mm256_castsi256_pd(e));
}
#include "mlp_kernel_body.inc"
}  // namespace avx2
#pragma GCC pop_options

}  // namespace midimotion::learn::detail

#endif
