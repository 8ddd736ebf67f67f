// How far two renders of the same view are apart, as the tests, --compare-accel and hf_bench --report
// measure it.
#pragma once

#include "render/film.h"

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

// RMSE, relMSE and the mean absolute error over the pixels and channels of a against the reference b (same
// size, else hfe::Error; unclamped values). relMSE is the mean of (a-b)^2 / (b^2 + 0.01), pbrt's and the
// denoising literature's relative error; the mean absolute error, |a-b| averaged, is idiff's "mean error",
// the figure hf_bench --pbrt reports against the pbrt-v2 references.
struct ImageError {
  double rmse = 0, relMse = 0, meanAbs = 0;
};
ImageError imageError(const Image& a, const Image& b);

// Pixels whose values differ at all (bit for bit).
size_t countDifferingPixels(const Image& a, const Image& b);

}  // namespace hfe::render
