// One row of hf_bench's figures: a terrain, a ray set, a method and a thread count.
#pragma once
#include "bench/accuracy.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hfe::bench {

struct Record {
  std::string terrain;
  uint32_t nx = 0, ny = 0;
  std::string raySet;
  uint64_t rays = 0;
  std::string method;
  int threads = 0;
  int repeats = 0;
  double mraysMedian = 0, mraysMin = 0, mraysMax = 0;
  // Medians over the interleaved rounds of the ratio within a round to bvh's and grid's Mrays/s, same
  // terrain, ray set and threads; 0 where that method was not run.
  double ratioToBvh = 0, ratioToGrid = 0;
  // The same to dda's (dda16 against float heights), with the range of the per-round ratios.
  double ratioToDda = 0, ratioToDdaMin = 0, ratioToDdaMax = 0;
  // Median over the rounds of (this method's ns/ray - floor's ns/ray): what a user geometry spends past
  // Embree's own path to it. Set when floor ran beside it.
  bool hasFloor = false;
  double nsAboveFloor = 0;
  double buildSeconds = 0;
  int64_t embreeBytes = 0, embreePeakBytes = 0, libraryBytes = 0;
  Accuracy accuracy;  // against the reference, over the float terrain
  // The accuracy's reference: bvh where it fits, else grid, else dda (all three trace the same triangles).
  std::string reference;
  // The heights traced against the float terrain's: dda16's 16-bit heights are exact where the source's
  // samples are integers, else quantized on purpose (largest error, and the quantization step). Float
  // methods: exact, 0.
  bool exactHeights = true;
  double maxHeightError = 0, heightStep = 0, quantizeSeconds = 0;
  // The terrain's: seconds to generate or load it (its float heightfield made), and the process's peak
  // resident memory while it was measured (VmHWM, reset at its start; every method built over it).
  double terrainSeconds = 0;
  int64_t peakProcessBytes = 0;
  bool tracesSurface = true;  // false for floor, which hits nothing: its accuracy means nothing
  // DDA traversal statistics per ray whose segment overlapped the field's box (DDA methods only).
  bool hasStats = false;
  double boxRays = 0, cellsVisited = 0, cellsPassed = 0, triangleTests = 0;
  std::vector<double> blocksVisited;  // [l-1]: blocks of hierarchy level l (1 = finest) tested
  // Set when the method could not be built (for example it did not fit in memory): no figures then.
  std::string error;
  // Not attempted: its estimated build peak did not fit in the memory limit beside what the process held.
  bool skipped = false;
  double neededBytes = 0, neededHeldBytes = 0;  // the estimate: at the build's peak, and held after

  uint64_t samples() const { return uint64_t(nx) * ny; }
  double nsPerRay() const { return mraysMedian > 0 ? 1e3 / mraysMedian : 0; }
  double bytesPerSample() const { return double(embreeBytes + libraryBytes) / double(samples()); }
};

// The record of a terrain, ray set, method and thread count that has figures, or null.
inline const Record* findRecord(const std::vector<Record>& rs, const std::string& terrain, const std::string& set,
                                const std::string& method, int threads) {
  for (const Record& r : rs)
    if (r.terrain == terrain && r.raySet == set && r.method == method && r.threads == threads && r.error.empty())
      return &r;
  return nullptr;
}

}  // namespace hfe::bench
