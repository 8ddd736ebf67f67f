// The fBm part of loadTerrain (terrains.cpp); terrain_files.cpp reads the terrain files.
#include "bench/terrains.h"
#include "terrain/fbm.h"

#include <algorithm>

namespace hfe::bench {

Terrain loadFbmTerrain(const TerrainSpec& spec) {
  Terrain t;
  t.name = spec.name;
  terrain::FbmParams p;
  p.nx = spec.nx, p.ny = spec.ny;
  p.seed = spec.seed;
  // Heights in about [-0.05, 0.05] over the unit square: relief a tenth of the side, like land.pbrt
  // under landsea-big's Scale 4 4 .4.
  p.amplitude = 0.05f;
  p.seaFraction = 0.4f;
  // The longer side spans [0, 1] with square cells (the core's own default for a square grid).
  const float d = 1.0f / float(std::max(p.nx, p.ny) - 1);
  t.hf = std::make_unique<Heightfield>(p.nx, p.ny, terrain::fbm(p).data(), Placement{0, 0, d, d});
  t.description = "fBm " + std::to_string(p.nx) + "×" + std::to_string(p.ny) + ", seed " + std::to_string(spec.seed) +
                  ", 8 octaves, 40% flat sea, heights about +-0.05, the longer side on [0, 1]";
  return t;
}

}  // namespace hfe::bench
