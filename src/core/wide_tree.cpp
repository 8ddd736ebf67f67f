// Building the wide tree of core/wide_tree.h: the children's true ranges bottom-up, then their 16-bit
// codes top-down, each relative to its node's range as the walk will decode it.
#include "core/wide_tree.h"

#include "core/hierarchy.h"
#include "core/large_array.h"

#include <algorithm>
#include <vector>

namespace hfe::detail {
namespace {

struct Range {
  float lo, hi;
};

// Blocks of level b (4^b cells a side) along an axis of `cells` cells.
uint32_t blocksOf(uint32_t cells, int b) { return ((cells - 1) >> (2 * b)) + 1; }

// The true [min, max] of every block of 4x4 cells, corners included: the samples its cells' triangles use.
template <class Samples>
std::vector<Range> cellBlockRanges(const Samples& s, uint32_t cellsX, uint32_t cellsY) {
  const uint32_t bx = blocksOf(cellsX, 1), by = blocksOf(cellsY, 1), nx = cellsX + 1;
  std::vector<Range> out(size_t(bx) * by, Range{kInf, -kInf});
  for (uint32_t bj = 0; bj < by; ++bj) {
    Range* row = &out[size_t(bj) * bx];
    const uint32_t j1 = std::min(4 * bj + 4, cellsY);
    for (uint32_t j = 4 * bj; j <= j1; ++j)
      for (uint32_t bi = 0; bi < bx; ++bi) {
        const uint32_t i1 = std::min(4 * bi + 4, cellsX);
        Range& r = row[bi];
        for (uint32_t i = 4 * bi; i <= i1; ++i) {
          const float h = s.at(size_t(j) * nx + i);
          r.lo = minf(r.lo, h), r.hi = maxf(r.hi, h);
        }
      }
  }
  return out;
}

// Level b's ranges from level b-1's (4x4 children, fewer at the grid's far edges).
std::vector<Range> parentRanges(const std::vector<Range>& child, uint32_t cx, uint32_t cy) {
  const uint32_t px = (cx + 3) / 4, py = (cy + 3) / 4;
  std::vector<Range> out(size_t(px) * py, Range{kInf, -kInf});
  for (uint32_t j = 0; j < cy; ++j)
    for (uint32_t i = 0; i < cx; ++i) {
      const Range c = child[size_t(j) * cx + i];
      Range& p = out[size_t(j / 4) * px + i / 4];
      p.lo = minf(p.lo, c.lo), p.hi = maxf(p.hi, c.hi);
    }
  return out;
}

// The largest code in [0, kQuantMax] for which holds(code) is true, for a predicate true at 0 and true up to
// some code, false after (decoded values are monotone in the code). Searched from a guess, galloping:
// where the node's range is narrow against its heights, float rounding makes long runs of codes decode to
// one value, and stepping through them took 95 % of the build (2.0 s at 16385^2).
template <class Holds>
uint32_t largestCode(uint32_t guess, Holds holds) {
  uint32_t good = 0, bad = kQuantMax + 1;  // holds(good); bad: the first code known false, or past the end
  if (holds(guess)) {
    good = guess;
    for (uint32_t stride = 1; good + stride <= kQuantMax; stride *= 2) {
      if (!holds(good + stride)) {
        bad = good + stride;
        break;
      }
      good += stride;
    }
  } else {
    bad = guess;
    for (uint32_t stride = 1; stride < bad; stride *= 2) {
      if (holds(bad - stride)) {
        good = bad - stride;
        break;
      }
      bad -= stride;
    }
  }
  while (bad - good > 1) {
    const uint32_t mid = good + (bad - good) / 2;
    (holds(mid) ? good : bad) = mid;
  }
  return good;
}

uint32_t guessCode(double distance, float step) {
  return uint32_t(std::min(double(kQuantMax), std::max(0.0, distance / step)));
}

// The largest codes whose decoded range still bounds [v.lo, v.hi], relative to [lo, hi] (wide_tree.h).
uint16_t minCode(float v, float lo, float step) {
  if (!(step > 0.0f)) return 0;
  return uint16_t(
      largestCode(guessCode(double(v) - lo, step), [&](uint32_t q) { return decodeMin(lo, q, step) <= v; }));
}
uint16_t maxCode(float v, float hi, float step) {
  if (!(step > 0.0f)) return 0;
  return uint16_t(
      largestCode(guessCode(double(hi) - v, step), [&](uint32_t r) { return decodeMax(hi, r, step) >= v; }));
}

template <class Samples>
WideTree build(const Heightfield& hf, const Samples& samples, bool flatMasks) {
  WideTree t;
  const uint32_t cx = hf.nx() - 1, cy = hf.ny() - 1;
  int levels = 1;
  while (levels + 1 < kMaxWideLevels && (blocksOf(cx, levels) > 1 || blocksOf(cy, levels) > 1)) ++levels;
  t.levels = levels;
  size_t total = 0;
  for (int l = 1; l <= levels; ++l) {
    t.nodesX[l] = blocksOf(cx, l), t.nodesY[l] = blocksOf(cy, l);
    if (l >= 2) total += size_t(t.nodesX[l]) * t.nodesY[l];
  }
  if (levels == 1) return t;  // a grid of at most 4x4 cells: the root is a leaf

  // True ranges of the blocks of levels 1 .. levels-1 (the children of the stored nodes).
  std::vector<std::vector<Range>> truth(levels);
  truth[1] = cellBlockRanges(samples, cx, cy);
  for (int b = 2; b < levels; ++b) truth[b] = parentRanges(truth[b - 1], t.nodesX[b - 1], t.nodesY[b - 1]);

  t.storage = newLargeArray<WideNode>(total);
  t.bytes = total * sizeof(WideNode);
  WideNode* next = t.storage.get();
  uint16_t* nextFlat = nullptr;
  if (flatMasks) {
    t.flatStorage = newLargeArray<uint16_t>(total);
    t.bytes += total * sizeof(uint16_t);
    nextFlat = t.flatStorage.get();
  }
  std::vector<Range> decoded{Range{hf.minHeight(), hf.maxHeight()}};  // of the nodes of the level being coded
  for (int l = levels; l >= 2; --l) {
    t.nodes[l] = next;
    if (nextFlat) t.flat[l] = nextFlat;
    const uint32_t nx = t.nodesX[l], ny = t.nodesY[l], kx = t.nodesX[l - 1], ky = t.nodesY[l - 1];
    std::vector<Range> childDecoded(size_t(kx) * ky);
    for (uint32_t nj = 0; nj < ny; ++nj)
      for (uint32_t ni = 0; ni < nx; ++ni) {
        const Range node = decoded[size_t(nj) * nx + ni];
        const float step = quantStep(node.lo, node.hi);
        WideNode& w = next[size_t(nj) * nx + ni];
        uint32_t flat = 0;
        for (uint32_t s = 0; s < 16; ++s) {
          const uint32_t ci = 4 * ni + (s & 3), cj = 4 * nj + (s >> 2);
          w.lo[s] = w.hi[s] = 0;  // outside the grid: the walk never tests it
          if (ci >= kx || cj >= ky) continue;
          const Range c = truth[l - 1][size_t(cj) * kx + ci];
          if (c.lo == c.hi) flat |= 1u << s;
          w.lo[s] = minCode(c.lo, node.lo, step);
          w.hi[s] = maxCode(c.hi, node.hi, step);
          Range& d = childDecoded[size_t(cj) * kx + ci];
          d = node;
          decodeChild(w, s, d.lo, d.hi);
        }
        if (nextFlat) nextFlat[size_t(nj) * nx + ni] = uint16_t(flat);
      }
    next += size_t(nx) * ny;
    if (nextFlat) nextFlat += size_t(nx) * ny;
    decoded = std::move(childDecoded);
  }
  return t;
}

}  // namespace

WideTree buildWideTree(const Heightfield& hf, bool flatMasks) {
  if (hf.isQuantized())
    return build(hf, Uint16Samples{hf.quantizedSamples(), hf.quantization().offset, hf.quantization().scale},
                 flatMasks);
  return build(hf, FloatSamples{hf.heights()}, flatMasks);
}

}  // namespace hfe::detail
