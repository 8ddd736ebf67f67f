// Height grids of seeded random floats for the io tests (writers and loaders, whatever the values).
#pragma once
#include <hfembree/io.h>

#include "util/rng.h"

#include <cstdint>

namespace hfe::test {

// nx x ny heights, each uniform in [lo, hi), from the project's seeded generator.
inline io::HeightGrid randomGrid(uint32_t nx, uint32_t ny, float lo, float hi, uint64_t seed) {
  io::HeightGrid g;
  g.nx = nx;
  g.ny = ny;
  util::SplitMix64 rng(seed);
  for (size_t k = 0; k < size_t(nx) * ny; ++k) g.heights.push_back(lo + (hi - lo) * rng.uniformFloat());
  return g;
}

}  // namespace hfe::test
