// What the wide walk feeds its SIMD node test, computed with SSE2 (every x86-64 has it) and shared by
// every ISA's walk: the t-span of each of a node's four columns (or rows) of children, and the height
// ranges of a leaf's 4x4 cells from its 5x5 samples.
#pragma once

#include "core/base.h"
#include "core/dda.h"
#include "core/hierarchy.h"
#include "core/sample_tiles.h"
#include "core/tolerances.h"

#include <emmintrin.h>

#include <cstdint>
#include <cstring>

namespace hfe::detail {

// Per ray, per axis: what the spans need beyond the node.
struct WideAxis {
  float o, invD;
  bool moving;      // d != 0
  float tPad;       // a crossing's rounding, widened as kCornerTie (tolerances.h) widens corner ties
  float onLineTol;  // no motion: the ray lies on a line within this (kOnLine)
};

inline WideAxis wideAxis(const Axis& a, float o, float d, float tScale) {
  return {o, d != 0.0f ? 1.0f / d : 0.0f, d != 0.0f, kCornerTie * tScale, kOnLine * maxf(o < 0 ? -o : o, a.dx)};
}

// The t-spans [lo, hi] of the four columns of children of a node whose first cell line is `first` and
// whose children span 2^shift cells, widened by the crossing's rounding. Each crossing is (line - o) *
// (1/d) with the line x0 + k*dx computed as Axis::line computes it (and as the vertices are): the spans of
// neighbouring children share their crossing bit for bit, so no t between them is left out. A ray with no
// motion along the axis is in a column for all t if it lies within it, lines included, else for none.
struct Spans {
  __m128 lo, hi;
};
HFE_INLINE Spans axisSpans(const Axis& a, const WideAxis& w, uint32_t first, int shift) {
  const int32_t s = int32_t(1) << shift;
  const __m128i k0 = _mm_add_epi32(_mm_set1_epi32(int32_t(first)), _mm_setr_epi32(0, s, 2 * s, 3 * s));
  const __m128i k1 = _mm_add_epi32(k0, _mm_set1_epi32(s));
  const __m128 x0 = _mm_set1_ps(a.x0), dx = _mm_set1_ps(a.dx);
  const __m128 l0 = _mm_add_ps(x0, _mm_mul_ps(_mm_cvtepi32_ps(k0), dx));
  const __m128 l1 = _mm_add_ps(x0, _mm_mul_ps(_mm_cvtepi32_ps(k1), dx));
  const __m128 o = _mm_set1_ps(w.o);
  if (w.moving) {
    const __m128 invD = _mm_set1_ps(w.invD), pad = _mm_set1_ps(w.tPad);
    const __m128 t0 = _mm_mul_ps(_mm_sub_ps(l0, o), invD), t1 = _mm_mul_ps(_mm_sub_ps(l1, o), invD);
    return {_mm_sub_ps(_mm_min_ps(t0, t1), pad), _mm_add_ps(_mm_max_ps(t0, t1), pad)};
  }
  const __m128 tol = _mm_set1_ps(w.onLineTol);
  const __m128 inside = _mm_and_ps(_mm_cmple_ps(_mm_sub_ps(l0, tol), o), _mm_cmple_ps(o, _mm_add_ps(l1, tol)));
  const __m128 inf = _mm_set1_ps(kInf), ninf = _mm_set1_ps(-kInf);
  return {_mm_or_ps(_mm_and_ps(inside, ninf), _mm_andnot_ps(inside, inf)),
          _mm_or_ps(_mm_and_ps(inside, inf), _mm_andnot_ps(inside, ninf))};
}

// The part of the ray a node test asks about: t in [tStart, tEnd], and its heights z = oz + t*dz there,
// widened by zPad (RayHeights, core/traversal.h).
struct Segment {
  float tStart, tEnd, oz, dz, zPad;
};

// Sample (i, j), nx samples a row in the row-major layouts.
template <class Samples>
HFE_INLINE float sampleAt(const Samples& s, uint32_t nx, uint32_t i, uint32_t j) {
  if constexpr (kTiledSamples<Samples>)
    return s.at(i, j);
  else
    return s.at(size_t(j) * nx + i);
}

// Four consecutive 16-bit samples from p as floats, decoded as Heightfield decodes them: a product, then a
// sum.
HFE_INLINE __m128 decode4(float offset, float scale, const uint16_t* p) {
  int64_t bits;
  std::memcpy(&bits, p, sizeof bits);
  const __m128i q = _mm_unpacklo_epi16(_mm_cvtsi64_si128(bits), _mm_setzero_si128());
  return _mm_add_ps(_mm_set1_ps(offset), _mm_mul_ps(_mm_set1_ps(scale), _mm_cvtepi32_ps(q)));
}
// (a1, a2, a3, e): a row's four samples from its second, e the fifth.
HFE_INLINE __m128 shiftIn(__m128 a, float e) {
  const __m128 t = _mm_move_ss(a, _mm_set_ss(e));
  return _mm_shuffle_ps(t, t, _MM_SHUFFLE(0, 3, 2, 1));
}

// The five rows of a leaf's 5x5 samples from (i0, j0), all inside the grid: samples i0..i0+3 of row r in
// a[r], i0+1..i0+4 in b[r].
HFE_INLINE void leafRows(const FloatSamples& s, uint32_t nx, uint32_t i0, uint32_t j0, __m128 a[5], __m128 b[5]) {
  for (int r = 0; r < 5; ++r) {
    const float* p = s.p + size_t(j0 + r) * nx + i0;
    a[r] = _mm_loadu_ps(p), b[r] = _mm_loadu_ps(p + 1);
  }
}
HFE_INLINE void leafRows(const Uint16Samples& s, uint32_t nx, uint32_t i0, uint32_t j0, __m128 a[5], __m128 b[5]) {
  for (int r = 0; r < 5; ++r) {
    const uint16_t* p = s.p + size_t(j0 + r) * nx + i0;
    a[r] = decode4(s.offset, s.scale, p), b[r] = decode4(s.offset, s.scale, p + 1);
  }
}
// Tiled: rows 0-3 from the leaf's own tile and the first column of the tile to its right, row 4 from the
// first rows of the tiles below and below right.
HFE_INLINE void leafRows(const TiledFloatSamples& s, uint32_t, uint32_t i0, uint32_t j0, __m128 a[5], __m128 b[5]) {
  const float *own = s.tile(i0, j0), *right = s.tile(i0 + 4, j0);
  for (int r = 0; r < 4; ++r) a[r] = _mm_load_ps(own + 4 * r), b[r] = shiftIn(a[r], right[4 * r]);
  a[4] = _mm_load_ps(s.tile(i0, j0 + 4)), b[4] = shiftIn(a[4], *s.tile(i0 + 4, j0 + 4));
}
HFE_INLINE void leafRows(const TiledUint16Samples& s, uint32_t, uint32_t i0, uint32_t j0, __m128 a[5], __m128 b[5]) {
  const uint16_t *own = s.tile(i0, j0), *right = s.tile(i0 + 4, j0);
  for (int r = 0; r < 4; ++r)
    a[r] = decode4(s.offset, s.scale, own + 4 * r), b[r] = shiftIn(a[r], s.decode(right[4 * r]));
  a[4] = decode4(s.offset, s.scale, s.tile(i0, j0 + 4)), b[4] = shiftIn(a[4], s.decode(*s.tile(i0 + 4, j0 + 4)));
}

// Reads ahead the samples of the leaf from (i0, j0): its five rows, or its (up to) four tiles.
template <class Samples>
HFE_INLINE void prefetchLeaf(const Samples& s, const TraversalGrid& g, uint32_t i0, uint32_t j0) {
  if constexpr (kTiledSamples<Samples>) {
    const bool right = i0 + 4 <= g.x.count, below = j0 + 4 <= g.y.count;
    s.prefetch(i0, j0);
    if (right) s.prefetch(i0 + 4, j0);
    if (below) s.prefetch(i0, j0 + 4);
    if (right && below) s.prefetch(i0 + 4, j0 + 4);
  } else {
    const size_t nx = g.x.count + 1, k = size_t(j0) * nx + i0;
    for (uint32_t row = 0; row < 5 && j0 + row <= g.y.count; ++row) s.prefetch(k + row * nx);
  }
}

// The [min, max] of the 4x4 cells from cell (i0, j0), row r of cells in mins[r] and maxs[r], from the
// 5x5 samples of their corners. Cells past the grid's edge (a leaf at the far edge)
// repeat the edge's samples: the walk masks them out.
// A leaf's 5x5 samples as leafCellRanges read them, kept for its cells' corners: cell (c, r)'s are
// a[r][c], b[r][c], a[r + 1][c] and b[r + 1][c]. The tiled walk reads them there rather than work out
// four places in the tiles again.
struct LeafSamples {
  alignas(16) float a[5][4];
  alignas(16) float b[5][4];
};

template <class Samples>
HFE_INLINE void leafCellRanges(const Samples& s, const TraversalGrid& g, uint32_t i0, uint32_t j0, __m128 mins[4],
                               __m128 maxs[4], LeafSamples* keep = nullptr) {
  const uint32_t nx = g.x.count + 1;
  __m128 a[5], b[5];
  if (i0 + 4 <= g.x.count && j0 + 4 <= g.y.count) {
    leafRows(s, nx, i0, j0, a, b);
  } else {
    for (int r = 0; r < 5; ++r) {
      float row[5];
      const uint32_t j = j0 + r <= g.y.count ? j0 + r : g.y.count;
      for (uint32_t c = 0; c < 5; ++c) row[c] = sampleAt(s, nx, i0 + c <= g.x.count ? i0 + c : g.x.count, j);
      a[r] = _mm_loadu_ps(row), b[r] = _mm_loadu_ps(row + 1);
    }
  }
  __m128 rowMin[5], rowMax[5];
  for (int r = 0; r < 5; ++r) {
    rowMin[r] = _mm_min_ps(a[r], b[r]), rowMax[r] = _mm_max_ps(a[r], b[r]);
    if (keep) _mm_store_ps(keep->a[r], a[r]), _mm_store_ps(keep->b[r], b[r]);
  }
  for (int r = 0; r < 4; ++r) {
    mins[r] = _mm_min_ps(rowMin[r], rowMin[r + 1]);
    maxs[r] = _mm_max_ps(rowMax[r], rowMax[r + 1]);
  }
}

// The children of a node that exist: the first `cols` columns of its first `rows` rows, as lane bits
// (lane 4r + c).
HFE_INLINE uint32_t existingChildren(uint32_t cols, uint32_t rows) {
  const uint32_t row = (1u << cols) - 1;
  return (row * 0x1111u) & ((1u << (4 * rows)) - 1);
}

// The order the walk takes a node's hit children in: the cells a line crosses in a grid form a staircase,
// each step one column or one row further in the direction of its motion, so visiting lanes in order of
// key (c', r') = (c or 3 - c, r or 3 - r) by the signs of dx, dy is front to back, with no sort. Lane
// 4r + c has key lane ^ flip; flipLanes(mask, flip) moves each lane's bit to its key's place.
HFE_INLINE unsigned laneFlip(float dx, float dy) { return (dx < 0.0f ? 3u : 0u) | (dy < 0.0f ? 12u : 0u); }
HFE_INLINE uint32_t flipLanes(uint32_t m, unsigned flip) {
  if (flip & 1u) m = ((m & 0x5555u) << 1) | ((m >> 1) & 0x5555u);
  if (flip & 2u) m = ((m & 0x3333u) << 2) | ((m >> 2) & 0x3333u);
  if (flip & 4u) m = ((m & 0x0F0Fu) << 4) | ((m >> 4) & 0x0F0Fu);
  if (flip & 8u) m = ((m & 0x00FFu) << 8) | ((m >> 8) & 0x00FFu);
  return m;
}

}  // namespace hfe::detail
