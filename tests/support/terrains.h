// The tests' fBm terrains: the project's seeded generator (terrain/fbm.h) with the size, seed, relief and
// sea the test names, its other parameters at their defaults.
#pragma once
#include <hfembree/hfembree.h>

#include <cstdint>
#include <vector>

namespace hfe::test {

// heights[j*nx + i], spanning about [-amplitude, amplitude]; the lowest seaFraction of them flattened.
std::vector<float> fbmHeights(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction = 0);

// The same heights as a float heightfield with that placement, or the core's default (the unit square).
Heightfield fbmHeightfield(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction,
                           const Placement& placement);
Heightfield fbmHeightfield(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction = 0);

}  // namespace hfe::test
