// The wide min-max tree: an implicit tree of 4x4 nodes over the cells. A node of level l covers 4^l x 4^l
// cells; its 16 children are the blocks of level l-1 (the cells themselves for l = 1). Child boxes are
// never stored: a child's x and y bounds are grid lines from its indices. What is stored is each child's
// height range, 16-bit relative to the node's own range, all 16 minima then all 16 maxima: one node is
// one 64-byte line, read by one SIMD load. Level-1 nodes store nothing: their cells' ranges come from the
// 5x5 samples themselves. The tree is complete up to one root, whose range is the heightfield's.
//
// Memory: level-2 nodes, one per 16x16 cells, dominate: 64 B / 256 cells = 0.25 B a sample, and all the
// levels above add a fifteenth of that: 0.27 B a sample (float ranges would take twice as much, 0.53).
//
// Flat children (WalkConfig::flatNodes): a child whose samples are all one height is a plane, which the
// walk intersects at once. The decoded range cannot say so: a flat child's decoded [min, max] only bounds
// its height (0 of kauai-srtm's 81,695 flat leaves decode to min == max), so each node keeps a mask of its
// flat children beside its line, 2 B more a node: 0.008 B a sample.
#pragma once

#include "core/base.h"

#include <hfembree/hfembree.h>

#include <cstddef>
#include <cstdint>
#include <memory>

namespace hfe::detail {

// 4^13 cells a side exceed any grid (uint32 samples a side of a heightfield fit in 2^32 cells; the walk's
// lines need k < 2^25, which 13 levels cover).
constexpr int kMaxWideLevels = 14;
constexpr uint32_t kQuantMax = 65535;
// A child's range from its node's [lo, hi]: min = lo + q * step, max = hi - r * step, step = hi*k - lo*k
// with k = 1/65535 (so that no difference of two huge heights overflows). q = 0 gives lo and r = 0 gives
// hi exactly; both are monotone in q and r, so the builder finds the largest q (and r) whose decoded value
// still bounds the child's true range, with the very float operations the walk decodes with.
constexpr float kInvQuantMax = 1.0f / 65535.0f;
HFE_INLINE float quantStep(float lo, float hi) { return hi * kInvQuantMax - lo * kInvQuantMax; }
HFE_INLINE float decodeMin(float lo, uint32_t q, float step) { return lo + float(q) * step; }
HFE_INLINE float decodeMax(float hi, uint32_t r, float step) { return hi - float(r) * step; }

struct alignas(64) WideNode {
  uint16_t lo[16];  // child (c, r) at 4r + c: its minimum as q above the node's lo
  uint16_t hi[16];  // its maximum as r below the node's hi
};
static_assert(sizeof(WideNode) == 64, "a node is one cache line");

// Child s's range within its node's [lo, hi], lane s of the walk's SIMD decode (Lanes::nodeTest).
HFE_INLINE void decodeChild(const WideNode& n, unsigned s, float& lo, float& hi) {
  const float step = quantStep(lo, hi);
  const float childLo = decodeMin(lo, n.lo[s], step), childHi = decodeMax(hi, n.hi[s], step);
  lo = childLo, hi = childHi;
}

// The nodes of every level; the cell axes and the root's range are the geometry's TraversalGrid's
// (core/hierarchy.h), which the walk clips with.
struct WideTree {
  int levels = 0;                        // the root's level (>= 1)
  uint32_t nodesX[kMaxWideLevels] = {};  // nodes of level l a side
  uint32_t nodesY[kMaxWideLevels] = {};
  const WideNode* nodes[kMaxWideLevels] = {};  // level l >= 2, row-major
  std::shared_ptr<WideNode[]> storage;         // every level's nodes
  // Level l >= 2, as nodes[l]: bit 4r + c set where child (c, r)'s samples (its cells' corners) are all
  // one height. Null without flat masks.
  const uint16_t* flat[kMaxWideLevels] = {};
  std::shared_ptr<uint16_t[]> flatStorage;
  size_t bytes = 0;

  // Node (i, j) of level l >= 2.
  HFE_INLINE const WideNode& node(int l, uint32_t i, uint32_t j) const { return nodes[l][size_t(j) * nodesX[l] + i]; }
  // Its flat children, as lane bits; none without flat masks.
  HFE_INLINE uint32_t flatChildren(int l, uint32_t i, uint32_t j) const {
    return flat[l] ? flat[l][size_t(j) * nodesX[l] + i] : 0u;
  }
};

// The tree over a heightfield's samples (float or 16-bit, decoded as the walk decodes them), with each
// node's mask of flat children if flatMasks.
WideTree buildWideTree(const Heightfield& hf, bool flatMasks);

}  // namespace hfe::detail
