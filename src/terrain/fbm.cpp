// fBm of 2D gradient noise with hashed lattice gradients. Each sample is a pure function of its (i, j)
// and the params, computed in double without library calls (no sin/pow from libm), so the result does not
// depend on the thread count or the machine; the range normalisation and the sea quantile are exact
// order-independent operations on those samples.
#include "terrain/fbm.h"

#include <hfembree/hfembree.h>

#include "util/rng.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace hfe::terrain {

namespace {

using util::splitMix64Mix;

uint64_t hashLattice(uint64_t octaveKey, int64_t ix, int64_t iy) {
  return splitMix64Mix(octaveKey ^ splitMix64Mix(uint64_t(ix) * util::kSplitMix64Gamma + uint64_t(iy)));
}

// Eight unit gradients: the axes and the diagonals (1/sqrt 2 written out, not computed).
constexpr double kD = 0.70710678118654752440;
constexpr double kGradX[8] = {1, -1, 0, 0, kD, -kD, kD, -kD};
constexpr double kGradY[8] = {0, 0, 1, -1, kD, kD, -kD, -kD};

double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

double gradientDot(uint64_t key, int64_t ix, int64_t iy, double fx, double fy) {
  const unsigned g = unsigned(hashLattice(key, ix, iy) >> 61);
  return kGradX[g] * fx + kGradY[g] * fy;
}

// Gradient noise in about [-0.71, 0.71], zero at lattice points.
double noise(uint64_t key, double x, double y) {
  const double flx = std::floor(x), fly = std::floor(y);
  const int64_t ix = int64_t(flx), iy = int64_t(fly);
  const double fx = x - flx, fy = y - fly;
  const double n00 = gradientDot(key, ix, iy, fx, fy);
  const double n10 = gradientDot(key, ix + 1, iy, fx - 1, fy);
  const double n01 = gradientDot(key, ix, iy + 1, fx, fy - 1);
  const double n11 = gradientDot(key, ix + 1, iy + 1, fx - 1, fy - 1);
  const double u = fade(fx), v = fade(fy);
  const double a = n00 + u * (n10 - n00);
  const double b = n01 + u * (n11 - n01);
  return a + v * (b - a);
}

struct Octave {
  uint64_t key;
  double frequency, amplitude, offsetX, offsetY;
};

void validate(const FbmParams& p) {
  auto bad = [](const std::string& what) { throw Error("fbm: " + what); };
  if (p.nx < 2 || p.ny < 2) bad("grid must be at least 2x2, got " + std::to_string(p.nx) + "x" + std::to_string(p.ny));
  if (p.nx > kMaxSide || p.ny > kMaxSide || uint64_t(p.nx) * p.ny > kMaxSamples)
    bad("grid " + std::to_string(p.nx) + "x" + std::to_string(p.ny) + " is larger than the library accepts");
  if (p.octaves < 1 || p.octaves > 32) bad("octaves must be in 1..32, got " + std::to_string(p.octaves));
  if (!(p.baseFrequency > 0) || !std::isfinite(p.baseFrequency))
    bad("base frequency must be positive, got " + std::to_string(p.baseFrequency));
  if (!(p.lacunarity >= 1) || !std::isfinite(p.lacunarity))
    bad("lacunarity must be at least 1, got " + std::to_string(p.lacunarity));
  if (!(p.gain > 0 && p.gain <= 1)) bad("gain must be in (0, 1], got " + std::to_string(p.gain));
  if (!(p.amplitude > 0) || !std::isfinite(p.amplitude))
    bad("amplitude must be positive, got " + std::to_string(p.amplitude));
  if (!(p.seaFraction >= 0 && p.seaFraction < 1))
    bad("sea fraction must be in [0, 1), got " + std::to_string(p.seaFraction));
  // Lattice coordinates must stay well inside int64 and keep sub-sample precision in a double.
  double f = p.baseFrequency;
  for (int o = 1; o < p.octaves; ++o) f *= p.lacunarity;
  if (f > 1e9) bad("highest octave frequency " + std::to_string(f) + " is too high");
}

}  // namespace

std::vector<float> fbm(const FbmParams& p) {
  validate(p);
  std::vector<Octave> octaves(p.octaves);
  double frequency = p.baseFrequency, amplitude = 1;
  for (int o = 0; o < p.octaves; ++o) {
    const uint64_t key = splitMix64Mix(p.seed * 0xd1b54a32d192ed03ull + uint64_t(o) + 1);
    // A per-octave shift of the lattice in [0, 1024): no octave is pinned to zero at the grid's corner.
    const double offX = double(splitMix64Mix(key ^ 1) >> 11) * 0x1p-53 * 1024;
    const double offY = double(splitMix64Mix(key ^ 2) >> 11) * 0x1p-53 * 1024;
    octaves[o] = {key, frequency, amplitude, offX, offY};
    frequency *= p.lacunarity;
    amplitude *= p.gain;
  }

  // Both axes share one scale so that features are round on non-square grids.
  const double scale = 1.0 / double(std::max(p.nx, p.ny) - 1);
  std::vector<double> raw(size_t(p.nx) * p.ny);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, p.ny), [&](const tbb::blocked_range<uint32_t>& rows) {
    for (uint32_t j = rows.begin(); j != rows.end(); ++j) {
      const double y = double(j) * scale;
      for (uint32_t i = 0; i < p.nx; ++i) {
        const double x = double(i) * scale;
        double sum = 0;
        for (const Octave& o : octaves)
          sum += o.amplitude * noise(o.key, x * o.frequency + o.offsetX, y * o.frequency + o.offsetY);
        raw[size_t(j) * p.nx + i] = sum;
      }
    }
  });

  // Map the actual range onto [-amplitude, amplitude].
  const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
  const double mid = 0.5 * (*lo + *hi), half = 0.5 * (*hi - *lo);
  const double k = half > 0 ? double(p.amplitude) / half : 0;
  std::vector<float> heights(raw.size());
  const float a = p.amplitude;
  for (size_t s = 0; s < raw.size(); ++s) heights[s] = std::clamp(float((raw[s] - mid) * k), -a, a);

  const size_t below = size_t(std::llround(double(p.seaFraction) * double(heights.size())));
  if (below > 0) {
    std::vector<float> sorted(heights);
    std::nth_element(sorted.begin(), sorted.begin() + (below - 1), sorted.end());
    const float level = sorted[below - 1];
    for (float& h : heights) h = std::max(h, level);
  }
  return heights;
}

}  // namespace hfe::terrain
