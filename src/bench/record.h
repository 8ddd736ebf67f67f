// One row of hf_bench's figures: a terrain, a ray set, a method and a thread count.
#pragma once
#include "accuracy.h"

#include <cstdint>
#include <string>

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
  double ratioToBvh = 0;  // median over bvh's median, same terrain, ray set and threads; 0 if no bvh
  double buildSeconds = 0;
  int64_t embreeBytes = 0, embreePeakBytes = 0, libraryBytes = 0;
  Accuracy accuracy;  // against bvh
  // DDA traversal statistics per ray whose segment overlapped the field's box (DDA methods only).
  bool hasStats = false;
  double boxRays = 0, cellsVisited = 0, cellsPassed = 0, triangleTests = 0;
  // Set when the method could not be built (for example it did not fit in memory): no figures then.
  std::string error;

  uint64_t samples() const { return uint64_t(nx) * ny; }
  double nsPerRay() const { return mraysMedian > 0 ? 1e3 / mraysMedian : 0; }
  double bytesPerSample() const { return double(embreeBytes + libraryBytes) / double(samples()); }
};

}  // namespace hfe::bench
