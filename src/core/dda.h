// The pieces of the 2D walk over a heightfield's cells and blocks along a ray (Amanatides & Woo), with
// no Embree types: grid axes at each level, the ray along one axis, and where a walk starts.
//
// Float reasoning. The walk never accumulates t: each next-crossing t is computed afresh from the very
// float grid-line coordinate x0 + i*dx that the triangle vertices use, so the walk and the triangle edges
// agree on where each line is, and a long walk does not drift. A coarser level of blocks of cells uses
// the same expression at every block's first cell line, so its crossings are bit-identical to the cells'.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/base.h"
#include "core/tolerances.h"

namespace hfe::detail {

// One axis of the grid: `count` cells, grid line k at x0 + k*dx. A block of level l spans 2^l cells, so
// its lines are cell lines k << l, computed by the same expression: bit-identical at every level. The
// last block of a level may reach past the grid's edge; its lines there are virtual: the walk never goes
// past the box's exit t, and a block's children are only the real ones.
struct Axis {
  float x0, dx;
  uint32_t count;  // cells along this axis
  float invDx;     // 1 / dx, for the first guess of cellIndex
  // Line k of blocks of 2^shift cells. Signed conversion: one instruction, where unsigned-to-float takes
  // several. k << shift < 2^25.
  HFE_INLINE float line(uint32_t k, int shift = 0) const { return x0 + float(int32_t(k << shift)) * dx; }
};

inline Axis cellAxis(float x0, float dx, uint32_t samples) { return {x0, dx, samples - 1, 1.0f / dx}; }
// Blocks of 2^shift cells along an axis.
inline uint32_t blockCount(const Axis& a, int shift) { return ((a.count - 1) >> shift) + 1; }

// The index along one axis of the cell that contains coordinate p, clamped to [lo, hi], consistent with
// line(): line(k) <= p < line(k+1) unless clamped.
// Its first guess, from 1/dx: off by one near a line, far from the origin by more.
HFE_INLINE uint32_t cellGuess(const Axis& a, float p, uint32_t lo, uint32_t hi) {
  const float g = (p - a.x0) * a.invDx;
  return !(g > float(lo)) ? lo : g >= float(hi) ? hi : uint32_t(g);
}
HFE_INLINE uint32_t cellIndex(const Axis& a, float p, uint32_t lo, uint32_t hi) {
  uint32_t k = cellGuess(a, p, lo, hi);
  while (k < hi && a.line(k + 1) <= p) ++k;
  while (k > lo && a.line(k) > p) --k;
  return k;
}

// The ray along one axis: o + t*d, with d == 0 (either sign) meaning it never crosses a line.
struct AxisWalk {
  int step;  // +1, -1 or 0
  float o, invD;
  // The t at which the ray crosses line k of blocks of 2^shift cells.
  HFE_INLINE float crossing(const Axis& a, uint32_t k, int shift = 0) const { return (a.line(k, shift) - o) * invD; }
  // The t at which the ray leaves block k of 2^shift cells (cell k for shift 0).
  HFE_INLINE float exitT(const Axis& a, uint32_t k, int shift = 0) const {
    if (step == 0) return kInf;
    return crossing(a, step > 0 ? k + 1 : k, shift);
  }
};

inline AxisWalk axisWalk(float o, float d) {
  if (d > 0.0f) return {1, o, 1.0f / d};
  if (d < 0.0f) return {-1, o, 1.0f / d};
  return {0, o, 0.0f};
}

// The cell the walk starts in at t, from the point p = o + t*d: cellIndex(p), then moved back along the
// ray while the walk's own crossing arithmetic says the ray reaches that cell after t, or within
// rounding of it. Far from the origin p rounds by up to half an ulp of the coordinates (1/32 of a unit
// cell at 1e6), which can put it one cell ahead; starting a cell early only costs a visit, starting late
// would skip a cell.
HFE_INLINE uint32_t startCell(const Axis& a, const AxisWalk& w, float p, float t, uint32_t lo, uint32_t hi) {
  uint32_t k = cellIndex(a, p, lo, hi);
  const float tLate = t - kCornerTie * std::fabs(t);
  if (w.step > 0)
    while (k > lo && w.crossing(a, k) > tLate) --k;
  else if (w.step < 0)
    while (k < hi && w.crossing(a, k + 1) > tLate) ++k;
  return k;
}

}  // namespace hfe::detail
