// The terrains hf_bench measures: seeded fBm fields and files the hfembree_io loaders read.
#pragma once
#include "rays.h"

#include <hfembree/hfembree.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace hfe::bench {

struct TerrainSpec {
  std::string name;
  // fBm when path is empty: side x side samples, 40 % flat sea, relief a tenth of the side.
  uint32_t side = 0;
  uint64_t seed = 1;
  // Otherwise a file: .pbrt heightfield, PNG/TIFF image, SRTM .hgt (voids filled).
  std::string path;
  // Rasters: metres per height unit and per sample, when known (ps_height_1k: 0.1 and 160). Unknown:
  // the relief is scaled to a tenth of the longer side, as the fBm terrains. SRTM tiles are metres.
  float heightUnit = 0, spacing = 0;
  // Or a pbrt scene: its largest heightfield, with the scene camera's rays as one more ray set.
  std::string scene;
  std::vector<std::filesystem::path> searchDirs;  // for the scene's includes
};

struct Terrain {
  std::string name;
  std::string description;  // where it came from and how it was scaled
  std::unique_ptr<Heightfield> hf;
  std::vector<RaySet> ownRays;  // ray sets that come with the terrain (a scene's camera rays)
};

TerrainSpec fbmTerrain(uint32_t side, uint64_t seed = 1);
TerrainSpec fileTerrain(const std::string& path, const std::string& name = "");
TerrainSpec sceneTerrain(const std::string& scene, const std::vector<std::filesystem::path>& searchDirs = {});
// The terrains of a full run: land.pbrt (64^2), fBm 1000^2, 2048^2 and 4096^2, ps_height_1k.png and the
// SRTM tile N22W160 (Kauai), the files from the shared/ folder; files absent there are left out.
std::vector<TerrainSpec> defaultTerrains(const std::filesystem::path& shared);
// --quick: fBm 128^2, and land.pbrt when shared/ has it.
std::vector<TerrainSpec> quickTerrains(const std::filesystem::path& shared);

// Every terrain is placed on the unit square (its longer side spans [0, 1]), as pbrt's heightfield is.
// A scene is the exception: its heightfield stays in its object space, where its camera rays are carried
// (about `rays` of them, seeded). Throws hfe::Error with the file and the reason when a file cannot be read.
Terrain loadTerrain(const TerrainSpec& spec, size_t rays = 0, uint64_t seed = 1);

}  // namespace hfe::bench
