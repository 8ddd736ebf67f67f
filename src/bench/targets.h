// hf_bench --targets: issue 18's traversal targets, the DDA against Embree's BVH, its grid geometry, the
// user-geometry floor and the old scalar walk, judged on one run in which they are timed side by side;
// with a size sweep (dda against bvh from 64^2 to 4096^2), the geometry's bytes a sample and, asked for,
// camera rays over fBm 16385^2 against 1000^2.
#pragma once
#include "bench/benchmark_run.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

// The targets' main run: terrains fbm1000, fbm4096, puget1k, land64 and kauai-srtm (as defaultTerrains
// makes them); camera, topdown, grazing, random and shadow rays; dda, dda16, dda-scalar, bvh, grid and
// floor. The rest (rays, repeats, threads, seed, memory limit, log) comes from base. Terrain files absent
// from shared are left out, each named in *missing with the folder looked in.
RunConfig targetRun(const RunConfig& base, const std::filesystem::path& shared, std::vector<std::string>* missing);
// Target 4's size sweep: the fBm sides of the report's sweep up to 4096 that main has not measured, camera
// and random rays, dda and bvh, main's threads; no DDA statistics.
RunConfig targetSweepRun(const RunConfig& main);
// Target 9: fBm 16385^2 (1 GiB of float heights), camera rays, dda alone and its own reference (bvh
// would need 60 GiB), main's threads.
RunConfig targetLargeRun(const RunConfig& main);
// The three, one after the other, their records together; the large one only when `large`.
std::vector<Record> runTargets(const RunConfig& main, bool large, RTCDevice device, util::MemoryMonitor& monitor);

// The dda/bvh ratio a terrain and ray set must reach (targets 1 and 2): 1 on every set for land64 and
// kauai-srtm; otherwise 1.5 on grazing rays and 2 on the others.
double targetRatio(const std::string& terrain, const std::string& raySet);

// Targets 1 to 3: one terrain, ray set and thread count of the main run.
struct TargetRow {
  std::string terrain, raySet;
  int threads = 0;
  double dda = 0, bvh = 0, grid = 0, floor = 0, ddaScalar = 0;  // Mrays/s medians; 0 where the method has none
  double ratioToBvh = 0, target = 0;                            // dda/bvh: median of the per-round ratios
  double ratioToGrid = 0;                                       // likewise; 0 without grid
  double scalarToBvh = 0;                                       // dda-scalar/bvh likewise; 0 without dda-scalar
  bool hasFloor = false;
  double nsAboveFloor = 0;  // median of the per-round (dda ns/ray - floor ns/ray)
  Accuracy accuracy;        // dda against bvh
  std::string missing;      // set when dda or bvh has no figures (not built, or an error): why
  bool met() const { return missing.empty() && ratioToBvh >= target; }
  bool gridMet() const { return missing.empty() && ratioToGrid >= 1; }
};

// Target 4: one fBm size, ray set and thread count of the sweep; dda's ns a ray at most bvh's, that is
// the median of the per-round dda/bvh ratios at least 1.
struct SweepTargetRow {
  std::string terrain, raySet;
  uint32_t side = 0;
  int threads = 0;
  double ddaNs = 0, bvhNs = 0;  // ns a ray, of the Mrays/s medians
  double ratioToBvh = 0;
  std::string missing;
  bool met() const { return missing.empty() && ratioToBvh >= 1; }
};

// Target 8: the bytes a sample of a DDA geometry, whole (hfe::heightfieldGeometryBytes: heights, trees and
// all, plus what Embree holds for the geometry), as Record::bytesPerSample; at most 4.5 for float heights
// (dda) and 2.5 for 16-bit (dda16). Grids of at most 128 cells a side are exempt.
struct MemoryTargetRow {
  static constexpr uint32_t kExemptCells = 128;
  std::string terrain, method;
  uint32_t nx = 0, ny = 0;
  double bytesPerSample = 0, limit = 0;
  std::string missing;
  bool exempt() const { return nx <= kExemptCells + 1 && ny <= kExemptCells + 1; }
  bool met() const { return missing.empty() && (exempt() || bytesPerSample <= limit); }
};

// Target 9: dda's camera rays over fBm 16385^2 within 1.5x of its throughput over fBm 1000^2, one thread
// count. The terrains are timed one after the other, so the ratio is of the two medians.
struct LargeTargetRow {
  static constexpr double kTargetRatio = 1.5;
  int threads = 0;                         // 0 in the row that says the large terrain was not measured
  double small = 0, large = 0, ratio = 0;  // Mrays/s medians at 1000^2 and 16385^2; small / large
  std::string missing;
  bool met() const { return missing.empty() && ratio <= kTargetRatio; }
};

struct Targets {
  std::vector<TargetRow> rays;
  std::vector<SweepTargetRow> sweep;
  std::vector<MemoryTargetRow> memory;
  std::vector<LargeTargetRow> large;
};

// Targets 1 to 3: one row per target terrain, ray set and thread count found in the records, in the
// targets' order.
std::vector<TargetRow> targetRows(const std::vector<Record>& records);
// Every target the records have figures for (targets 4, 8 and 9 from the sweep and large terrains among
// them); target 9 always has a row, saying so when fbm16385 was not measured.
Targets evaluateTargets(const std::vector<Record>& records);

// For people: fixed-width tables, each followed by how many of its targets were met.
void writeTargetsTable(std::ostream& out, const Targets& targets);
// The report's "Traversal targets" section (heading included).
void writeTargetsMarkdown(std::ostream& md, const Targets& targets);
// For programs: an object of one array per table, one object per row.
nlohmann::ordered_json targetsJson(const Targets& targets);

}  // namespace hfe::bench
