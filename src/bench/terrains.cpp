#include "terrains.h"

#include "fbm.h"
#include "scene_rays.h"
#include "terrain_files.h"

#include <filesystem>

namespace hfe::bench {

TerrainSpec fbmTerrain(uint32_t side, uint64_t seed) {
  TerrainSpec s;
  s.name = "fbm" + std::to_string(side);
  s.side = side;
  s.seed = seed;
  return s;
}

TerrainSpec fileTerrain(const std::string& path, const std::string& name) {
  TerrainSpec s;
  s.name = name.empty() ? std::filesystem::path(path).stem().string() : name;
  s.path = path;
  return s;
}

std::vector<TerrainSpec> defaultTerrains(const std::filesystem::path& shared) {
  std::vector<TerrainSpec> specs;
  const auto file = [&](const char* relative, const char* name) {
    if (std::filesystem::exists(shared / relative)) specs.push_back(fileTerrain((shared / relative).string(), name));
  };
  file("scenes/cs348b/land.pbrt", "land64");
  for (uint32_t side : {1000u, 2048u, 4096u}) specs.push_back(fbmTerrain(side));
  file("dem/ps_height_1k.png", "puget1k");
  if (specs.back().name == "puget1k") specs.back().heightUnit = 0.1f, specs.back().spacing = 160;
  file("dem/N22W160.hgt", "kauai-srtm");
  return specs;
}

std::vector<TerrainSpec> quickTerrains(const std::filesystem::path& shared) {
  std::vector<TerrainSpec> specs;
  if (std::filesystem::exists(shared / "scenes/cs348b/land.pbrt"))
    specs.push_back(fileTerrain((shared / "scenes/cs348b/land.pbrt").string(), "land64"));
  specs.push_back(fbmTerrain(128));
  return specs;
}

TerrainSpec sceneTerrain(const std::string& scene, const std::vector<std::filesystem::path>& searchDirs) {
  TerrainSpec s;
  s.name = std::filesystem::path(scene).stem().string();
  s.scene = scene;
  s.searchDirs = searchDirs;
  return s;
}

Terrain loadTerrain(const TerrainSpec& spec, size_t rays, uint64_t seed) {
  if (!spec.scene.empty()) {
    SceneTerrain st = sceneCameraRays(spec.scene, spec.searchDirs, rays, seed);
    st.terrain.name = spec.name;
    st.terrain.ownRays.push_back(std::move(st.camera));
    return std::move(st.terrain);
  }
  Terrain t;
  t.name = spec.name;
  if (spec.path.empty()) {
    terrain::FbmParams p;
    p.nx = p.ny = spec.side;
    p.seed = spec.seed;
    // Heights in about [-0.05, 0.05] over the unit square: relief a tenth of the side, like land.pbrt
    // under landsea-big's Scale 4 4 .4.
    p.amplitude = 0.05f;
    p.seaFraction = 0.4f;
    const std::vector<float> heights = terrain::fbm(p);
    t.hf = std::make_unique<Heightfield>(p.nx, p.ny, heights.data());
    t.description = "fBm " + std::to_string(p.nx) + "x" + std::to_string(p.ny) + ", seed " +
                    std::to_string(spec.seed) + ", 8 octaves, 40% flat sea, heights about +-0.05 on the unit square";
    return t;
  }
  return loadTerrainFile(spec);
}

}  // namespace hfe::bench
