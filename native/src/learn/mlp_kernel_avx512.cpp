// The AVX-512 kernels (mlp_kernel_body.inc with 8-lane vectors), compiled
// in a `#pragma GCC target` region so the library needs no -march flag;
// mlp_kernel.cpp calls them only on CPUs that have AVX-512F and DQ.
#include "mlp_kernel.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#ifdef MIDIMOTION_X86_KERNELS
#include <immintrin.h>

namespace midimotion::learn::detail {

#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx2,fma")
// GCC 12 reports the _mm512_undefined_pd() source operand inside its own
// AVX-512 intrinsic headers (e.g. _mm512_roundscale_pd) as uninitialised;
// the warning is about the header, not this code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace avx512 {
using V = __m512d;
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
inline V vscale2(V p, V n) { return _mm512_scalef_pd(p, n); }
#include "mlp_kernel_body.inc"
}  // namespace avx512
#pragma GCC diagnostic pop
#pragma GCC pop_options

}  // namespace midimotion::learn::detail

#endif
