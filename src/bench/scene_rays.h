// The camera rays of a pbrt scene, carried into the object space of its largest heightfield: a terrain
// and a ray set as the scene's own camera sees them (landsea-big's view of its 1000^2 sea, say).
#pragma once
#include "bench/rays.h"
#include "bench/terrains.h"

#include <filesystem>
#include <string>
#include <vector>

namespace hfe::bench {

struct SceneTerrain {
  Terrain terrain;
  RaySet camera;  // named "scene"
};

// About `count` rays through jittered positions spread evenly over the scene's film, as its camera
// makes them, in the heightfield's object space (pbrt's unit square, heights as written). Includes are
// looked for next to the scene, then in searchDirs. Throws hfe::Error if the scene has no heightfield.
SceneTerrain sceneCameraRays(const std::string& file, const std::vector<std::filesystem::path>& searchDirs,
                             size_t count, uint64_t seed);

}  // namespace hfe::bench
