// Seeded fractal terrain (fBm of gradient noise), the project's own test and demo terrain.
#pragma once
#include <cstdint>
#include <vector>

namespace hfe::terrain {

struct FbmParams {
  uint32_t nx = 1000, ny = 1000;
  uint64_t seed = 1;
  int octaves = 8;
  float baseFrequency = 4.0f;  // features of the first octave across the field
  float lacunarity = 2.0f;
  float gain = 0.5f;
  float amplitude = 1.0f;  // heights span about [-amplitude, amplitude] before the sea is applied
  // Fraction of samples that end up flat at sea level: the heights below that quantile are set to it.
  float seaFraction = 0.0f;
};

// heights[j*nx + i]; the same params give the same heights on every machine and thread count.
std::vector<float> fbm(const FbmParams& params);

}  // namespace hfe::terrain
