// hf_bench --horizon, issue 22's side by side: the horizon from every sample but the outer ring (or from
// --horizon-points of them) in --azimuths even azimuths, by hfembree's walk (exact; to the bisection's
// accuracy, HorizonOptions::accuracy; and exact without each of its two look-first levers) and by HORAYZON's two
// methods with occlusion rays to 0.25 degrees (bisection on the elevation angle; and its default, the
// search from the previous azimuth's horizon), each through the heightfield geometry and through Embree's
// triangle mesh of the same triangles (robust mode). Rounds alternate the methods (their order rotating), so
// other load falls on all alike; times are medians, the walk's speed over each method the median of the
// ratio round by round. Each method's error is against the walk's angles (exact: test_analysis holds it
// within 6e-8 rad of the brute-force oracle); memory is what each keeps for the query (samples and
// hierarchy; the geometry and Embree's allocations; the mesh and its BVH) and how far the process's peak rose while it
// runs.
#pragma once

#include "bench/terrains.h"

#include <hfembree/hfembree.h>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

struct HorizonCompareConfig {
  std::vector<TerrainSpec> terrains;  // files in their own units (SRTM: metres), fBm at 30 m a sample
  int azimuths = 32;
  size_t points = 0;  // 0: every sample but the outer ring; else that many of them, seeded
  int rounds = 5;
  std::vector<int> threads;
  double observerHeight = 0.1;  // HORAYZON's ray origin above the ground
  double accuracy = 0.25;       // degrees, the bisection's and walk-accurate's
  uint64_t seed = 1;
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

struct HorizonMethodFigures {
  std::string method;  // walk, walk-accurate, walk-nolookfirst, walk-nolookbeside, bisect-dda, bisect-mesh,
                       // guess-dda, guess-mesh
  int threads = 0;
  double seconds = 0;          // median over the rounds
  double walkSpeedup = 0;      // median of this method's time over the walk's, round by round (1 for the walk)
  double accurateSpeedup = 0;  // the same over walk-accurate's
  double raysPerQuery = 0;     // occlusion rays (0 for the walk)
  size_t structureBytes = 0;   // kept for the queries
  int64_t peakRssBytes = 0;    // how far the process's peak rose above its size at the method's start
                               // (first round: the other methods' results are held by then)
  double maxErrorDeg = 0, meanErrorDeg = 0;  // against the walk
  std::string error;                         // what stopped it (e.g. out of memory), empty if measured
};

struct HorizonCompareRow {
  std::string terrain, description;
  uint32_t nx = 0, ny = 0;
  size_t queries = 0;  // points x azimuths
  std::vector<HorizonMethodFigures> methods;
};

std::vector<HorizonCompareRow> compareHorizons(const HorizonCompareConfig& config);
void writeHorizonCompareMarkdown(std::ostream& out, const HorizonCompareConfig& config,
                                 const std::vector<HorizonCompareRow>& rows);

}  // namespace hfe::bench
