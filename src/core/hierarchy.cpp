// Building the min-max hierarchy of core/hierarchy.h from a heightfield's samples.
#include "core/hierarchy.h"

#include "core/large_array.h"

#include <algorithm>
#include <string>

namespace hfe::detail {
namespace {

constexpr uint32_t kTopBlocks = 32;
// Grids up to this many cells a side get finest blocks of 2x2 cells by default, larger ones 8x8.
constexpr uint32_t kSmallGridCells = 128;

// [min, max] of each block of a level: from the samples of its cells at level 1 (corners included), from
// its 2x2 children's ranges above. Edge blocks may have fewer children.
template <class Samples>
std::shared_ptr<float[]> blockRanges(const TraversalGrid& g, const Samples& samples, int level) {
  const uint32_t bx = g.blocksX[level], by = g.blocksY[level];
  const uint32_t cx = g.blocksX[level - 1], cy = g.blocksY[level - 1];
  const uint32_t fanout = 1u << (g.shift[level] - g.shift[level - 1]);
  const uint32_t nx = g.x.count + 1;
  std::shared_ptr<float[]> ranges = newLargeArray<float>(2 * size_t(bx) * by);
  for (uint32_t bj = 0; bj < by; ++bj)
    for (uint32_t bi = 0; bi < bx; ++bi) {
      float lo = kInf, hi = -kInf;
      const uint32_t i1 = std::min(cx, fanout * (bi + 1)), j1 = std::min(cy, fanout * (bj + 1));
      if (level == 1) {
        for (uint32_t j = fanout * bj; j <= j1; ++j)
          for (uint32_t i = fanout * bi; i <= i1; ++i) {
            const float h = samples.at(size_t(j) * nx + i);
            lo = minf(lo, h), hi = maxf(hi, h);
          }
      } else {
        const float* child = g.ranges[level - 1];
        for (uint32_t j = fanout * bj; j < j1; ++j)
          for (uint32_t i = fanout * bi; i < i1; ++i) {
            lo = minf(lo, child[2 * (size_t(j) * cx + i)]);
            hi = maxf(hi, child[2 * (size_t(j) * cx + i) + 1]);
          }
      }
      ranges[2 * (size_t(bj) * bx + bi)] = lo;
      ranges[2 * (size_t(bj) * bx + bi) + 1] = hi;
    }
  return ranges;
}

}  // namespace

Hierarchy buildHierarchy(const Heightfield& hf, bool blockLevels, uint32_t finestBlockCells) {
  if (finestBlockCells != 0 && finestBlockCells != 2 && finestBlockCells != 4 && finestBlockCells != 8)
    throw Error("finestBlockCells must be 0 (chosen by the grid), 2, 4 or 8, got " + std::to_string(finestBlockCells));
  Hierarchy h;
  TraversalGrid& grid = h.grid;
  const Placement& p = hf.placement();
  grid.x = cellAxis(p.x0, p.dx, hf.nx());
  grid.y = cellAxis(p.y0, p.dy, hf.ny());
  grid.zmin = hf.minHeight();
  grid.zmax = hf.maxHeight();
  const FloatSamples floats{hf.heights()};
  const Uint16Samples uint16s{hf.quantizedSamples(), hf.quantization().offset, hf.quantization().scale};
  // Levels up to the first with at most kTopBlocks blocks a side: the top is walked as a plain DDA.
  // Measured (callgrind, land64 and fBm 1000^2): 32 blocks a side at the top took 5-12 % fewer
  // instructions than 2 or 8, and was as fast or faster; more levels only add descents.
  int top = 0;
  const uint32_t finest = finestBlockCells != 0                                     ? finestBlockCells
                          : std::max(grid.x.count, grid.y.count) <= kSmallGridCells ? 2
                                                                                    : 8;
  const int baseShift = finest == 2 ? 1 : finest == 4 ? 2 : 3;
  grid.shift[0] = 0;
  grid.blocksX[0] = grid.x.count;
  grid.blocksY[0] = grid.y.count;
  while (blockLevels && top + 1 < kMaxLevels &&
         (blockCount(grid.x, grid.shift[top]) > kTopBlocks || blockCount(grid.y, grid.shift[top]) > kTopBlocks)) {
    ++top;
    grid.shift[top] = top + baseShift - 1;
    grid.blocksX[top] = blockCount(grid.x, grid.shift[top]);
    grid.blocksY[top] = blockCount(grid.y, grid.shift[top]);
    h.ranges[top] = hf.isQuantized() ? blockRanges(grid, uint16s, top) : blockRanges(grid, floats, top);
    grid.ranges[top] = h.ranges[top].get();
    h.bytes += 2 * size_t(grid.blocksX[top]) * grid.blocksY[top] * sizeof(float);
  }
  grid.top = top;
  return h;
}

}  // namespace hfe::detail
