// The walk's internal configuration: levers that exist to be measured, not chosen by users. Each is on
// (or at its grid-chosen value) in the shipped walk; hf_bench's ablations (bench/methods.cpp) and the tests
// turn one off to measure or check what it earns. Internal: reached through hfembree_internal only, never
// installed; the public API builds every geometry with the defaults.
#pragma once

#include "core/isa.h"

#include <hfembree/hfembree.h>

#include <cstdint>

namespace hfe::detail {

// Grids of at most this many cells a side take the scalar walk by default. Measured (hf_bench, 1 thread,
// AVX-512, wide over scalar): fBm 64^2 camera 0.98, topdown 0.93, grazing 0.98, random 1.07, shadow 0.90;
// 128^2 1.04, 0.99, 1.03, 1.13, 0.97; 256^2 1.17, 1.05, 1.08, 1.18, 0.99; 1000^2 1.28, 1.22, 1.28, 1.37, 0.91.
constexpr uint32_t kScalarGridCells = 64;

struct WalkConfig {
  // The walk: the wide tree of 4x4 nodes walked with SIMD (core/wide_walk.inc) or the scalar 2D DDA over
  // the min-max hierarchy (core/traversal.h), to which every lever below belongs. By default the grid
  // chooses: the wide walk above kScalarGridCells cells a side, the scalar one up to it, where it measured
  // faster on most ray sets; Wide and Scalar force one (hf_bench's dda-wide, dda-scalar).
  enum class Walk { ByGrid, Wide, Scalar };
  Walk walk = Walk::ByGrid;
  // The wide walk's instruction set: the widest this CPU has, or one forced (hf_bench's dda-sse2, -avx2,
  // -avx512; the tests run each the machine has). Forcing one the CPU lacks, or one for the scalar walk,
  // is an hfe::Error.
  Isa isa = Isa::Best;
  // The wide walk takes a node or leaf whose samples are all one height (a flat sea, a lake, a plateau) as
  // the plane z = h: where the ray meets that plane well inside one of its cells, it tests that cell's
  // triangles alone, and where it meets the plane outside the block, or not within the segment, it skips
  // the block; within rounding of a cell line it descends as usual. The hits are the descent's, bit for
  // bit. Each node keeps a mask of its flat children (wide_tree.h; off: dda-noflat). A wide walk lever:
  // off for a grid that takes the scalar walk is an hfe::Error.
  bool flatNodes = true;
  // The wide walk starts at the smallest node that holds every cell the clipped segment can touch (the
  // XOR of its end cells' indices gives the level: Mitsuba 0.6's fast start), its range decoded from the
  // root down; off: at the root (dda-rootstart). Off for a grid that takes the scalar walk is an hfe::Error.
  bool fastStart = true;
  // Test each visited cell's height range (from its four corners) against the ray before its triangles
  // (off: hf_bench's dda-scalar-nocellbounds).
  bool cellBounds = true;
  // A min-max hierarchy (a maximum mipmap): blocks of finestBlockCells x finestBlockCells cells, then
  // every level twice as wide, up to a level of at most 32 blocks a side; each block keeps its height
  // range (off: dda-scalar-flat).
  bool blockLevels = true;
  // Cells a side of the finest blocks: 0 lets the grid choose, 2 up to 128 cells a side (faster there, by
  // 2-19 % on hf_bench's rays over land64 and fBm 128^2, for 2.5 more bytes a sample: under 45 kB), 8 above
  // (0.17 bytes a sample for the whole hierarchy; 2 costs 2.7 and was slower from 512^2 up). 2, 4 or 8
  // force one (dda-scalar-finest2, -finest4, -finest8).
  uint32_t finestBlockCells = 0;
  // Where the samples take more than 8 MiB, and so mostly miss the caches. The scalar walk, on each
  // descent, prefetches the ranges of both rows of the children, and on entering a finest block the rows of
  // samples the ray will cross in it; below 8 MiB it cost up to 3 % (off: dda-scalar-noprefetch). The wide
  // walk prefetches each child it puts on its stack: a node's line, or a leaf's five rows of samples (its
  // four tiles with tiledSamples, which also reads each hit level-2 node's 16 tiles ahead; off:
  // dda-noprefetch). Both walks' lever.
  bool prefetchSamples = true;
  // The wide walk's samples in tiles of 4x4, Morton-ordered in pages of 32x32 (core/sample_tiles.h), a
  // copy the geometry holds instead of sharing the Heightfield's row-major samples, for grids whose sample
  // rows a ray reads each miss the caches (hf_bench's dda-tiled, dda16-tiled). Measured, tiled over
  // row-major, 1 and 2 threads: fBm 16385^2 camera 1.22, 1.24, random 1.28, 1.27, shadow 1.21, 1.22 (16-bit
  // 1.21-1.30); 4096^2 1.08-1.16; 1000^2 (no prefetch) 0.92-0.99. Off by default: the copy is 4 B a
  // sample (2 16-bit) the user's Heightfield no longer shares. For the scalar walk it is an hfe::Error.
  bool tiledSamples = false;
  // A ray that starts at or below the highest sample of its finest block (a shadow ray, or any ray that
  // leaves the surface) starts its walk in that block rather than descending from the top level, where
  // every level's test would pass (off: dda-scalar-topstart).
  bool lowStart = true;
  // The top level of blocks walked by a loop of its own, a plain 2D DDA with no climbing or saved
  // crossings, until the ray overlaps a block, reaches a corner or ends (off: dda-scalar-notoploop).
  bool topLevelLoop = true;
  // A rising ray (dz > 0) that is above its finest block's highest sample where it enters a cell stays
  // above it for the rest of that block: the walk leaves the block there instead of visiting each cell to
  // its edge (off: dda-scalar-norisingexit).
  bool risingExit = true;
  // Callbacks that clip each ray to the heightfield's box and return without walking or hitting: the cost
  // of Embree's user-geometry path alone, the floor any user geometry pays (hf_bench's floor).
  bool clipOnly = false;
};

// newHeightfieldGeometry with a walk configuration. Throws hfe::Error for a finestBlockCells other than 0,
// 2, 4 or 8, and for a combination of levers off that the walk is not compiled for (the shipped walk with
// at most one lever off).
RTCGeometry newHeightfieldGeometry(RTCDevice device, const Heightfield& hf, const GeometryOptions& options,
                                   const WalkConfig& config);

}  // namespace hfe::detail
