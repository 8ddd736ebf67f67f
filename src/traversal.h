// A ray against a whole heightfield: clip to its box, walk the cells, test each cell's height range with
// the walk's own entry and exit t, and only then the cell's two triangles. No Embree types here.
#pragma once

#include "cell_triangles.h"
#include "dda.h"

#include <algorithm>
#include <cstdint>

namespace hfe::detail {

// What the traversal reads: the heights, per-cell [min, max] and the grid axes.
struct TraversalGrid {
  Axis ax, ay;
  const float* heights;     // nx*ny, row-major
  const float* cellRanges;  // 2 per cell: min, max, row-major over (nx-1)*(ny-1) cells
  float zmin, zmax;
};

struct TraversalCounters {
  uint64_t rays = 0, cellsVisited = 0, cellsPassed = 0, triangleTests = 0;
};

// Relative padding for the height-range and box tests: they only cull, so being generous costs a few
// triangle tests, while being tight could lose a hit that rounding puts just outside a cell's range.
constexpr float kRangePad = 1024.0f * std::numeric_limits<float>::epsilon();

inline CellCorners cellCorners(const TraversalGrid& g, uint32_t i, uint32_t j) {
  const uint32_t nx = g.ax.n;
  const float* h = g.heights + size_t(j) * nx + i;
  const float x0 = g.ax.line(i), x1 = g.ax.line(i + 1), y0 = g.ay.line(j), y1 = g.ay.line(j + 1);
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
    const float pad = kRangePad * std::fmax(std::fabs(ta), std::fabs(tb));
    lo = std::fmax(lo, ta - pad);
    hi = std::fmin(hi, tb + pad);
    return true;
  };
  const float zpad = kRangePad * std::fmax(std::fabs(g.zmin), std::fabs(g.zmax));
  if (!slab(r.org.x, r.dir.x, g.ax.x0, g.ax.line(g.ax.n - 1))) return false;
  if (!slab(r.org.y, r.dir.y, g.ay.x0, g.ay.line(g.ay.n - 1))) return false;
  if (!slab(r.org.z, r.dir.z, g.zmin - zpad, g.zmax + zpad)) return false;
  t0 = lo;
  t1 = hi;
  return lo <= hi;
}

// Traces one ray. onHit(hit, primID, tMax) is called for each candidate hit closer than the current tMax,
// nearest first within a cell, and returns the new tMax: the hit's t if accepted, -inf to end the walk
// (occlusion), or tMax unchanged if a filter rejected it. Returns the final tMax.
template <bool kCellBounds, class OnHit>
float traverse(const TraversalGrid& g, const RayGeom& r, float tnear, float tfar, TraversalCounters& counters,
               OnHit&& onHit) {
  float tEnter, tExit;
  if (!clipToBox(g, r, tnear, tfar, tEnter, tExit)) return tfar;
  ++counters.rays;
  const AxisWalk wx = axisWalk(r.org.x, r.dir.x), wy = axisWalk(r.org.y, r.dir.y);
  // The height range of the ray over a cell, padded relative to the magnitudes the z(t) rounding scales with.
  const float padBase = kRangePad * std::fabs(r.org.z), padSlope = kRangePad * std::fabs(r.dir.z);

  float tMax = tfar;
  auto visit = [&](uint32_t i, uint32_t j, float t0, float t1, float tCur) -> float {
    ++counters.cellsVisited;
    if (kCellBounds) {
      const float za = r.org.z + t0 * r.dir.z, zb = r.org.z + t1 * r.dir.z;
      const float pad = padBase + padSlope * std::fmax(std::fabs(t0), std::fabs(t1));
      const float* range = g.cellRanges + 2 * (size_t(j) * (g.ax.n - 1) + i);
      if (std::fmin(za, zb) - pad > range[1] || std::fmax(za, zb) + pad < range[0]) return tCur;
    }
    ++counters.cellsPassed;
    const CellCorners c = cellCorners(g, i, j);
    TriangleHit h0, h1;
    counters.triangleTests += 2;
    const bool hit0 = intersectCellTriangle(r, c, 0, tnear, tCur, h0);
    const bool hit1 = intersectCellTriangle(r, c, 1, tnear, tCur, h1);
    if (!hit0 && !hit1) return tCur;
    const unsigned prim0 = 2u * (j * (g.ax.n - 1) + i);
    if (hit0 && hit1) {  // a ray through both triangles of one cell: the nearer one first
      const bool firstIs1 = h1.t < h0.t;
      tCur = onHit(firstIs1 ? h1 : h0, prim0 + (firstIs1 ? 1u : 0u), tCur);
      const TriangleHit& second = firstIs1 ? h0 : h1;
      if (second.t <= tCur) tCur = onHit(second, prim0 + (firstIs1 ? 0u : 1u), tCur);
      return tCur;
    }
    return hit0 ? onHit(h0, prim0, tCur) : onHit(h1, prim0 + 1u, tCur);
  };

  // A ray with no x (or y) motion that lies on an interior grid line touches the cells on both sides of
  // it, and rounding decides which one's triangles report the hit: walk both columns (rows).
  const float px = r.org.x + tEnter * r.dir.x, py = r.org.y + tEnter * r.dir.y;
  const uint32_t i = cellIndex(g.ax, px), j = cellIndex(g.ay, py);
  auto neighbour = [](const Axis& a, const AxisWalk& w, uint32_t c, float p) -> uint32_t {
    if (w.step != 0) return c;
    const float tol = 4.0f * std::numeric_limits<float>::epsilon() * std::fmax(std::fabs(p), a.dx);
    if (c > 0 && std::fabs(p - a.line(c)) <= tol) return c - 1;
    if (c + 2 < a.n && std::fabs(p - a.line(c + 1)) <= tol) return c + 1;
    return c;
  };
  const uint32_t i2 = neighbour(g.ax, wx, i, px), j2 = neighbour(g.ay, wy, j, py);

  tMax = walkCells(g.ax, g.ay, wx, wy, i, j, tEnter, std::fmin(tMax, tExit), visit);
  if (i2 != i && tMax >= tEnter) tMax = walkCells(g.ax, g.ay, wx, wy, i2, j, tEnter, std::fmin(tMax, tExit), visit);
  if (j2 != j && tMax >= tEnter) tMax = walkCells(g.ax, g.ay, wx, wy, i, j2, tEnter, std::fmin(tMax, tExit), visit);
  if (i2 != i && j2 != j && tMax >= tEnter)
    tMax = walkCells(g.ax, g.ay, wx, wy, i2, j2, tEnter, std::fmin(tMax, tExit), visit);
  return tMax;
}

}  // namespace hfe::detail
