// Pixel sample positions: a jittered xSamples x ySamples grid per pixel, seeded by the pixel's index, so
// every pixel gets the same samples whatever the tiling or thread count. It stands in for every pbrt-v2
// sampler (bestcandidate included): they differ only in how well they spread the same number of samples.
#pragma once

#include <cstdint>
#include <vector>

namespace hfe::render {

struct PixelSample {
  float x, y;  // offsets in [0, 1) inside the pixel
};

// The grid for a sample count: the factorisation x * y = count closest to square, x >= y.
void stratify(int count, int* xSamples, int* ySamples);

class PixelSampler {
 public:
  PixelSampler(int xSamples, int ySamples, bool jitter) : xs_(xSamples), ys_(ySamples), jitter_(jitter) {}
  int count() const { return xs_ * ys_; }
  // Fills out (resized to count()) with the samples of pixel number pixelIndex.
  void pixelSamples(uint64_t pixelIndex, std::vector<PixelSample>* out) const;

 private:
  int xs_, ys_;
  bool jitter_;
};

}  // namespace hfe::render
