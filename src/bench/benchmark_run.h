// The benchmark proper: every method on every terrain with the same rays, timed, sized and compared.
#pragma once
#include "bench/methods.h"
#include "bench/record.h"
#include "bench/terrains.h"

#include <hfembree/embree.h>

#include <functional>
#include <string>
#include <vector>

namespace hfe::bench {

// The ray sets by name, in the order they are measured; "scene" exists only for scene terrains.
const std::vector<std::string>& allRaySets();

struct RunConfig {
  std::vector<TerrainSpec> terrains;
  std::vector<std::string> raySets = allRaySets();
  std::vector<Method> methods = allMethods();
  std::vector<int> threads;  // e.g. {1, all}
  size_t rays = 1 << 16;     // per ray set (the shadow set has one per camera hit)
  int repeats = 5;
  // Rays a call: 1 traces each with rtcIntersect1 (rtcOccluded1); 4, 8 or 16 trace the sets in consecutive
  // groups of that many through rtcIntersect4/8/16, every method alike (the reference's hits stay single).
  int packet = 1;
  uint64_t seed = 1;
  bool ddaStats = true;
  // The process's memory budget in bytes (0: none). A method whose estimated build peak (estimateMemory),
  // added to what the process holds, passes it, or passes what the system has available, is not
  // attempted: its records say skipped, with the estimate. Embree allocations past it are refused too,
  // should an estimate fall short. An fBm terrain that cannot be generated within it is not generated.
  int64_t memoryLimit = 0;
  // The method every other is compared with, over the float terrain; where it does not fit, grid (if
  // among the methods), else dda (all three trace the same triangles). Records name the one used.
  Method reference = Method::bvh();
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

// One record per terrain x ray set x method x thread count; methods that failed to build or were
// skipped get one record per ray set and thread count with the reason. The reference is always built
// first; dda16 traces the terrain's 16-bit heights (sixteenBitTerrain), every other method its floats.
// descriptions, if given, receives each terrain's name and description (where it came from, its scale).
std::vector<Record> runBenchmark(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor,
                                 std::vector<std::string>* descriptions = nullptr);

}  // namespace hfe::bench
