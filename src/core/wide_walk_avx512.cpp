// The wide walk for AVX-512: all 16 children of a node in one vector, lane 4r + c for child (c, r).
#include "core/isa.h"
#include "core/lane_tracing.h"
#include "core/wide_spans.h"
#include "core/wide_tree.h"
#include "core/wide_walk.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

HFE_ISA_BEGIN("avx512f")
namespace hfe::detail::avx512 {
namespace {

struct Lanes {
  static HFE_INLINE uint32_t test(const Spans& xs, const Spans& ys, const Segment& s, __m512 mins, __m512 maxs,
                                  float* te) {
    const __m512i pick = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    const __m512 xlo = _mm512_broadcast_f32x4(xs.lo), xhi = _mm512_broadcast_f32x4(xs.hi);
    const __m512 ylo = _mm512_permutexvar_ps(pick, _mm512_broadcast_f32x4(ys.lo));
    const __m512 yhi = _mm512_permutexvar_ps(pick, _mm512_broadcast_f32x4(ys.hi));
    const __m512 tIn = _mm512_max_ps(_mm512_max_ps(xlo, ylo), _mm512_set1_ps(s.tStart));
    const __m512 tOut = _mm512_min_ps(_mm512_min_ps(xhi, yhi), _mm512_set1_ps(s.tEnd));
    const __m512 oz = _mm512_set1_ps(s.oz), dz = _mm512_set1_ps(s.dz), pad = _mm512_set1_ps(s.zPad);
    const __m512 za = _mm512_add_ps(oz, _mm512_mul_ps(tIn, dz)), zb = _mm512_add_ps(oz, _mm512_mul_ps(tOut, dz));
    const __m512 zlo = _mm512_sub_ps(_mm512_min_ps(za, zb), pad), zhi = _mm512_add_ps(_mm512_max_ps(za, zb), pad);
    const __mmask16 ok = _mm512_cmp_ps_mask(tIn, tOut, _CMP_LE_OQ) & _mm512_cmp_ps_mask(zlo, maxs, _CMP_LE_OQ) &
                         _mm512_cmp_ps_mask(mins, zhi, _CMP_LE_OQ);
    _mm512_store_ps(te, tIn);
    return ok;
  }

  static HFE_INLINE __m512 join(const __m128 v[4]) {
    const __m512 a = _mm512_insertf32x4(_mm512_broadcast_f32x4(v[0]), v[1], 1);
    return _mm512_insertf32x4(_mm512_insertf32x4(a, v[2], 2), v[3], 3);
  }

  static HFE_INLINE uint32_t cellTest(const __m128 mins[4], const __m128 maxs[4], const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te) {
    return test(xs, ys, s, join(mins), join(maxs), te);
  }

  static HFE_INLINE uint32_t nodeTest(const WideNode& n, float lo, float hi, const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te, float* cmin, float* cmax) {
    const __m512 step = _mm512_set1_ps(quantStep(lo, hi));
    const __m512 qlo =
        _mm512_cvtepi32_ps(_mm512_cvtepu16_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(n.lo))));
    const __m512 qhi =
        _mm512_cvtepi32_ps(_mm512_cvtepu16_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(n.hi))));
    const __m512 mins = _mm512_add_ps(_mm512_set1_ps(lo), _mm512_mul_ps(qlo, step));
    const __m512 maxs = _mm512_sub_ps(_mm512_set1_ps(hi), _mm512_mul_ps(qhi, step));
    _mm512_store_ps(cmin, mins), _mm512_store_ps(cmax, maxs);
    return test(xs, ys, s, mins, maxs, te);
  }
};

#include "core/wide_walk.inc"

}  // namespace
}  // namespace hfe::detail::avx512
HFE_ISA_END

namespace hfe::detail {
void setWideWalkCallbacksAvx512(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats) {
  avx512::setCallbacks(geometry, quantized, tiled, collectStats);
}
}  // namespace hfe::detail
