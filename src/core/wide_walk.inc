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
// triangles each, nearest first, with the scalar walk's watertight cell test.
// No Embree types here; no #pragma once: included once per ISA.

// The stack: at most 15 siblings left per level besides the one being walked, and the start node.
constexpr int kWideStack = 16 * kMaxWideLevels;

struct WideEntry {
  float t, lo, hi;  // entry t; the node's decoded range
  uint32_t i, j;
  int level;
};

// The cells [lo, hi] along an axis that the segment [t0, t1] can touch: its end points, widened by their
// rounding and by kOnLine of a cell for a ray on a line.
HFE_INLINE void segmentCells(const Axis& a, float o, float d, float t0, float t1, float tScale, uint32_t& lo,
                             uint32_t& hi) {
  const float pa = o + t0 * d, pb = o + t1 * d;
  const float tol = kRangePad * (std::fabs(o) + std::fabs(d) * tScale) + kOnLine * a.dx;
  lo = cellIndex(a, minf(pa, pb) - tol, 0, a.count - 1);
  hi = cellIndex(a, maxf(pa, pb) + tol, 0, a.count - 1);
}

// What a ray's walk needs before the first node: its segment in the box, its axes for the spans, the cell
// test's frame, and the cells [ilo, ihi] x [jlo, jhi] the segment can touch. False if it misses the box.
struct WideRay {
  WideAxis wx, wy;
  Segment seg;
  CellRay cellTestRay;  // one frame for every cell: what keeps vertices watertight
  uint32_t ilo, ihi, jlo, jhi;
};

HFE_INLINE bool wideRay(const TraversalGrid& g, const RayGeom& r, float tnear, float tfar, WideRay& w) {
  float tEnter, tExit;
  if (!clipToBox(g, r, tnear, tfar, tEnter, tExit)) return false;
  const float tScale = maxf(std::fabs(tEnter), std::fabs(tExit));
  w.wx = wideAxis(g.x, r.org.x, r.dir.x, tScale), w.wy = wideAxis(g.y, r.org.y, r.dir.y, tScale);
  w.seg = {tEnter, minf(tfar, tExit), r.org.z, r.dir.z, kRangePad * (std::fabs(r.org.z) + std::fabs(r.dir.z) * tScale)};
  w.cellTestRay = cellRay(r);
  segmentCells(g.x, r.org.x, r.dir.x, tEnter, tExit, tScale, w.ilo, w.ihi);
  segmentCells(g.y, r.org.y, r.dir.y, tEnter, tExit, tScale, w.jlo, w.jhi);
  return true;
}

// The start: the level of the smallest node that holds cells whose indices differ in the bits of
// `differ`, and the range of the node of that level over cell (i, j), decoded from the root down as the
// walk would have.
HFE_INLINE int startLevel(const WideTree& tree, uint32_t differ) {
  int level = 1;
  while (level < tree.levels && (differ >> (2 * level)) != 0) ++level;
  return level;
}
HFE_INLINE void startRange(const TraversalGrid& g, const WideTree& tree, int level, uint32_t i, uint32_t j, float& lo,
                           float& hi) {
  lo = g.zmin, hi = g.zmax;
  for (int l = tree.levels; l > level; --l) {
    const WideNode& n = tree.node(l, i >> (2 * l), j >> (2 * l));
    const unsigned s = ((i >> (2 * l - 2)) & 3u) | (((j >> (2 * l - 2)) & 3u) << 2);
    const float step = quantStep(lo, hi);
    const float childLo = lo + float(n.lo[s]) * step, childHi = hi - float(n.hi[s]) * step;
    lo = childLo, hi = childHi;
  }
}

// The walk of one ray from node e down: every node and cell below it that the ray's segment meets, front
// to back. found: a hit accepted, w.seg.tEnd its t. False if the policy ended the walk (any-hit).
template <bool kStats, class Samples, class Counters, class HitPolicy>
HFE_INLINE bool walkWide(const TraversalGrid& g, const WideTree& tree, const Samples& samples, WideRay& w, float tnear,
                         unsigned flip, bool& found, WideEntry e, bool prefetch, Counters& counters,
                         HitPolicy& policy) {
  const Axis &ax = g.x, &ay = g.y;
  const WideAxis &wx = w.wx, &wy = w.wy;
  Segment& seg = w.seg;
  const uint32_t nx = ax.count + 1;
  const CellRay& cellTestRay = w.cellTestRay;
  WideEntry stack[kWideStack];
  int top = 0;
  alignas(64) float te[16], cmin[16], cmax[16];
  // e is the node to test next: a node's nearest hit child goes straight on, the others on the stack.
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
    const Spans xs = axisSpans(ax, wx, i0, childShift), ys = axisSpans(ay, wy, j0, childShift);
    const uint32_t exists = i0 + span <= ax.count && j0 + span <= ay.count
                                ? 0xFFFFu
                                : existingChildren(std::min(4u, ((ax.count - i0 - 1) >> childShift) + 1),
                                                   std::min(4u, ((ay.count - j0 - 1) >> childShift) + 1));
    if (e.level == 1) {
      __m128 mins[4], maxs[4];
      leafCellRanges(samples, g, i0, j0, mins, maxs);
      uint32_t keys = flipLanes(Lanes::cellTest(mins, maxs, xs, ys, seg, te) & exists, flip);
      if constexpr (kStats) {
        const unsigned n = unsigned(__builtin_popcount(keys));
        counters.cellsVisited += n, counters.cellsPassed += n;
      }
      for (; keys; keys &= keys - 1) {
        const unsigned lane = unsigned(__builtin_ctz(keys)) ^ flip;
        if (te[lane] > seg.tEnd) continue;
        const uint32_t i = i0 + (lane & 3u), j = j0 + (lane >> 2);
        if constexpr (kStats) counters.triangleTests += 2;
        const size_t k00 = size_t(j) * nx + i;
        const CellCorners c = cellCorners(ax, ay, i, j, samples.at(k00), samples.at(k00 + 1), samples.at(k00 + nx),
                                          samples.at(k00 + nx + 1));
        // After a hit, only a strictly nearer one replaces it: where a ray runs along a shared edge (a
        // grid line, a cliff) the cells on both sides hit at the same t, and the first in the walk's
        // order keeps it.
        float tLimit = found ? std::nextafter(seg.tEnd, -kInf) : seg.tEnd;
        const CellOutcome outcome = offerCellHits(cellTestRay, c, 2u * (j * ax.count + i), tnear, tLimit, policy);
        if (outcome == CellOutcome::kStop) return false;
        if (outcome == CellOutcome::kAccepted) seg.tEnd = tLimit, found = true;
      }
      if (!popNext()) return true;
      continue;
    }
    const uint32_t hit =
        Lanes::nodeTest(tree.node(e.level, e.i, e.j), e.lo, e.hi, xs, ys, seg, te, cmin, cmax) & exists;
    uint32_t keys = flipLanes(hit, flip);
    if (keys == 0) {
      if (!popNext()) return true;
      continue;
    }
    const uint32_t ci = 4 * e.i, cj = 4 * e.j;
    const int childLevel = e.level - 1;
    const unsigned nearest = unsigned(__builtin_ctz(keys));
    for (keys &= ~(1u << nearest); keys; keys &= ~(1u << (31 - __builtin_clz(keys)))) {
      const unsigned c = unsigned(31 - __builtin_clz(keys)) ^ flip;
      stack[top++] = {te[c], cmin[c], cmax[c], ci + (c & 3u), cj + (c >> 2), childLevel};
      if (prefetch) {  // it is walked later, after its nearer siblings: read it ahead
        const uint32_t i = ci + (c & 3u), j = cj + (c >> 2);
        if (childLevel >= 2) {
          __builtin_prefetch(&tree.node(childLevel, i, j));
        } else {
          const size_t k = size_t(4 * j) * nx + 4 * i;
          for (uint32_t row = 0; row < 5 && 4 * j + row <= ay.count; ++row) samples.prefetch(k + row * size_t(nx));
        }
      }
    }
    const unsigned c = nearest ^ flip;
    e = {te[c], cmin[c], cmax[c], ci + (c & 3u), cj + (c >> 2), childLevel};
  }
}

// walkWide out of line, for the packet walk's lanes that walk alone: inlined there, in a loop that keeps
// every lane's state, it ran 13-15 % more instructions than traverseWide's own copy.
template <bool kStats, class Samples, class Counters, class HitPolicy>
__attribute__((noinline)) bool walkLaneFrom(const TraversalGrid& g, const WideTree& tree, const Samples& samples,
                                            WideRay& w, float tnear, unsigned flip, bool& found, const WideEntry& e,
                                            bool prefetch, Counters& counters, HitPolicy& policy) {
  return walkWide<kStats>(g, tree, samples, w, tnear, flip, found, e, prefetch, counters, policy);
}

template <bool kStats, class Samples, class Counters, class HitPolicy>
void traverseWide(const TraversalGrid& g, const WideTree& tree, const Samples& samples, const RayGeom& r, float tnear,
                  float tfar, bool prefetch, Counters& counters, HitPolicy& policy) {
  WideRay w;
  if (!wideRay(g, r, tnear, tfar, w)) return;
  if constexpr (kStats) ++counters.rays;
  const int level = startLevel(tree, (w.ilo ^ w.ihi) | (w.jlo ^ w.jhi));
  float lo, hi;
  startRange(g, tree, level, w.ilo, w.jlo, lo, hi);
  bool found = false;
  walkWide<kStats>(g, tree, samples, w, tnear, laneFlip(r.dir.x, r.dir.y), found,
                   WideEntry{w.seg.tStart, lo, hi, w.ilo >> (2 * level), w.jlo >> (2 * level), level}, prefetch,
                   counters, policy);
}

// The packet walk (WalkConfig::packetWalk): lanes whose directions share the signs of x and y, and so the
// staircase order, walk the tree together, one loop and one stack for all: a node is read and a leaf's
// 5x5 samples loaded once for every lane that visits it, and a child is visited once for every lane that
// hits it. Each lane still makes its own tests, and only those its own walk (traverseWide) makes: above
// the start node its own walk would have chosen, it only follows the path there; below, it tests what
// its walk tests, in the same order, against its own segment end. So each lane gets exactly its
// single-ray result, ties included.

// A lane of the packet walk: its walk's state, and where its own walk starts.
struct WideLane {
  WideRay w;
  float tnear;
  int start;    // its start node's level
  unsigned id;  // its index in the callback's lanes (policyOf's argument)
  bool found;   // a hit accepted: w.seg.tEnd is its t
};

// A node on the packet walk's stack: the lanes that visit it, and each one's entry t.
struct PacketEntry {
  float t[kMaxPacket];
  float lo, hi;
  uint32_t i, j;
  int level;
  uint32_t lanes;
};

template <bool kStats, class Samples, class Counters, class PolicyOf>
void traversePacket(const TraversalGrid& g, const WideTree& tree, const Samples& samples, WideLane* lanes, unsigned n,
                    unsigned flip, bool prefetch, Counters& counters, const PolicyOf& policyOf) {
  const Axis &ax = g.x, &ay = g.y;
  const uint32_t nx = ax.count + 1;
  // The start: the smallest node that holds every lane's start node.
  uint32_t ilo = ~0u, ihi = 0, jlo = ~0u, jhi = 0;
  for (unsigned k = 0; k < n; ++k) {
    const WideRay& w = lanes[k].w;
    ilo = std::min(ilo, w.ilo), ihi = std::max(ihi, w.ihi), jlo = std::min(jlo, w.jlo), jhi = std::max(jhi, w.jhi);
  }
  PacketEntry e;
  e.level = startLevel(tree, (ilo ^ ihi) | (jlo ^ jhi));
  startRange(g, tree, e.level, ilo, jlo, e.lo, e.hi);
  e.i = ilo >> (2 * e.level), e.j = jlo >> (2 * e.level);
  e.lanes = (1u << n) - 1;
  for (unsigned k = 0; k < n; ++k) e.t[k] = lanes[k].w.seg.tStart;

  // Lanes that would start below that node share no test with the others above their start: unless at
  // least two start there, each lane takes its own walk.
  auto walkAlone = [&](unsigned k, const WideEntry& from) HFE_LAMBDA_INLINE {
    WideLane& lane = lanes[k];
    auto policy = policyOf(lane.id);
    return walkLaneFrom<kStats>(g, tree, samples, lane.w, lane.tnear, flip, lane.found, from, prefetch, counters,
                                policy);
  };
  auto ownStart = [&](unsigned k) HFE_LAMBDA_INLINE {
    const WideLane& lane = lanes[k];
    WideEntry from{lane.w.seg.tStart, 0, 0, lane.w.ilo >> (2 * lane.start), lane.w.jlo >> (2 * lane.start), lane.start};
    startRange(g, tree, lane.start, lane.w.ilo, lane.w.jlo, from.lo, from.hi);
    return from;
  };
  unsigned sharing = 0;
  for (unsigned k = 0; k < n; ++k) sharing += lanes[k].start == e.level;
  if (sharing < 2) {
    for (unsigned k = 0; k < n; ++k) walkAlone(k, ownStart(k));
    return;
  }
  uint32_t alive = e.lanes;  // lanes not yet done (occlusion ends a lane at its first hit)
  PacketEntry stack[kWideStack];
  int top = 0;
  alignas(64) float te[kMaxPacket][16], cmin[16], cmax[16];
  uint32_t childLanes[16];
  auto popNext = [&]() HFE_LAMBDA_INLINE {
    if (top == 0) return false;
    e = stack[--top];
    return true;
  };
  for (;;) {
    // The lanes whose walk visits this node: those it starts beyond their nearest hit so far skip it.
    uint32_t visiting = 0;
    for (uint32_t m = e.lanes & alive; m; m &= m - 1) {
      const unsigned k = unsigned(__builtin_ctz(m));
      if (!(e.t[k] > lanes[k].w.seg.tEnd)) visiting |= 1u << k;
    }
    if (visiting == 0) {
      if (!popNext()) return;
      continue;
    }
    if ((visiting & (visiting - 1)) == 0) {  // one lane: its own walk, from here down
      const unsigned k = unsigned(__builtin_ctz(visiting));
      // Above its start node, its walk starts there.
      if (!walkAlone(k, lanes[k].start < e.level ? ownStart(k) : WideEntry{e.t[k], e.lo, e.hi, e.i, e.j, e.level}))
        alive &= ~(1u << k);
      if (alive == 0 || !popNext()) return;
      continue;
    }
    const int childShift = 2 * (e.level - 1);
    const uint32_t i0 = e.i << (2 * e.level), j0 = e.j << (2 * e.level), span = 4u << childShift;
    const uint32_t exists = i0 + span <= ax.count && j0 + span <= ay.count
                                ? 0xFFFFu
                                : existingChildren(std::min(4u, ((ax.count - i0 - 1) >> childShift) + 1),
                                                   std::min(4u, ((ay.count - j0 - 1) >> childShift) + 1));
    if (e.level == 1) {  // a leaf: no lane starts below one, so each tests it
      __m128 mins[4], maxs[4];
      leafCellRanges(samples, g, i0, j0, mins, maxs);
      for (uint32_t m = visiting; m; m &= m - 1) {
        const unsigned k = unsigned(__builtin_ctz(m));
        WideLane& lane = lanes[k];
        Segment& seg = lane.w.seg;
        if constexpr (kStats) ++counters.blocksVisited[1];
        const Spans xs = axisSpans(ax, lane.w.wx, i0, 0), ys = axisSpans(ay, lane.w.wy, j0, 0);
        uint32_t keys = flipLanes(Lanes::cellTest(mins, maxs, xs, ys, seg, te[k]) & exists, flip);
        if constexpr (kStats) {
          const unsigned c = unsigned(__builtin_popcount(keys));
          counters.cellsVisited += c, counters.cellsPassed += c;
        }
        auto policy = policyOf(lane.id);
        for (; keys; keys &= keys - 1) {
          const unsigned cell = unsigned(__builtin_ctz(keys)) ^ flip;
          if (te[k][cell] > seg.tEnd) continue;
          const uint32_t i = i0 + (cell & 3u), j = j0 + (cell >> 2);
          if constexpr (kStats) counters.triangleTests += 2;
          const size_t k00 = size_t(j) * nx + i;
          const CellCorners c = cellCorners(ax, ay, i, j, samples.at(k00), samples.at(k00 + 1), samples.at(k00 + nx),
                                            samples.at(k00 + nx + 1));
          // The strict-nearer rule of traverseWide's leaf.
          float tLimit = lane.found ? std::nextafter(seg.tEnd, -kInf) : seg.tEnd;
          const CellOutcome outcome =
              offerCellHits(lane.w.cellTestRay, c, 2u * (j * ax.count + i), lane.tnear, tLimit, policy);
          if (outcome == CellOutcome::kStop) {
            alive &= ~(1u << k);
            break;
          }
          if (outcome == CellOutcome::kAccepted) seg.tEnd = tLimit, lane.found = true;
        }
      }
      if (alive == 0 || !popNext()) return;
      continue;
    }
    // Each lane's hit children; the union is what the packet visits.
    const WideNode& node = tree.node(e.level, e.i, e.j);
    uint32_t hits = 0;
    std::fill(childLanes, childLanes + 16, 0u);
    for (uint32_t m = visiting; m; m &= m - 1) {
      const unsigned k = unsigned(__builtin_ctz(m));
      WideLane& lane = lanes[k];
      uint32_t hit;
      if (lane.start < e.level) {  // above its own start node: the child on the path there, entered at its start
        const unsigned c = ((lane.w.ilo >> childShift) & 3u) | (((lane.w.jlo >> childShift) & 3u) << 2);
        const float step = quantStep(e.lo, e.hi);
        cmin[c] = e.lo + float(node.lo[c]) * step, cmax[c] = e.hi - float(node.hi[c]) * step;
        te[k][c] = lane.w.seg.tStart;
        hit = 1u << c;
      } else {
        if constexpr (kStats) ++counters.blocksVisited[e.level];
        const Spans xs = axisSpans(ax, lane.w.wx, i0, childShift), ys = axisSpans(ay, lane.w.wy, j0, childShift);
        hit = Lanes::nodeTest(node, e.lo, e.hi, xs, ys, lane.w.seg, te[k], cmin, cmax) & exists;
      }
      hits |= hit;
      for (; hit; hit &= hit - 1) childLanes[__builtin_ctz(hit)] |= 1u << k;
    }
    uint32_t keys = flipLanes(hits, flip);
    if (keys == 0) {
      if (!popNext()) return;
      continue;
    }
    const uint32_t ci = 4 * e.i, cj = 4 * e.j;
    const int childLevel = e.level - 1;
    auto enter = [&](PacketEntry& to, unsigned c) HFE_LAMBDA_INLINE {
      to.lanes = childLanes[c];
      for (uint32_t m = to.lanes; m; m &= m - 1) {
        const unsigned k = unsigned(__builtin_ctz(m));
        to.t[k] = te[k][c];
      }
      to.lo = cmin[c], to.hi = cmax[c], to.i = ci + (c & 3u), to.j = cj + (c >> 2), to.level = childLevel;
    };
    const unsigned nearest = unsigned(__builtin_ctz(keys));
    for (keys &= ~(1u << nearest); keys; keys &= ~(1u << (31 - __builtin_clz(keys)))) {
      const unsigned c = unsigned(31 - __builtin_clz(keys)) ^ flip;
      enter(stack[top++], c);
      if (prefetch) {  // as traverseWide does
        const uint32_t i = ci + (c & 3u), j = cj + (c >> 2);
        if (childLevel >= 2) {
          __builtin_prefetch(&tree.node(childLevel, i, j));
        } else {
          const size_t k = size_t(4 * j) * nx + 4 * i;
          for (uint32_t row = 0; row < 5 && 4 * j + row <= ay.count; ++row) samples.prefetch(k + row * size_t(nx));
        }
      }
    }
    enter(e, nearest ^ flip);
  }
}

// The wide walk as traceLanes (core/lane_tracing.h) walks a lane, and as tracePacket walks a packet: the
// lanes that share their direction's x and y signs with at least one other together (traversePacket),
// the others alone.
struct WideWalk {
  template <bool kStats, class Samples, class Counters, class HitPolicy>
  static void trace(const GeometryData& d, const Samples& samples, const RayGeom& r, float tnear, float tfar,
                    Counters& counters, HitPolicy& policy) {
    traverseWide<kStats>(d.grid(), d.wide, samples, r, tnear, tfar, d.widePrefetch, counters, policy);
  }

  template <bool kStats, class Samples, class Counters, class PolicyOf>
  static void tracePacket(const GeometryData& d, const Samples& samples, const LaneRay* rays, unsigned n,
                          Counters& counters, const PolicyOf& policyOf) {
    uint32_t bySigns[4] = {};  // the lanes of each staircase order
    for (unsigned k = 0; k < n; ++k) {
      const unsigned flip = laneFlip(rays[k].geom.dir.x, rays[k].geom.dir.y);
      bySigns[(flip & 1u) | ((flip >> 2) & 2u)] |= 1u << k;
    }
    const TraversalGrid& g = d.grid();
    for (unsigned s = 0; s < 4; ++s) {
      if (bySigns[s] == 0) continue;
      if ((bySigns[s] & (bySigns[s] - 1)) == 0) {  // a lane alone
        const unsigned k = unsigned(__builtin_ctz(bySigns[s]));
        auto policy = policyOf(k);
        trace<kStats>(d, samples, rays[k].geom, rays[k].tnear, rays[k].tfar, counters, policy);
        continue;
      }
      WideLane lanes[kMaxPacket];
      unsigned m = 0;
      for (uint32_t b = bySigns[s]; b; b &= b - 1) {
        const unsigned k = unsigned(__builtin_ctz(b));
        WideLane& lane = lanes[m];
        if (!wideRay(g, rays[k].geom, rays[k].tnear, rays[k].tfar, lane.w)) continue;
        if constexpr (kStats) ++counters.rays;
        lane.tnear = rays[k].tnear;
        lane.start = startLevel(d.wide, (lane.w.ilo ^ lane.w.ihi) | (lane.w.jlo ^ lane.w.jhi));
        lane.id = k;
        lane.found = false;
        ++m;
      }
      if (m > 0)
        traversePacket<kStats>(g, d.wide, samples, lanes, m, (s & 1u ? 3u : 0u) | (s & 2u ? 12u : 0u), d.widePrefetch,
                               counters, policyOf);
    }
  }
};

template <bool kStats, class Samples>
void intersectN(const RTCIntersectFunctionNArguments* args) {
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  if (args->N > 1 && static_cast<const GeometryData*>(args->geometryUserPtr)->widePackets)
    tracePacket<WideWalk, kStats, Samples, false>(args, ray);
  else
    traceLanes<WideWalk, kStats, Samples, false>(args, ray);
}

template <bool kStats, class Samples>
void occludedN(const RTCOccludedFunctionNArguments* args) {
  if (args->N > 1 && static_cast<const GeometryData*>(args->geometryUserPtr)->widePackets)
    tracePacket<WideWalk, kStats, Samples, true>(args, args->ray);
  else
    traceLanes<WideWalk, kStats, Samples, true>(args, args->ray);
}

template <class Samples>
void setCallbacksOf(RTCGeometry g, bool collectStats) {
  rtcSetGeometryIntersectFunction(g, collectStats ? intersectN<true, Samples> : intersectN<false, Samples>);
  rtcSetGeometryOccludedFunction(g, collectStats ? occludedN<true, Samples> : occludedN<false, Samples>);
}

inline void setCallbacks(RTCGeometry g, bool quantized, bool collectStats) {
  if (quantized)
    setCallbacksOf<Uint16Samples>(g, collectStats);
  else
    setCallbacksOf<FloatSamples>(g, collectStats);
}
