#include "bench/terrains.h"

#include "bench/scene_rays.h"
#include "bench/terrain_files.h"

#include <algorithm>
#include <chrono>
#include <filesystem>

namespace hfe::bench {

TerrainSpec fbmTerrain(uint32_t nx, uint32_t ny, uint64_t seed) {
  TerrainSpec s;
  s.name = "fbm" + std::to_string(nx) + (nx == ny ? "" : "x" + std::to_string(ny));
  s.nx = nx, s.ny = ny;
  s.seed = seed;
  return s;
}

TerrainSpec parseFbmSize(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return Error("--fbm '" + text + "': " + why + " (give N for N x N samples or NXxNY, e.g. 16385x32769)");
  };
  const auto side = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw bad("'" + digits + "' is not a whole number of samples");
    const uint64_t n = std::stoull(digits);
    if (n < 2 || n > kMaxSide)
      throw bad("a side of " + digits + " samples is outside [2, " + std::to_string(kMaxSide) + "]");
    return uint32_t(n);
  };
  const size_t x = text.find_first_of("xX");
  const uint32_t nx = side(text.substr(0, x));
  const uint32_t ny = x == std::string::npos ? nx : side(text.substr(x + 1));
  if (uint64_t(nx) * ny > kMaxSamples)
    throw bad(std::to_string(uint64_t(nx) * ny) + " samples, more than the library's " + std::to_string(kMaxSamples));
  return fbmTerrain(nx, ny);
}

SixteenBitTerrain sixteenBitTerrain(const Terrain& terrain) {
  const auto start = std::chrono::steady_clock::now();
  SixteenBitTerrain out;
  out.exact = terrain.quantization.has_value();
  out.hf = std::make_unique<Heightfield>(out.exact ? quantizeHeights(*terrain.hf, *terrain.quantization)
                                                   : quantizeHeightsLossy(*terrain.hf, &out.maxError));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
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
  if (spec.path.empty()) return loadFbmTerrain(spec);
  return loadTerrainFile(spec);
}

}  // namespace hfe::bench
