#include "render/sampler.h"

#include "util/rng.h"

#include <algorithm>
#include <cmath>

namespace hfe::render {

void stratify(int count, int* xSamples, int* ySamples) {
  int y = int(std::sqrt(double(count)));
  while (y > 1 && count % y != 0) --y;
  *xSamples = count / y;
  *ySamples = y;
}

void PixelSampler::pixelSamples(uint64_t pixelIndex, std::vector<PixelSample>* out) const {
  out->resize(size_t(count()));
  util::SplitMix64 rng(pixelIndex * 0x2545f4914f6cdd1dull + 1);
  for (int j = 0; j < ys_; ++j)
    for (int i = 0; i < xs_; ++i) {
      const float jx = jitter_ ? rng.uniformFloat() : 0.5f;
      const float jy = jitter_ ? rng.uniformFloat() : 0.5f;
      // The division may round up to 1; keep the sample inside its pixel.
      constexpr float kBelowOne = 0x1.fffffep-1f;
      (*out)[size_t(j) * xs_ + i] = {std::min((float(i) + jx) / float(xs_), kBelowOne),
                                     std::min((float(j) + jy) / float(ys_), kBelowOne)};
    }
}

}  // namespace hfe::render
