// Terrains read from files through the hfembree_io loaders.
#pragma once
#include "bench/terrains.h"

namespace hfe::bench {

// Reads spec.path by its extension and places it on the unit square with its real aspect.
Terrain loadTerrainFile(const TerrainSpec& spec);

}  // namespace hfe::bench
