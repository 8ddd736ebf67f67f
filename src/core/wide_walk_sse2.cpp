// The wide walk for SSE2, every x86-64's baseline: a node's 16 children tested four at a time, a row of
// children per vector.
#include "core/lane_tracing.h"
#include "core/wide_spans.h"
#include "core/wide_tree.h"
#include "core/wide_walk.h"

#include <algorithm>
#include <cmath>

namespace hfe::detail::sse2 {
namespace {

template <int kRow>
HFE_INLINE __m128 laneOf(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(kRow, kRow, kRow, kRow));
}

struct Lanes {
  // One row r of children: entry t into te[4r..], the lanes that pass.
  template <int kRow>
  static HFE_INLINE uint32_t row(const Spans& xs, const Spans& ys, const Segment& s, __m128 mins, __m128 maxs,
                                 float* te) {
    const __m128 tIn = _mm_max_ps(_mm_max_ps(xs.lo, laneOf<kRow>(ys.lo)), _mm_set1_ps(s.tStart));
    const __m128 tOut = _mm_min_ps(_mm_min_ps(xs.hi, laneOf<kRow>(ys.hi)), _mm_set1_ps(s.tEnd));
    const __m128 oz = _mm_set1_ps(s.oz), dz = _mm_set1_ps(s.dz), pad = _mm_set1_ps(s.zPad);
    const __m128 za = _mm_add_ps(oz, _mm_mul_ps(tIn, dz)), zb = _mm_add_ps(oz, _mm_mul_ps(tOut, dz));
    const __m128 zlo = _mm_sub_ps(_mm_min_ps(za, zb), pad), zhi = _mm_add_ps(_mm_max_ps(za, zb), pad);
    const __m128 ok = _mm_and_ps(_mm_cmple_ps(tIn, tOut), _mm_and_ps(_mm_cmple_ps(zlo, maxs), _mm_cmple_ps(mins, zhi)));
    _mm_store_ps(te + 4 * kRow, tIn);
    return uint32_t(_mm_movemask_ps(ok)) << (4 * kRow);
  }

  static HFE_INLINE uint32_t cellTest(const __m128 mins[4], const __m128 maxs[4], const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te) {
    return row<0>(xs, ys, s, mins[0], maxs[0], te) | row<1>(xs, ys, s, mins[1], maxs[1], te) |
           row<2>(xs, ys, s, mins[2], maxs[2], te) | row<3>(xs, ys, s, mins[3], maxs[3], te);
  }

  static HFE_INLINE uint32_t nodeTest(const WideNode& n, float lo, float hi, const Spans& xs, const Spans& ys,
                                      const Segment& s, float* te, float* cmin, float* cmax) {
    const __m128 step = _mm_set1_ps(quantStep(lo, hi)), vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi);
    const __m128i zero = _mm_setzero_si128();
    __m128 mins[4], maxs[4];
    for (int h = 0; h < 2; ++h) {
      const __m128i qlo = _mm_load_si128(reinterpret_cast<const __m128i*>(n.lo + 8 * h));
      const __m128i qhi = _mm_load_si128(reinterpret_cast<const __m128i*>(n.hi + 8 * h));
      mins[2 * h] = _mm_add_ps(vlo, _mm_mul_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(qlo, zero)), step));
      mins[2 * h + 1] = _mm_add_ps(vlo, _mm_mul_ps(_mm_cvtepi32_ps(_mm_unpackhi_epi16(qlo, zero)), step));
      maxs[2 * h] = _mm_sub_ps(vhi, _mm_mul_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(qhi, zero)), step));
      maxs[2 * h + 1] = _mm_sub_ps(vhi, _mm_mul_ps(_mm_cvtepi32_ps(_mm_unpackhi_epi16(qhi, zero)), step));
    }
    for (int r = 0; r < 4; ++r) _mm_store_ps(cmin + 4 * r, mins[r]), _mm_store_ps(cmax + 4 * r, maxs[r]);
    return cellTest(mins, maxs, xs, ys, s, te);
  }
};

#include "core/wide_walk.inc"

}  // namespace
}  // namespace hfe::detail::sse2

namespace hfe::detail {
void setWideWalkCallbacksSse2(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats) {
  sse2::setCallbacks(geometry, quantized, tiled, collectStats);
}
}  // namespace hfe::detail
