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
#include <limits>

// The walk's small helpers must inline into its loop; GCC's heuristics leave some of them out of line.
#define HFE_INLINE inline __attribute__((always_inline))

namespace hfe::detail {

constexpr float kInf = std::numeric_limits<float>::infinity();

// min and max as single instructions: std::fmin/fmax are library calls with NaN rules we do not need
// (a NaN in a ray fails the box clip or every triangle test, so the walk still ends).
HFE_INLINE float minf(float a, float b) { return a < b ? a : b; }
HFE_INLINE float maxf(float a, float b) { return a > b ? a : b; }

// One axis of the grid at some level: `count` cells (or blocks of `stride` grid cells), line k at
// x0 + (k*stride)*dx. The last block may reach past the grid's edge; its lines there are virtual: the walk
// never goes past the box's exit t, and a block's children are only the real ones.
struct Axis {
  float x0, dx;
  uint32_t count;   // cells (or blocks) along this axis
  uint32_t stride;  // grid cells per cell of this level
  float invWidth;   // 1 / (stride*dx), for the first guess of cellIndex
  // Signed conversion: one instruction, where unsigned-to-float takes several. k*stride < 2^25.
  HFE_INLINE float line(uint32_t k) const { return x0 + float(int32_t(k * stride)) * dx; }
};

inline Axis cellAxis(float x0, float dx, uint32_t samples) { return {x0, dx, samples - 1, 1, 1.0f / dx}; }
inline Axis blockAxis(const Axis& cells, uint32_t block) {
  return {cells.x0, cells.dx, (cells.count + block - 1) / block, block, 1.0f / (float(block) * cells.dx)};
}

// The index along one axis of the cell that contains coordinate p, clamped to [lo, hi], consistent with
// line(): line(k) <= p < line(k+1) unless clamped.
HFE_INLINE uint32_t cellIndex(const Axis& a, float p, uint32_t lo, uint32_t hi) {
  const float g = (p - a.x0) * a.invWidth;
  uint32_t k = !(g > float(lo)) ? lo : g >= float(hi) ? hi : uint32_t(g);
  while (k < hi && a.line(k + 1) <= p) ++k;
  while (k > lo && a.line(k) > p) --k;
  return k;
}

// The ray along one axis: o + t*d, with d == 0 (either sign) meaning it never crosses a line.
struct AxisWalk {
  int step;  // +1, -1 or 0
  float o, invD;
  HFE_INLINE float nextT(const Axis& a, uint32_t k) const {
    if (step == 0) return kInf;
    return (a.line(step > 0 ? k + 1 : k) - o) * invD;
  }
};

inline AxisWalk axisWalk(float o, float d) {
  if (d > 0.0f) return {1, o, 1.0f / d};
  if (d < 0.0f) return {-1, o, 1.0f / d};
  return {0, o, 0.0f};
}

// The cell the walk starts in at t, from the point p = o + t*d: cellIndex(p), then moved back along the
// ray while the walk's own crossing arithmetic says the ray reaches that cell only after t. Far from the
// origin p rounds by up to half an ulp of the coordinates (1/32 of a unit cell at 1e6), which can put it
// one cell ahead; starting a cell early only costs a visit, starting late would skip a cell.
HFE_INLINE uint32_t startCell(const Axis& a, const AxisWalk& w, float p, float t, uint32_t lo, uint32_t hi) {
  uint32_t k = cellIndex(a, p, lo, hi);
  if (w.step > 0)
    while (k > lo && (a.line(k) - w.o) * w.invD > t) --k;
  else if (w.step < 0)
    while (k < hi && (a.line(k + 1) - w.o) * w.invD > t) ++k;
  return k;
}

// Relative width within which two crossings count as one (the ray passes through a grid vertex).
constexpr float kCornerTie = 64.0f * std::numeric_limits<float>::epsilon();

}  // namespace hfe::detail
