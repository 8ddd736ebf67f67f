// The terrains hf_bench measures: seeded fBm fields and files the hfembree_io loaders read.
#pragma once
#include "bench/rays.h"

#include <hfembree/hfembree.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hfe::bench {

struct TerrainSpec {
  std::string name;
  // fBm when path is empty: nx x ny samples, 40 % flat sea, relief a tenth of the longer side.
  uint32_t nx = 0, ny = 0;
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
  std::string description;          // where it came from and how it was scaled
  std::unique_ptr<Heightfield> hf;  // float heights: the terrain every method is judged on
  // Where the source's samples are integers (SRTM, 16-bit images, 16-bit .hfe), the quantization that
  // gives hf's heights exactly from them: dda16's 16-bit heightfield is then the same surface.
  std::optional<Quantization> quantization;
  std::vector<RaySet> ownRays;  // ray sets that come with the terrain (a scene's camera rays)
};

// The 16-bit heightfield dda16 traces: exact (quantizeHeights) where the terrain has a quantization,
// otherwise quantizeHeightsLossy, with its largest height error against the float terrain.
struct SixteenBitTerrain {
  std::unique_ptr<Heightfield> hf;
  bool exact = false;
  float maxError = 0;  // largest |16-bit - float| height, 0 where exact
  double seconds = 0;  // to quantize
};
SixteenBitTerrain sixteenBitTerrain(const Terrain& terrain);

// fBm of nx x ny samples, named fbmN for a square and fbmNXxNY otherwise.
TerrainSpec fbmTerrain(uint32_t nx, uint32_t ny, uint64_t seed = 1);
inline TerrainSpec fbmTerrain(uint32_t side) { return fbmTerrain(side, side); }
// "N" or "NXxNY" as --fbm takes it: each side at least 2 and at most hfe::kMaxSide, at most
// hfe::kMaxSamples samples. Throws hfe::Error naming the text and what is wrong with it.
TerrainSpec parseFbmSize(const std::string& text);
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
// The fBm part of loadTerrain (spec.path and spec.scene empty).
Terrain loadFbmTerrain(const TerrainSpec& spec);

}  // namespace hfe::bench
