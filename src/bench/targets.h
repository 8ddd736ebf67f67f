// hf_bench --targets: issue 8's traversal targets, the DDA against Embree's BVH, its grid geometry and
// the user-geometry floor, judged on one run in which all four are timed side by side.
#pragma once
#include "bench/benchmark_run.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

// The targets' run: terrains fbm1000, fbm4096, puget1k, land64 and kauai-srtm (as defaultTerrains makes
// them); camera, topdown, grazing, random and shadow rays; dda, bvh, grid and floor. The rest (rays,
// repeats, threads, seed, memory limit, log) comes from base. Terrain files absent from shared are left
// out, each named in *missing with the folder looked in.
RunConfig targetRun(const RunConfig& base, const std::filesystem::path& shared, std::vector<std::string>* missing);

// The dda/bvh ratio a terrain and ray set must reach: 1 on every set for land64 and kauai-srtm; otherwise
// 1.5 on grazing rays and 2 on the others.
double targetRatio(const std::string& terrain, const std::string& raySet);

struct TargetRow {
  std::string terrain, raySet;
  int threads = 0;
  double dda = 0, bvh = 0, grid = 0, floor = 0;  // Mrays/s medians; 0 where the method has no figures
  double ratioToBvh = 0, target = 0;             // dda/bvh: median of the per-round ratios
  double ratioToGrid = 0;                        // likewise; 0 without grid
  bool hasFloor = false;
  double nsAboveFloor = 0;  // median of the per-round (dda ns/ray - floor ns/ray)
  Accuracy accuracy;        // dda against bvh
  std::string missing;      // set when dda or bvh has no figures (not built, or an error): why
  bool met() const { return missing.empty() && ratioToBvh >= target; }
  bool gridMet() const { return missing.empty() && ratioToGrid >= 1; }
};

// One row per target terrain, ray set and thread count found in the records, in the targets' order.
std::vector<TargetRow> targetRows(const std::vector<Record>& records);

// For people: a fixed-width table, then how many targets were met.
void writeTargetsTable(std::ostream& out, const std::vector<TargetRow>& rows);
// The report's "Traversal targets" section (heading included).
void writeTargetsMarkdown(std::ostream& md, const std::vector<TargetRow>& rows);
// For programs: an array of one object per row.
nlohmann::ordered_json targetsJson(const std::vector<TargetRow>& rows);

}  // namespace hfe::bench
