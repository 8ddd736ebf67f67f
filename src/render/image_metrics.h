// How far two renders of the same view are apart, as the tests and --compare-accel report it.
#pragma once

#include "film.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hfe::render {

struct ImageDifference {
  double psnr = 0;         // dB over RGB, values clamped to [0, 1] (the displayable range), peak 1
  double fractionOff = 0;  // fraction of compared pixels with some channel off by more than the threshold
  size_t pixels = 0;       // pixels compared
};

// Compares a and b (same size, else hfe::Error) over the pixels where mask is non-zero (all if empty).
ImageDifference compareImages(const Image& a, const Image& b, float offThreshold = 0.05f,
                              const std::vector<uint8_t>& mask = {});

// Pixels whose values differ at all (bit for bit).
size_t countDifferingPixels(const Image& a, const Image& b);

}  // namespace hfe::render
