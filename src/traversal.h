// A ray against a whole heightfield: clip to its box, walk the cells, test each cell's height range with
// the walk's own entry and exit t, and only then the cell's two triangles. Optionally a coarser walk over
// blocks of cells first, with each block's height range, so that long and grazing rays skip whole blocks
// above (or below) the terrain. No Embree types here.
#pragma once

#include "cell_triangles.h"
#include "dda.h"

#include <algorithm>
#include <cstdint>

namespace hfe::detail {

// Children per block side from one level to the next: level 0 is the cells, level l has blocks of
// 8^l x 8^l cells. Up to kMaxLevels levels in all.
constexpr uint32_t kFanout = 8;
constexpr int kMaxLevels = 4;

// What the traversal reads: the heights, and per level the axes and the [min, max] of every cell or block.
struct TraversalGrid {
  Axis x[kMaxLevels], y[kMaxLevels];  // level 0: cells
  const float* ranges[kMaxLevels];    // 2 per cell or block, row-major: min, max
  const float* heights;               // nx*ny, row-major
  float zmin, zmax;
};

struct TraversalCounters {
  uint64_t rays = 0, cellsVisited = 0, cellsPassed = 0, triangleTests = 0;
  uint64_t blocksVisited[kMaxLevels] = {};  // [L]: blocks of level L tested (L >= 1)
};

// Relative padding for the height-range and box tests: they only cull, so being generous costs a few
// triangle tests, while being tight could lose a hit that rounding puts just outside a cell's range.
constexpr float kRangePad = 1024.0f * std::numeric_limits<float>::epsilon();

HFE_INLINE CellCorners cellCorners(const TraversalGrid& g, uint32_t i, uint32_t j) {
  const uint32_t nx = g.x[0].count + 1;
  const float* h = g.heights + size_t(j) * nx + i;
  const float x0 = g.x[0].line(i), x1 = g.x[0].line(i + 1), y0 = g.y[0].line(j), y1 = g.y[0].line(j + 1);
  return {{x0, y0, h[0]}, {x1, y0, h[1]}, {x0, y1, h[nx]}, {x1, y1, h[nx + 1]}};
}

// The segment [tnear, tfar] of the ray inside the heightfield's box, padded; false if none.
inline bool clipToBox(const TraversalGrid& g, const RayGeom& r, float tnear, float tfar, float& t0, float& t1) {
  float lo = tnear, hi = tfar;
  auto slab = [&](float o, float d, float a, float b) {
    if (d == 0.0f) return o >= a && o <= b;
    const float inv = 1.0f / d;
    float ta = (a - o) * inv, tb = (b - o) * inv;
    if (ta > tb) std::swap(ta, tb);
    const float pad = kRangePad * maxf(std::fabs(ta), std::fabs(tb));
    lo = maxf(lo, ta - pad);
    hi = minf(hi, tb + pad);
    return true;
  };
  const float zpad = kRangePad * maxf(std::fabs(g.zmin), std::fabs(g.zmax));
  if (!slab(r.org.x, r.dir.x, g.x[0].line(0), g.x[0].line(g.x[0].count))) return false;
  if (!slab(r.org.y, r.dir.y, g.y[0].line(0), g.y[0].line(g.y[0].count))) return false;
  if (!slab(r.org.z, r.dir.z, g.zmin - zpad, g.zmax + zpad)) return false;
  t0 = lo;
  t1 = hi;
  return lo <= hi;
}

// Whether the ray's z over [t0, t1], widened by pad, overlaps range = {min, max}.
struct RayHeights {
  float oz, dz, pad;
  HFE_INLINE bool overlaps(const float* range, float t0, float t1) const {
    const float za = oz + t0 * dz, zb = oz + t1 * dz;
    return !(minf(za, zb) - pad > range[1] || maxf(za, zb) + pad < range[0]);
  }
};

// The walk at level L over `rect` from (i, j): a block whose height range the ray's overlaps is entered,
// walking its children at level L-1 from where the ray enters it; level 0 visits cells.
template <int L, bool kStats, class VisitCell>
float walkLevel(const TraversalGrid& g, const RayGeom& r, const AxisWalk& wx, const AxisWalk& wy,
                const RayHeights& rz, const CellRect& rect, uint32_t i, uint32_t j, float t0, float tMax,
                TraversalCounters& counters, VisitCell& visitCell) {
  if constexpr (L == 0) {
    return walkCells(g.x[0], g.y[0], wx, wy, rect, i, j, t0, tMax, visitCell);
  } else {
    auto visitBlock = [&](uint32_t bi, uint32_t bj, float b0, float b1, float tCur) -> float {
      if constexpr (kStats) ++counters.blocksVisited[L];
      if (!rz.overlaps(g.ranges[L] + 2 * (size_t(bj) * g.x[L].count + bi), b0, b1)) return tCur;
      const Axis &cx = g.x[L - 1], &cy = g.y[L - 1];
      const CellRect child{bi * kFanout, std::min(bi * kFanout + kFanout, cx.count) - 1, bj * kFanout,
                           std::min(bj * kFanout + kFanout, cy.count) - 1};
      const uint32_t ci = startCell(cx, wx, r.org.x + b0 * r.dir.x, b0, child.i0, child.i1);
      const uint32_t cj = startCell(cy, wy, r.org.y + b0 * r.dir.y, b0, child.j0, child.j1);
      return walkLevel<L - 1, kStats>(g, r, wx, wy, rz, child, ci, cj, b0, tCur, counters, visitCell);
    };
    return walkCells(g.x[L], g.y[L], wx, wy, rect, i, j, t0, tMax, visitBlock);
  }
}

// Traces one ray through kLevels levels. onHit(hit, primID, tMax) is called for each candidate hit closer
// than the current tMax, nearest first within a cell, and returns the new tMax: the hit's t if accepted,
// -inf to end the walk (occlusion), or tMax unchanged if a filter rejected it.
template <bool kCellBounds, int kLevels, bool kStats, class OnHit>
void traverse(const TraversalGrid& g, const RayGeom& r, float tnear, float tfar, TraversalCounters& counters,
              OnHit&& onHit) {
  float tEnter, tExit;
  if (!clipToBox(g, r, tnear, tfar, tEnter, tExit)) return;
  if constexpr (kStats) ++counters.rays;
  const AxisWalk wx = axisWalk(r.org.x, r.dir.x), wy = axisWalk(r.org.y, r.dir.y);
  // One padding for the whole segment: z(t) rounds relative to |oz| + |t*dz|, largest at its far end.
  const RayHeights rz{r.org.z, r.dir.z,
                      kRangePad * (std::fabs(r.org.z) +
                                   std::fabs(r.dir.z) * maxf(std::fabs(tEnter), std::fabs(tExit)))};
  const Axis &ax = g.x[0], &ay = g.y[0];

  auto visitCell = [&](uint32_t i, uint32_t j, float t0, float t1, float tCur) -> float {
    if constexpr (kStats) ++counters.cellsVisited;
    if (kCellBounds && !rz.overlaps(g.ranges[0] + 2 * (size_t(j) * ax.count + i), t0, t1)) return tCur;
    if constexpr (kStats) ++counters.cellsPassed;
    const CellCorners c = cellCorners(g, i, j);
    TriangleHit h0, h1;
    if constexpr (kStats) counters.triangleTests += 2;
    const bool hit0 = intersectCellTriangle(r, c, 0, tnear, tCur, h0);
    const bool hit1 = intersectCellTriangle(r, c, 1, tnear, tCur, h1);
    if (!hit0 && !hit1) return tCur;
    const unsigned prim0 = 2u * (j * ax.count + i);
    if (hit0 && hit1) {  // a ray through both triangles of one cell: the nearer one first
      const bool firstIs1 = h1.t < h0.t;
      tCur = onHit(firstIs1 ? h1 : h0, prim0 + (firstIs1 ? 1u : 0u), tCur);
      const TriangleHit& second = firstIs1 ? h0 : h1;
      if (second.t <= tCur) tCur = onHit(second, prim0 + (firstIs1 ? 0u : 1u), tCur);
      return tCur;
    }
    return hit0 ? onHit(h0, prim0, tCur) : onHit(h1, prim0 + 1u, tCur);
  };

  const float px = r.org.x + tEnter * r.dir.x, py = r.org.y + tEnter * r.dir.y;
  const CellRect all{0, ax.count - 1, 0, ay.count - 1};
  const uint32_t i = startCell(ax, wx, px, tEnter, all.i0, all.i1), j = startCell(ay, wy, py, tEnter, all.j0, all.j1);
  constexpr int top = kLevels - 1;
  uint32_t topScale = 1;
  for (int l = 0; l < top; ++l) topScale *= kFanout;
  const CellRect topRect{0, g.x[top].count - 1, 0, g.y[top].count - 1};
  float tMax = walkLevel<top, kStats>(g, r, wx, wy, rz, topRect, i / topScale, j / topScale, tEnter,
                                      minf(tfar, tExit), counters, visitCell);

  // A ray with no x (or y) motion that lies on an interior grid line touches the cells on both sides of
  // it, and rounding decides which one's triangles report the hit: walk the other column (row) as well.
  auto neighbour = [](const Axis& a, const AxisWalk& w, uint32_t c, float p) -> uint32_t {
    if (w.step != 0) return c;
    const float tol = 4.0f * std::numeric_limits<float>::epsilon() * maxf(std::fabs(p), a.dx);
    if (c > 0 && std::fabs(p - a.line(c)) <= tol) return c - 1;
    if (c + 1 < a.count && std::fabs(p - a.line(c + 1)) <= tol) return c + 1;
    return c;
  };
  const uint32_t i2 = neighbour(ax, wx, i, px), j2 = neighbour(ay, wy, j, py);
  if (i2 != i && tMax >= tEnter) tMax = walkCells(ax, ay, wx, wy, all, i2, j, tEnter, tMax, visitCell);
  if (j2 != j && tMax >= tEnter) tMax = walkCells(ax, ay, wx, wy, all, i, j2, tEnter, tMax, visitCell);
  if (i2 != i && j2 != j && tMax >= tEnter) walkCells(ax, ay, wx, wy, all, i2, j2, tEnter, tMax, visitCell);
}

}  // namespace hfe::detail
