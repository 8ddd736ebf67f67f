// What the walk reads: the samples, float or 16-bit, and the min-max hierarchy over them (a maximum mipmap:
// level l >= 1 has blocks of 2^shift[l] cells a side, each with the [min, max] of its samples), and the
// builder of that hierarchy. No Embree types.
#pragma once

#include "core/base.h"
#include "core/dda.h"

#include <hfembree/hfembree.h>

#include <cstddef>
#include <cstdint>
#include <memory>

namespace hfe::detail {

// Levels: 0 is the cells, level l >= 1 has blocks of 2^shift[l] cells a side (the finest 2, 4 or 8, then
// doubling). More than enough levels for a side of 2^24 cells.
constexpr int kMaxLevels = 25;

// The samples as the walk reads them, float or 16-bit. The 16-bit decoding is Heightfield's own expression
// (heightfield.cpp), and this file too is compiled with -ffp-contract=off: bit-identical heights.
struct FloatSamples {
  const float* p;
  HFE_INLINE float at(size_t k) const { return p[k]; }
  HFE_INLINE void prefetch(size_t k) const { __builtin_prefetch(p + k); }
};
struct Uint16Samples {
  const uint16_t* p;
  float offset, scale;
  HFE_INLINE float at(size_t k) const { return offset + scale * float(p[k]); }
  HFE_INLINE void prefetch(size_t k) const { __builtin_prefetch(p + k); }
};

// What the walk reads besides the samples: the cell axes, and per block level the blocks a side and the
// [min, max] of every block.
struct TraversalGrid {
  Axis x, y;                                          // the cells
  int shift[kMaxLevels];                              // a block of level l spans 2^shift[l] cells a side
  uint32_t blocksX[kMaxLevels], blocksY[kMaxLevels];  // blocks (level 0: cells) a side
  const float* ranges[kMaxLevels];                    // level l >= 1: 2 per block, row-major: min, max
  int top;                                            // the coarsest level (0: no blocks)
  float zmin, zmax;
};

// The hierarchy over a heightfield's samples, with the arrays its grid points into.
struct Hierarchy {
  TraversalGrid grid;
  std::shared_ptr<float[]> ranges[kMaxLevels];  // level >= 1: [min, max] of each block
  size_t bytes = 0;                             // of the ranges
};

// Blocks of finestBlockCells x finestBlockCells cells (2, 4 or 8; 0: 2 up to 128 cells a side, 8 above),
// then every level twice as wide, up to a level of at most 32 blocks a side; none with blockLevels off.
// Throws hfe::Error for any other finestBlockCells.
Hierarchy buildHierarchy(const Heightfield& hf, bool blockLevels, uint32_t finestBlockCells);

}  // namespace hfe::detail
