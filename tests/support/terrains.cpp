#include "support/terrains.h"

#include "terrain/fbm.h"

namespace hfe::test {

std::vector<float> fbmHeights(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction) {
  terrain::FbmParams p;
  p.nx = nx;
  p.ny = ny;
  p.seed = seed;
  p.amplitude = amplitude;
  p.seaFraction = seaFraction;
  return terrain::fbm(p);
}

Heightfield fbmHeightfield(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction,
                           const Placement& placement) {
  const std::vector<float> h = fbmHeights(nx, ny, seed, amplitude, seaFraction);
  return Heightfield(nx, ny, h.data(), placement);
}

Heightfield fbmHeightfield(uint32_t nx, uint32_t ny, uint64_t seed, float amplitude, float seaFraction) {
  const std::vector<float> h = fbmHeights(nx, ny, seed, amplitude, seaFraction);
  return Heightfield(nx, ny, h.data());
}

}  // namespace hfe::test
