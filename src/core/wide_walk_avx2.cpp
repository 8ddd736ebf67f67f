// The wide walk for AVX2: a node's 16 children tested eight at a time, two rows of children per vector.
#include "core/isa.h"
#include "core/lane_tracing.h"
#include "core/wide_spans.h"
#include "core/wide_tree.h"
#include "core/wide_walk.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

HFE_ISA_BEGIN("avx2")
namespace hfe::detail::avx2 {
namespace {

struct Lanes {
  // Rows 2h and 2h + 1 of children: entry t into te[8h..], the lanes that pass.
  static HFE_INLINE uint32_t rows(int h, const Spans& xs, const Spans& ys, const Segment& s, __m256 mins, __m256 maxs,
                                  float* te) {
    const __m256i pick = h == 0 ? _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1) : _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3);
    const __m256 xlo = _mm256_set_m128(xs.lo, xs.lo), xhi = _mm256_set_m128(xs.hi, xs.hi);
    const __m256 ylo = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(ys.lo), pick);
    const __m256 yhi = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(ys.hi), pick);
    const __m256 tIn = _mm256_max_ps(_mm256_max_ps(xlo, ylo), _mm256_set1_ps(s.tStart));
    const __m256 tOut = _mm256_min_ps(_mm256_min_ps(xhi, yhi), _mm256_set1_ps(s.tEnd));
    const __m256 oz = _mm256_set1_ps(s.oz), dz = _mm256_set1_ps(s.dz), pad = _mm256_set1_ps(s.zPad);
    const __m256 za = _mm256_add_ps(oz, _mm256_mul_ps(tIn, dz)), zb = _mm256_add_ps(oz, _mm256_mul_ps(tOut, dz));
    const __m256 zlo = _mm256_sub_ps(_mm256_min_ps(za, zb), pad), zhi = _mm256_add_ps(_mm256_max_ps(za, zb), pad);
    const __m256 ok =
        _mm256_and_ps(_mm256_cmp_ps(tIn, tOut, _CMP_LE_OQ),
                      _mm256_and_ps(_mm256_cmp_ps(zlo, maxs, _CMP_LE_OQ), _mm256_cmp_ps(mins, zhi, _CMP_LE_OQ)));
    _mm256_store_ps(te + 8 * h, tIn);
    return uint32_t(_mm256_movemask_ps(ok)) << (8 * h);
  }

  static HFE_INLINE uint32_t cellTest(const __m128 mins[4], const __m128 maxs[4], const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te) {
    return rows(0, xs, ys, s, _mm256_set_m128(mins[1], mins[0]), _mm256_set_m128(maxs[1], maxs[0]), te) |
           rows(1, xs, ys, s, _mm256_set_m128(mins[3], mins[2]), _mm256_set_m128(maxs[3], maxs[2]), te);
  }

  static HFE_INLINE uint32_t nodeTest(const WideNode& n, float lo, float hi, const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te, float* cmin, float* cmax) {
    const __m256 step = _mm256_set1_ps(quantStep(lo, hi)), vlo = _mm256_set1_ps(lo), vhi = _mm256_set1_ps(hi);
    uint32_t mask = 0;
    for (int h = 0; h < 2; ++h) {
      const __m256 qlo =
          _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(n.lo + 8 * h))));
      const __m256 qhi =
          _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(n.hi + 8 * h))));
      const __m256 mins = _mm256_add_ps(vlo, _mm256_mul_ps(qlo, step));
      const __m256 maxs = _mm256_sub_ps(vhi, _mm256_mul_ps(qhi, step));
      _mm256_store_ps(cmin + 8 * h, mins), _mm256_store_ps(cmax + 8 * h, maxs);
      mask |= rows(h, xs, ys, s, mins, maxs, te);
    }
    return mask;
  }
};

#include "core/wide_walk.inc"

}  // namespace
}  // namespace hfe::detail::avx2
HFE_ISA_END

namespace hfe::detail {
void setWideWalkCallbacksAvx2(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats) {
  avx2::setCallbacks(geometry, quantized, tiled, collectStats);
}
}  // namespace hfe::detail
