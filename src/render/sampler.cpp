#include "sampler.h"

#include <algorithm>
#include <cmath>

namespace hfe::render {

namespace {

// SplitMix64: a well-mixed 64-bit sequence from any seed, enough for jitter.
uint64_t splitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A float in [0, 1) from the top 24 bits.
float unitFloat(uint64_t bits) { return float(bits >> 40) * (1.0f / 16777216.0f); }

}  // namespace

void stratify(int count, int* xSamples, int* ySamples) {
  int y = int(std::sqrt(double(count)));
  while (y > 1 && count % y != 0) --y;
  *xSamples = count / y;
  *ySamples = y;
}

void PixelSampler::pixelSamples(uint64_t pixelIndex, std::vector<PixelSample>* out) const {
  out->resize(size_t(count()));
  uint64_t state = pixelIndex * 0x2545f4914f6cdd1dull + 1;
  for (int j = 0; j < ys_; ++j)
    for (int i = 0; i < xs_; ++i) {
      const float jx = jitter_ ? unitFloat(splitMix64(&state)) : 0.5f;
      const float jy = jitter_ ? unitFloat(splitMix64(&state)) : 0.5f;
      // The division may round up to 1; keep the sample inside its pixel.
      constexpr float kBelowOne = 0x1.fffffep-1f;
      (*out)[size_t(j) * xs_ + i] = {std::min((float(i) + jx) / float(xs_), kBelowOne),
                                     std::min((float(j) + jy) / float(ys_), kBelowOne)};
    }
}

}  // namespace hfe::render
