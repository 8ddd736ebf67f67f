// The wide walk, written once and compiled once per instruction set: each core/wide_walk_<isa>.cpp
// includes this file inside its own namespace, after defining `Lanes`, its SIMD test of a node's 16
// children:
//   uint32_t Lanes::nodeTest(const WideNode&, float lo, float hi, const Spans& xs, const Spans& ys,
//                            const Segment&, float te[16], float cmin[16], float cmax[16]);
//   uint32_t Lanes::cellTest(const __m128 mins[4], const __m128 maxs[4], const Spans& xs, const Spans& ys,
//                            const Segment&, float te[16]);
// bit 4r + c set where child (c, r)'s box meets the segment at heights within the child's range; te its
// entry t; for a node, the children's decoded ranges too.
//
// The walk: clip the ray to the box; start at the smallest node that holds the clipped segment (the XOR of
// its end cells' indices gives the level, Mitsuba 0.6's fast start); then a stack of nodes, nearest on top.
// A node's hit children are taken in the order the ray crosses them (by the direction's signs,
// flipLanes), the nearest at once and the others pushed farthest first. Children are disjoint
// in x and y, so the walk is front to back: it stops at the first accepted hit for occlusion, and otherwise
// skips every node that starts beyond the nearest hit so far. A leaf (level 1) tests its hit cells' two
// triangles each, nearest first, with the scalar walk's watertight cell test. A flat node or leaf (its
// samples all one height, WideTree::flat) is first met as a plane (flatVisit below).
// No Embree types here; no #pragma once: included once per ISA.

// The stack: at most 15 siblings left per level besides the one being walked, and the start node.
constexpr int kWideStack = 16 * kMaxWideLevels;

struct WideEntry {
  float t, lo, hi;  // entry t; the node's decoded range
  uint32_t i, j;
  int16_t level;
  bool flat;  // its samples are all one height (with level, in the 4 bytes level took alone)
};

// What meeting a flat block as a plane did: no hit in it (skip it), a hit tested, the walk stopped by an
// occlusion hit, or the plane met within rounding of a cell line (walk the block as usual).
enum class FlatOutcome { kSkip, kTested, kStop, kDescend };

// The cells [lo, hi] along an axis that the segment [t0, t1] can touch: its end points, widened by their
// rounding and by kOnLine of a cell for a ray on a line.
HFE_INLINE void segmentCells(const Axis& a, float o, float d, float t0, float t1, float tScale, uint32_t& lo,
                             uint32_t& hi) {
  const float pa = o + t0 * d, pb = o + t1 * d;
  const float tol = kRangePad * (std::fabs(o) + std::fabs(d) * tScale) + kOnLine * a.dx;
  lo = cellIndex(a, minf(pa, pb) - tol, 0, a.count - 1);
  hi = cellIndex(a, maxf(pa, pb) + tol, 0, a.count - 1);
}

template <bool kStats, class Samples, class Counters, class HitPolicy>
void traverseWide(const TraversalGrid& g, const WideTree& tree, const Samples& samples, const RayGeom& r, float tnear,
                  float tfar, bool prefetch, bool fastStart, Counters& counters, HitPolicy& policy) {
  float tEnter, tExit;
  if (!clipToBox(g, r, tnear, tfar, tEnter, tExit)) return;
  if constexpr (kStats) ++counters.rays;
  const Axis &ax = g.x, &ay = g.y;
  const float tScale = maxf(std::fabs(tEnter), std::fabs(tExit));
  const WideAxis wx = wideAxis(ax, r.org.x, r.dir.x, tScale), wy = wideAxis(ay, r.org.y, r.dir.y, tScale);
  Segment seg{tEnter, minf(tfar, tExit), r.org.z, r.dir.z,
              kRangePad * (std::fabs(r.org.z) + std::fabs(r.dir.z) * tScale)};
  const uint32_t nx = ax.count + 1;
  const CellRay cellTestRay = cellRay(r);  // one frame for every cell: what keeps vertices watertight

  // The start: the smallest node that holds every cell the segment can touch, and its range, decoded
  // from the root down as the walk would have.
  uint32_t ilo, ihi, jlo, jhi;
  segmentCells(ax, r.org.x, r.dir.x, tEnter, tExit, tScale, ilo, ihi);
  segmentCells(ay, r.org.y, r.dir.y, tEnter, tExit, tScale, jlo, jhi);
  const uint32_t differ = (ilo ^ ihi) | (jlo ^ jhi);
  int level = fastStart ? 1 : tree.levels;
  while (level < tree.levels && (differ >> (2 * level)) != 0) ++level;
  float lo = g.zmin, hi = g.zmax;
  for (int l = tree.levels; l > level; --l) {
    const WideNode& n = tree.node(l, ilo >> (2 * l), jlo >> (2 * l));
    decodeChild(n, ((ilo >> (2 * l - 2)) & 3u) | (((jlo >> (2 * l - 2)) & 3u) << 2), lo, hi);
  }
  // Whether the start node is flat: its parent's mask says, or for the root its range (the samples' own).
  bool flat = tree.flat[2] != nullptr && lo == hi;
  if (level < tree.levels) {
    const int p = level + 1;
    const unsigned s = ((ilo >> (2 * p - 2)) & 3u) | (((jlo >> (2 * p - 2)) & 3u) << 2);
    flat = (tree.flatChildren(p, ilo >> (2 * p), jlo >> (2 * p)) >> s) & 1u;
  }

  bool found = false;  // a hit accepted: seg.tEnd is its t
  WideEntry stack[kWideStack];
  int top = 0;
  alignas(64) float te[16], cmin[16], cmax[16];
  const unsigned flip = laneFlip(r.dir.x, r.dir.y);
  // The node to test next: a node's nearest hit child goes straight on, the others on the stack.
  WideEntry e{tEnter, lo, hi, ilo >> (2 * level), jlo >> (2 * level), int16_t(level), flat};

  // Cell (i, j)'s corners from the samples, and its two triangles tested as a leaf tests each hit cell.
  auto cornersOf = [&](uint32_t i, uint32_t j) HFE_LAMBDA_INLINE {
    return cellCorners(ax, ay, i, j, sampleAt(samples, nx, i, j), sampleAt(samples, nx, i + 1, j),
                       sampleAt(samples, nx, i, j + 1), sampleAt(samples, nx, i + 1, j + 1));
  };
  auto testCell = [&](uint32_t i, uint32_t j, const CellCorners& c) HFE_LAMBDA_INLINE {
    if constexpr (kStats) counters.triangleTests += 2;
    // After a hit, only a strictly nearer one replaces it: where a ray runs along a shared edge (a
    // grid line, a cliff) the cells on both sides hit at the same t, and the first in the walk's
    // order keeps it.
    float tLimit = found ? std::nextafter(seg.tEnd, -kInf) : seg.tEnd;
    const CellOutcome outcome = offerCellHits(cellTestRay, c, 2u * (j * ax.count + i), tnear, tLimit, policy);
    if (outcome == CellOutcome::kAccepted) seg.tEnd = tLimit, found = true;
    return outcome;
  };

  // A flat block, cells [i0, i0 + n) x [j0, j0 + n) clipped to the grid, every sample at height h: each of
  // its triangles lies in the plane z = h (their normals are exactly (0, 0, nz): their edges have z
  // exactly 0), which the ray meets at t = (h - oz) / dz only, or never (dz = 0: the cell test's
  // denominator is then 0 for every one of them). Where that point is inside one cell by more than the
  // rounding of the point and of the cell test's projected vertices (kCornerTie of every magnitude
  // involved), that cell's triangles are the only ones of the block the ray can hit: the descent would
  // test them and find nothing else in the block, so testing them alone gives its hit bit for bit, and
  // where the point is outside the block, or t outside (tnear, tEnd], the descent would find nothing.
  // Within that margin of a cell line two cells may report the hit, and the walk's order picks one:
  // descend as usual.
  auto flatVisit = [&](uint32_t i0, uint32_t j0, uint32_t n, float h) HFE_LAMBDA_INLINE -> FlatOutcome {
    if (r.dir.z == 0.0f) return FlatOutcome::kSkip;
    const float t = (h - r.org.z) / r.dir.z;
    if (!(t >= tnear - kCornerTie * (std::fabs(t) + std::fabs(tnear)) &&
          t <= seg.tEnd + kCornerTie * (std::fabs(t) + std::fabs(seg.tEnd))))
      return FlatOutcome::kSkip;
    const float px = r.org.x + t * r.dir.x, py = r.org.y + t * r.dir.y;
    const float tol = kCornerTie * (std::fabs(r.org.x) + std::fabs(r.org.y) + std::fabs(r.org.z) +
                                    std::fabs(t) * (std::fabs(r.dir.x) + std::fabs(r.dir.y) + std::fabs(r.dir.z)) +
                                    std::fabs(px) + std::fabs(py) + std::fabs(h) + ax.dx + ay.dx);
    const uint32_t i1 = std::min(i0 + n, ax.count) - 1, j1 = std::min(j0 + n, ay.count) - 1;
    if (px < ax.line(i0) - tol || px > ax.line(i1 + 1) + tol || py < ay.line(j0) - tol || py > ay.line(j1 + 1) + tol)
      return FlatOutcome::kSkip;
    const uint32_t i = cellIndex(ax, px, i0, i1), j = cellIndex(ay, py, j0, j1);
    if (!(ax.line(i) + tol < px && px < ax.line(i + 1) - tol && ay.line(j) + tol < py && py < ay.line(j + 1) - tol))
      return FlatOutcome::kDescend;
    if constexpr (kStats) ++counters.cellsVisited, ++counters.cellsPassed;
    return testCell(i, j, cornersOf(i, j)) == CellOutcome::kStop ? FlatOutcome::kStop : FlatOutcome::kTested;
  };
  auto popNext = [&]() HFE_LAMBDA_INLINE {
    do {
      if (top == 0) return false;
      e = stack[--top];
    } while (e.t > seg.tEnd);  // beyond the nearest hit so far
    return true;
  };
  for (;;) {
    if constexpr (kStats) ++counters.blocksVisited[e.level];
    const int childShift = 2 * (e.level - 1);
    const uint32_t i0 = e.i << (2 * e.level), j0 = e.j << (2 * e.level), span = 4u << childShift;
    if (e.flat) {
      // Its height: a sample of it, or its range once that is exact (below).
      const float h = e.lo == e.hi ? e.lo : sampleAt(samples, nx, i0, j0);
      const FlatOutcome outcome = flatVisit(i0, j0, span, h);
      if (outcome == FlatOutcome::kStop) return;
      if (outcome != FlatOutcome::kDescend) {
        if (!popNext()) return;
        continue;
      }
      // Every child is flat at h: decoded from [h, h], each child's range is [h, h], exact and so still
      // conservative, and their own visits need no sample.
      e.lo = e.hi = h;
    }
    const Spans xs = axisSpans(ax, wx, i0, childShift), ys = axisSpans(ay, wy, j0, childShift);
    const uint32_t exists = i0 + span <= ax.count && j0 + span <= ay.count
                                ? 0xFFFFu
                                : existingChildren(std::min(4u, ((ax.count - i0 - 1) >> childShift) + 1),
                                                   std::min(4u, ((ay.count - j0 - 1) >> childShift) + 1));
    if (e.level == 1) {
      __m128 mins[4], maxs[4];
      LeafSamples leaf;
      leafCellRanges(samples, g, i0, j0, mins, maxs, kTiledSamples<Samples> ? &leaf : nullptr);
      uint32_t keys = flipLanes(Lanes::cellTest(mins, maxs, xs, ys, seg, te) & exists, flip);
      if constexpr (kStats) {
        const unsigned n = unsigned(__builtin_popcount(keys));
        counters.cellsVisited += n, counters.cellsPassed += n;
      }
      for (; keys; keys &= keys - 1) {
        const unsigned lane = unsigned(__builtin_ctz(keys)) ^ flip;
        if (te[lane] > seg.tEnd) continue;
        const uint32_t i = i0 + (lane & 3u), j = j0 + (lane >> 2);
        CellCorners c;
        if constexpr (kTiledSamples<Samples>) {
          const unsigned col = lane & 3u, row = lane >> 2;
          c = cellCorners(ax, ay, i, j, leaf.a[row][col], leaf.b[row][col], leaf.a[row + 1][col], leaf.b[row + 1][col]);
        } else {
          c = cornersOf(i, j);
        }
        if (testCell(i, j, c) == CellOutcome::kStop) return;
      }
      if (!popNext()) return;
      continue;
    }
    const uint32_t hit =
        Lanes::nodeTest(tree.node(e.level, e.i, e.j), e.lo, e.hi, xs, ys, seg, te, cmin, cmax) & exists;
    uint32_t keys = flipLanes(hit, flip);
    if (keys == 0) {
      if (!popNext()) return;
      continue;
    }
    const uint32_t ci = 4 * e.i, cj = 4 * e.j;
    const int16_t childLevel = int16_t(e.level - 1);
    const uint32_t flatKids = tree.flatChildren(e.level, e.i, e.j);
    if constexpr (kTiledSamples<Samples>) {
      // A level-2 node's 16x16 cells are 16 consecutive tiles: read them ahead, nearest first, with the
      // node's own line, rather than after it, as the leaves' prefetches below would.
      if (prefetch && childLevel == 2)
        for (uint32_t k = keys; k; k &= k - 1) {
          const unsigned c = unsigned(__builtin_ctz(k)) ^ flip;
          samples.prefetchBlock(16 * (ci + (c & 3u)), 16 * (cj + (c >> 2)));
        }
    }
    const unsigned nearest = unsigned(__builtin_ctz(keys));
    for (keys &= ~(1u << nearest); keys; keys &= ~(1u << (31 - __builtin_clz(keys)))) {
      const unsigned c = unsigned(31 - __builtin_clz(keys)) ^ flip;
      stack[top++] = {te[c], cmin[c], cmax[c], ci + (c & 3u), cj + (c >> 2), childLevel, ((flatKids >> c) & 1u) != 0};
      if (prefetch) {  // it is walked later, after its nearer siblings: read it ahead
        const uint32_t i = ci + (c & 3u), j = cj + (c >> 2);
        if (childLevel >= 2) {
          __builtin_prefetch(&tree.node(childLevel, i, j));
        } else {
          prefetchLeaf(samples, g, 4 * i, 4 * j);
        }
      }
    }
    const unsigned c = nearest ^ flip;
    e = {te[c], cmin[c], cmax[c], ci + (c & 3u), cj + (c >> 2), childLevel, ((flatKids >> c) & 1u) != 0};
  }
}

// The wide walk as traceLanes (core/lane_tracing.h) walks a lane.
struct WideWalk {
  template <bool kStats, class Samples, class Counters, class HitPolicy>
  static void trace(const GeometryData& d, const Samples& samples, const RayGeom& r, float tnear, float tfar,
                    Counters& counters, HitPolicy& policy) {
    traverseWide<kStats>(d.grid(), d.wide, samples, r, tnear, tfar, d.widePrefetch, d.wideFastStart, counters, policy);
  }
};

template <bool kStats, class Samples>
void intersectN(const RTCIntersectFunctionNArguments* args) {
  traceLanes<WideWalk, kStats, Samples, false>(args, RTCRayHitN_RayN(args->rayhit, args->N));
}

template <bool kStats, class Samples>
void occludedN(const RTCOccludedFunctionNArguments* args) {
  traceLanes<WideWalk, kStats, Samples, true>(args, args->ray);
}

template <class Samples>
void setCallbacksOf(RTCGeometry g, bool collectStats) {
  rtcSetGeometryIntersectFunction(g, collectStats ? intersectN<true, Samples> : intersectN<false, Samples>);
  rtcSetGeometryOccludedFunction(g, collectStats ? occludedN<true, Samples> : occludedN<false, Samples>);
}

inline void setCallbacks(RTCGeometry g, bool quantized, bool tiled, bool collectStats) {
  if (tiled && quantized)
    setCallbacksOf<TiledUint16Samples>(g, collectStats);
  else if (tiled)
    setCallbacksOf<TiledFloatSamples>(g, collectStats);
  else if (quantized)
    setCallbacksOf<Uint16Samples>(g, collectStats);
  else
    setCallbacksOf<FloatSamples>(g, collectStats);
}
