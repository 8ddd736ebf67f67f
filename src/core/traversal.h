// A ray against a whole heightfield: clip to its box, then one loop over a min-max hierarchy of blocks
// (a maximum mipmap: level l has blocks of 2^l x 2^l cells, each with its height range), descending into
// a block whose range the ray's heights overlap over the block's own t-interval, stepping to the next
// block where they do not, and climbing back up when a step leaves the parent block. At level 0 a cell's
// range comes from its four corners, which its triangle test needs anyway, and only then are its two
// triangles intersected. No Embree types here.
//
// Every t the loop compares is a crossing of a float grid line x0 + k*dx (dda.h), the same expression the
// vertices use, at every level: a block's lines are bit-identical to its cells' lines, so descending picks
// the child the walk at the finer level would be in, with no point computed and rounded.
#pragma once

#include "core/cell_triangles.h"
#include "core/dda.h"
#include "core/hierarchy.h"

#include <algorithm>
#include <cstdint>

namespace hfe::detail {

struct TraversalCounters {
  uint64_t rays = 0, cellsVisited = 0, cellsPassed = 0, triangleTests = 0;
  uint64_t blocksVisited[kMaxLevels] = {};  // [l]: blocks of level l whose range was tested (l >= 1)
};
// What a walk without statistics counts: nothing, and nothing to clear per call.
struct NoCounters {};

// The walk's levers, a bit each in the walk's template argument: fixed per geometry, so the loop has no
// branch on them. Each is on in the shipped walk except where the grid turns prefetch off; off only to
// measure what it earns (core/walk_config.h).
enum Lever : unsigned {
  kCellBounds = 1u << 0,    // test a cell's corner range before its triangles
  kPrefetch = 1u << 1,      // on a descent, prefetch the children's ranges, or the rows of samples the ray crosses
  kLowStart = 1u << 2,      // a ray that starts at or below its finest block's maximum starts its walk there
  kTopLevelLoop = 1u << 3,  // steps at the top level by a loop of their own
  kRisingExit = 1u << 4,    // a rising ray that is above its finest block's maximum leaves the block
};
constexpr unsigned kAllLevers = kCellBounds | kPrefetch | kLowStart | kTopLevelLoop | kRisingExit;
constexpr bool has(unsigned levers, Lever lever) { return (levers & lever) != 0; }

// Where a candidate hit goes (Embree's epilog: the candidate, the filters, the commit), and whether the
// first accepted one ends the walk:
//   HitPolicy::kAnyHit: true for occlusion, where any accepted hit answers the query;
//   bool HitPolicy::accept(const TriangleHit&, unsigned primID): offers a candidate nearer than the walk's
//   current end; true if the filters accepted it and it was recorded.
// Without kAnyHit the walk goes on, below the accepted hit's t.

// Cell (i, j)'s corners from its four heights, at the grid lines every walk and the reference mesh use.
HFE_INLINE CellCorners cellCorners(const Axis& ax, const Axis& ay, uint32_t i, uint32_t j, float h00, float h10,
                                   float h01, float h11) {
  const float x0 = ax.line(i), x1 = ax.line(i + 1), y0 = ay.line(j), y1 = ay.line(j + 1);
  return {{x0, y0, h00}, {x1, y0, h10}, {x0, y1, h01}, {x1, y1, h11}};
}

// What a cell's triangles did: no hit accepted, one accepted (the walk's end lowered to it), or one
// accepted that ends the walk (any-hit).
enum class CellOutcome { kNone, kAccepted, kStop };

// A cell's two triangles (primIDs prim0 and prim0 + 1) against the ray over (tnear, tMax]: each hit goes
// to policy.accept, the nearer first; an accepted one lowers tMax, or ends the walk for any-hit.
template <class HitPolicy>
HFE_INLINE CellOutcome offerCellHits(const CellRay& r, const CellCorners& c, unsigned prim0, float tnear, float& tMax,
                                     HitPolicy& policy) {
  TriangleHit hits[2];
  const unsigned mask = intersectCell(r, c, tnear, tMax, hits);
  if (!mask) return CellOutcome::kNone;
  CellOutcome outcome = CellOutcome::kNone;
  auto offer = [&](const TriangleHit& hit, unsigned primID) HFE_LAMBDA_INLINE -> bool {
    if (!policy.accept(hit, primID)) return false;
    if constexpr (HitPolicy::kAnyHit) {
      outcome = CellOutcome::kStop;
      return true;
    }
    outcome = CellOutcome::kAccepted;
    tMax = hit.t;
    return false;
  };
  if (mask == 3u) {  // a ray through both triangles of one cell: the nearer one first
    const unsigned first = hits[1].t < hits[0].t ? 1u : 0u;
    if (!offer(hits[first], prim0 + first) && hits[1 - first].t <= tMax) offer(hits[1 - first], prim0 + 1 - first);
    return outcome;
  }
  const unsigned k = mask == 2u ? 1u : 0u;
  offer(hits[k], prim0 + k);
  return outcome;
}

// The segment [tnear, tfar] of the ray inside the heightfield's box, padded; false if none.
inline bool clipToBox(const TraversalGrid& g, const RayGeom& r, float tnear, float tfar, float& t0, float& t1) {
  float lo = tnear, hi = tfar;
  auto slab = [&](float o, float d, float a, float b) {
    if (d == 0.0f) return o >= a && o <= b;
    const float inv = 1.0f / d;
    float ta = (a - o) * inv, tb = (b - o) * inv;
    if (ta > tb) std::swap(ta, tb);
    // The pad from the finite bounds only: a tiny d overflows a bound to infinity, and -inf + inf would be
    // a NaN that wipes out the other slabs' range (a ray far outside the box then walked the grid and
    // hit it: found by fuzz_geometry).
    const auto finite = [](float t) { return std::fabs(t) < kInf ? std::fabs(t) : 0.0f; };
    const float pad = kRangePad * maxf(finite(ta), finite(tb));
    lo = maxf(lo, ta - pad);
    hi = minf(hi, tb + pad);
    return true;
  };
  const float zpad = kRangePad * maxf(std::fabs(g.zmin), std::fabs(g.zmax));
  if (!slab(r.org.x, r.dir.x, g.x.line(0), g.x.line(g.x.count))) return false;
  if (!slab(r.org.y, r.dir.y, g.y.line(0), g.y.line(g.y.count))) return false;
  if (!slab(r.org.z, r.dir.z, g.zmin - zpad, g.zmax + zpad)) return false;
  t0 = lo;
  t1 = hi;
  return lo <= hi;
}

// The ray's heights over [t0, t1], widened by one pad for the whole segment (z(t) rounds relative to
// |oz| + |t*dz|, largest at the segment's far end).
struct RayHeights {
  float oz, dz, pad;
  struct Span {
    float lo, hi;
  };
  HFE_INLINE Span over(float t0, float t1) const {
    const float za = oz + t0 * dz, zb = oz + t1 * dz;
    return {minf(za, zb) - pad, maxf(za, zb) + pad};
  }
};

// The walk's state that every visit needs, hoisted out of the loop.
struct Walker {
  const TraversalGrid& g;
  const RayGeom& r;
  AxisWalk wx, wy;
  RayHeights rz;
  float tnear;
  uint32_t nx;  // samples per row
  bool rising;  // dz > 0: with kRisingExit, the ray may leave a finest block by rising above it
};

// Why a walk ended: out of segment or grid, or stopped by an occlusion hit.
enum class WalkEnd { Done, Stopped };

// Descending one level along one axis: which of block `parent`'s two children (of level `level`, with
// `count` of them in all) the ray is in at t (it entered the parent at or before t), and that child's
// exit crossing, from the one crossing of the parent's middle line; the parent's exit crossing is its far
// child's. Where the middle crossing is within rounding of t (the ray enters through a corner on the
// middle line), the walk starts in the earlier child: the ray may touch it there, and a hit at that
// corner may be in that child's triangles only.
HFE_INLINE uint32_t childAt(const Axis& a, const AxisWalk& w, uint32_t parent, int shift, uint32_t count, float t,
                            float parentExit, float& childExit) {
  const uint32_t first = 2 * parent, second = first + 1;
  const bool hasSecond = second < count;  // the last block of a level may have one child
  const float tPast = t - kCornerTie * std::fabs(t);
  if (w.step > 0) {
    const float tMid = w.crossing(a, second, shift);
    const bool past = hasSecond && tMid < tPast;
    childExit = past ? parentExit : tMid;
    return past ? second : first;
  }
  if (w.step < 0) {
    const float tMid = w.crossing(a, second, shift);
    const bool before = hasSecond && !(tMid < tPast);
    childExit = before ? tMid : parentExit;
    return before ? second : first;
  }
  childExit = kInf;
  return hasSecond && a.line(second, shift) <= w.o ? second : first;
}

// Descending from a block of 2^bits x 2^bits cells to its cells: the cell the ray is in at t (by
// startCell, which starts early within rounding) and its exit crossing.
HFE_INLINE uint32_t cellAt(const Axis& a, const AxisWalk& w, float d, uint32_t parent, int bits, float t,
                           float& cellExit) {
  const uint32_t lo = parent << bits, hi = std::min(lo + (1u << bits) - 1, a.count - 1);
  const uint32_t k = startCell(a, w, w.o + t * d, t, lo, hi);
  cellExit = w.exitT(a, k);
  return k;
}

// Walks from block (i, j) of `level` at t, climbing no higher than `topLevel`, until tMax (which hits
// lower). visitCell(i, j, t0, t1, tMax) tests a cell, lowering tMax to an accepted hit, and returns true
// where that hit ends the walk (any-hit).
// The exit crossings of the block the walk is in are kept, and those of its ancestors saved on the way
// down: a descent takes one crossing per axis, a step or a climb one, and none is computed twice.
// prefetchRows(bi, bj, bits, i, j, t1), called with kPrefetch: the walk entered finest block (bi, bj) in
// cell (i, j) and leaves it at or before t1.
template <unsigned kLevers, bool kStats, class Counters, class VisitCell, class PrefetchRows>
WalkEnd walk(const Walker& w, int level, int topLevel, uint32_t i, uint32_t j, float t, float& tMax, Counters& counters,
             VisitCell& visitCell, PrefetchRows& prefetchRows) {
  const Axis &ax = w.g.x, &ay = w.g.y;
  const int* shift = w.g.shift;
  float tx = w.wx.exitT(ax, i, shift[level]), ty = w.wy.exitT(ay, j, shift[level]);
  float savedX[kMaxLevels], savedY[kMaxLevels];  // the ancestors' exit crossings, up to `known`
  int known = level;
  const int finestShift = topLevel > 0 ? shift[1] : 31;  // cells a side of a finest block, as a shift
  // The maximum of the finest block the walk is in, with kRisingExit: a rising ray above it at a cell's
  // entry stays above it for the rest of the block. Set on each descent into cells.
  float finestMax = kInf;
  for (;;) {
    float tOut = minf(tx, ty);
    float t1 = minf(tOut, tMax);
    if (level == 0) {
      // Most steps are between the cells of one finest block and need none of the block machinery: a
      // loop of their own, left for the general step below at a block's edge, the grid's or a corner.
      bool leftBlock = false;
      for (;;) {
        if (visitCell(i, j, t, minf(tOut, tMax), tMax)) return WalkEnd::Stopped;
        if (!(tOut < tMax)) return WalkEnd::Done;
        const bool stepX = tx <= ty;
        const uint32_t ni = i + (stepX ? uint32_t(w.wx.step) : 0u), nj = j + (stepX ? 0u : uint32_t(w.wy.step));
        if ((((ni ^ i) | (nj ^ j)) >> finestShift) != 0 || ni >= ax.count || nj >= ay.count ||
            std::fabs(tx - ty) <= kCornerTie * tOut)
          break;
        t = tOut, i = ni, j = nj;
        if (has(kLevers, kRisingExit) && w.rising && w.rz.oz + t * w.rz.dz - w.rz.pad > finestMax) {
          // Shadow rays leave the surface this way: without it they visit every cell to the block's edge
          // (kauai-srtm: 5 of 6.5 cells a ray). Back to the block, whose test now fails, and on.
          leftBlock = true;
          break;
        }
        if (stepX)
          tx = w.wx.exitT(ax, i);
        else
          ty = w.wy.exitT(ay, j);
        tOut = minf(tx, ty);
      }
      if (leftBlock) {
        level = 1, i >>= finestShift, j >>= finestShift, tx = savedX[1], ty = savedY[1];
        continue;
      }
    } else {
      // Whether the ray's heights over [t0, t1] overlap the range of block (bi, bj) of this level.
      auto overlaps = [&](uint32_t bi, uint32_t bj, float t0, float t1) {
        if constexpr (kStats) ++counters.blocksVisited[level];
        const float* range = w.g.ranges[level] + 2 * (size_t(bj) * w.g.blocksX[level] + bi);
        const RayHeights::Span z = w.rz.over(t0, t1);
        return !(z.lo > range[1] || z.hi < range[0]);
      };
      bool overlap = overlaps(i, j, t, t1);
      if (has(kLevers, kTopLevelLoop) && level == topLevel) {
        // The top level is a plain 2D DDA: a step there needs no climb and no saved crossing. Most rays
        // pass several top blocks before one overlaps (land64 camera rays 8.7). Left for the general step
        // below at the segment's end or a corner.
        const uint32_t bx = w.g.blocksX[level], by = w.g.blocksY[level];
        const int s = shift[level];
        while (!overlap && tOut < tMax && !(std::fabs(tx - ty) <= kCornerTie * tOut)) {
          t = tOut;
          if (tx <= ty) {
            i += uint32_t(w.wx.step);
            if (i >= bx) return WalkEnd::Done;  // unsigned: also below 0
            tx = w.wx.exitT(ax, i, s);
          } else {
            j += uint32_t(w.wy.step);
            if (j >= by) return WalkEnd::Done;
            ty = w.wy.exitT(ay, j, s);
          }
          tOut = minf(tx, ty);
          t1 = minf(tOut, tMax);
          overlap = overlaps(i, j, t, t1);
        }
      }
      if (overlap) {  // into the child the ray is in at t
        savedX[level] = tx, savedY[level] = ty;
        --level;
        if (has(kLevers, kRisingExit) && level == 0 && w.rising)
          finestMax = w.g.ranges[1][2 * (size_t(j) * w.g.blocksX[1] + i) + 1];
        const int bits = shift[level + 1] - shift[level];
        if (bits == 1) {
          if constexpr (has(kLevers,
                            kPrefetch)) {  // both rows of the 2x2 children: the walk may step from one to the other
            const float* children = w.g.ranges[level] + 4 * (size_t(j) * w.g.blocksX[level] + i);
            __builtin_prefetch(children);
            __builtin_prefetch(children + 2 * size_t(w.g.blocksX[level]));
          }
          i = childAt(ax, w.wx, i, shift[level], w.g.blocksX[level], t, tx, tx);
          j = childAt(ay, w.wy, j, shift[level], w.g.blocksY[level], t, ty, ty);
        } else {  // only from the finest blocks to their cells
          const uint32_t bi = i, bj = j;
          i = cellAt(ax, w.wx, w.r.dir.x, bi, bits, t, tx);
          j = cellAt(ay, w.wy, w.r.dir.y, bj, bits, t, ty);
          if constexpr (has(kLevers, kPrefetch)) prefetchRows(bi, bj, bits, i, j, t1);
        }
        continue;
      }
    }
    if (!(tOut < tMax)) return WalkEnd::Done;
    const bool stepX = tx <= ty;
    // Where the ray passes within rounding of a block corner, the walk steps one way and skips the block
    // across the corner; the ray may still clip that block's corner cell. Test that cell too.
    if (std::fabs(tx - ty) <= kCornerTie * tOut) {
      // The cell of the skipped block at the corner: last (or first) cell of this block's column, first
      // (or last) cell of the next row of blocks; or the mirror image when stepping in y.
      const int s = shift[level];
      const uint32_t ci =
          stepX ? (w.wx.step > 0 ? ((i + 1) << s) - 1 : i << s) : (w.wx.step > 0 ? (i + 1) << s : (i << s) - 1);
      const uint32_t cj =
          stepX ? (w.wy.step > 0 ? (j + 1) << s : (j << s) - 1) : (w.wy.step > 0 ? ((j + 1) << s) - 1 : j << s);
      if (ci < ax.count && cj < ay.count) {  // unsigned: also catches -1
        if (visitCell(ci, cj, t, minf(maxf(tx, ty), tMax), tMax)) return WalkEnd::Stopped;
        if (!(tOut < tMax)) return WalkEnd::Done;
      }
    }
    // Step; where that crosses into the next parent block, continue from there, as high as the
    // crossing goes.
    t = tOut;
    const int from = level;
    // The step itself along one axis (k is i or j, wk its walk), then the climb while it crossed into the
    // next parent block; false where it left the grid.
    auto stepAndClimb = [&](uint32_t& k, const AxisWalk& wk, uint32_t count) {
      k += uint32_t(wk.step);
      if (k >= count) return false;  // unsigned: also below 0
      while (level < topLevel) {
        const int bits = shift[level + 1] - shift[level];
        const uint32_t mask = (1u << bits) - 1;
        if ((k & mask) != (wk.step > 0 ? 0u : mask)) break;
        i >>= bits, j >>= bits, ++level;
      }
      return true;
    };
    // After a climb the block is in the same row (column) as the ancestor the walk came down from; above
    // where the walk started there is none.
    if (stepX) {
      if (!stepAndClimb(i, w.wx, w.g.blocksX[level])) return WalkEnd::Done;
      tx = w.wx.exitT(ax, i, shift[level]);
      if (level != from) ty = level > known ? w.wy.exitT(ay, j, shift[level]) : savedY[level];
    } else {
      if (!stepAndClimb(j, w.wy, w.g.blocksY[level])) return WalkEnd::Done;
      ty = w.wy.exitT(ay, j, shift[level]);
      if (level != from) tx = level > known ? w.wx.exitT(ax, i, shift[level]) : savedX[level];
    }
    known = level > known ? level : known;
  }
}

// Traces one ray over samples (FloatSamples or Uint16Samples, nx*ny row-major) with the levers kLevers;
// counters is a TraversalCounters with kStats, else NoCounters. Each candidate hit nearer than the walk's
// current end goes to policy.accept (HitPolicy above), nearest first within a cell.
template <unsigned kLevers, bool kStats, class Samples, class Counters, class HitPolicy>
void traverse(const TraversalGrid& g, const Samples& samples, const RayGeom& r, float tnear, float tfar,
              Counters& counters, HitPolicy& policy) {
  float tEnter, tExit;
  if (!clipToBox(g, r, tnear, tfar, tEnter, tExit)) return;
  if constexpr (kStats) ++counters.rays;
  const Axis &ax = g.x, &ay = g.y;
  const Walker w{g,
                 r,
                 axisWalk(r.org.x, r.dir.x),
                 axisWalk(r.org.y, r.dir.y),
                 {r.org.z, r.dir.z,
                  kRangePad * (std::fabs(r.org.z) + std::fabs(r.dir.z) * maxf(std::fabs(tEnter), std::fabs(tExit)))},
                 tnear,
                 ax.count + 1,
                 r.dir.z > 0.0f};

  const CellRay cellTestRay = cellRay(r);  // the cell test's frame, made once per ray
  auto visitCell = [&](uint32_t i, uint32_t j, float t0, float t1, float& tMax) -> bool {
    if constexpr (kStats) ++counters.cellsVisited;
    const size_t k00 = size_t(j) * w.nx + i;
    const float h00 = samples.at(k00), h10 = samples.at(k00 + 1), h01 = samples.at(k00 + w.nx),
                h11 = samples.at(k00 + w.nx + 1);
    if constexpr (has(kLevers, kCellBounds)) {
      const float lo = minf(minf(h00, h10), minf(h01, h11)), hi = maxf(maxf(h00, h10), maxf(h01, h11));
      const RayHeights::Span z = w.rz.over(t0, t1);
      if (z.lo > hi || z.hi < lo) return false;
    }
    if constexpr (kStats) ++counters.cellsPassed, counters.triangleTests += 2;
    return offerCellHits(cellTestRay, cellCorners(ax, ay, i, j, h00, h10, h01, h11), 2u * (j * ax.count + i), tnear,
                         tMax, policy) == CellOutcome::kStop;
  };

  // The rows of samples of the cells from (i, j) to where the ray is at t1, clamped to finest block (bi,
  // bj), at both ends of that span of columns: on a large grid each row is a cache miss, and the walk
  // would take them one after the other. Always inline: GCC finds a call that only prefetches free of
  // side effects and drops it.
  auto prefetchRows = [&](uint32_t bi, uint32_t bj, int bits, uint32_t i, uint32_t j, float t1)
      __attribute__((always_inline)) {
    auto cellAtEnd = [&](const Axis& a, float p, uint32_t b) {  // a guess suffices for a prefetch
      const uint32_t lo = b << bits;
      return cellGuess(a, p, lo, std::min(lo + (1u << bits) - 1, a.count - 1));
    };
    const uint32_t ie = cellAtEnd(ax, r.org.x + t1 * r.dir.x, bi), je = cellAtEnd(ay, r.org.y + t1 * r.dir.y, bj);
    const uint32_t i0 = std::min(i, ie), i1 = std::max(i, ie) + 1, j1 = std::max(j, je) + 1;
    for (uint32_t row = std::min(j, je); row <= j1; ++row) {
      samples.prefetch(size_t(row) * w.nx + i0);
      samples.prefetch(size_t(row) * w.nx + i1);
    }
  };

  const float px = r.org.x + tEnter * r.dir.x, py = r.org.y + tEnter * r.dir.y;
  const uint32_t i = startCell(ax, w.wx, px, tEnter, 0, ax.count - 1);
  const uint32_t j = startCell(ay, w.wy, py, tEnter, 0, ay.count - 1);
  float tMax = minf(tfar, tExit);
  // From the top block that holds the start cell, or, for a ray that starts at or below the highest
  // sample of its finest block (a shadow ray, or any ray leaving the surface), from that block: every
  // level above would pass its test there and descend. (Starting at the smallest block that holds the
  // whole segment measured no faster on any set, shadow rays included: docs/PERFORMANCE.md.)
  int level = g.top;
  if (has(kLevers, kLowStart) && level > 1) {
    const float* finest = g.ranges[1] + 2 * (size_t(j >> g.shift[1]) * g.blocksX[1] + (i >> g.shift[1]));
    if (r.org.z + tEnter * r.dir.z <= finest[1] + w.rz.pad) level = 1;
  }
  if (walk<kLevers, kStats>(w, level, g.top, i >> g.shift[level], j >> g.shift[level], tEnter, tMax, counters,
                            visitCell, prefetchRows) == WalkEnd::Stopped)
    return;

  // A ray with no x (or y) motion that lies on an interior grid line touches the cells on both sides of
  // it, and rounding decides which one's triangles report the hit: walk the other column (row) as well,
  // over cells only (climbing would pick the ray's own column again).
  auto neighbour = [](const Axis& a, const AxisWalk& aw, uint32_t c, float p) -> uint32_t {
    if (aw.step != 0) return c;
    const float tol = kOnLine * maxf(std::fabs(p), a.dx);
    if (c > 0 && std::fabs(p - a.line(c)) <= tol) return c - 1;
    if (c + 1 < a.count && std::fabs(p - a.line(c + 1)) <= tol) return c + 1;
    return c;
  };
  const uint32_t i2 = neighbour(ax, w.wx, i, px), j2 = neighbour(ay, w.wy, j, py);
  auto walkCells = [&](uint32_t ci, uint32_t cj) {
    return walk<kLevers, kStats>(w, 0, 0, ci, cj, tEnter, tMax, counters, visitCell, prefetchRows) == WalkEnd::Stopped;
  };
  if (i2 != i && walkCells(i2, j)) return;
  if (j2 != j && walkCells(i, j2)) return;
  if (i2 != i && j2 != j) walkCells(i2, j2);
}

}  // namespace hfe::detail
