#include "render/image_metrics.h"

#include <hfembree/hfembree.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfe::render {

namespace {

void requireSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                std::to_string(b.width) + "x" + std::to_string(b.height));
}

float clamp01(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }

}  // namespace

ImageDifference compareImages(const Image& a, const Image& b, float offThreshold, const std::vector<uint8_t>& mask) {
  requireSameSize(a, b);
  if (!mask.empty() && mask.size() != a.pixels.size()) throw Error("mask size differs from the image size");
  double sumSquared = 0;
  size_t off = 0, n = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    const Rgb& p = a.pixels[i];
    const Rgb& q = b.pixels[i];
    const float d[3] = {clamp01(p.r) - clamp01(q.r), clamp01(p.g) - clamp01(q.g), clamp01(p.b) - clamp01(q.b)};
    float worst = 0;
    for (float c : d) {
      sumSquared += double(c) * c;
      worst = std::max(worst, std::fabs(c));
    }
    off += worst > offThreshold;
    ++n;
  }
  ImageDifference r;
  r.pixels = n;
  if (n == 0) return r;
  const double mse = sumSquared / (3.0 * double(n));
  r.psnr = mse > 0 ? -10.0 * std::log10(mse) : std::numeric_limits<double>::infinity();
  r.fractionOff = double(off) / double(n);
  return r;
}

ImageError imageError(const Image& a, const Image& b) {
  requireSameSize(a, b);
  if (a.pixels.empty()) throw Error("empty image");
  double se = 0, rel = 0, abs = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const float p[3] = {a.pixels[i].r, a.pixels[i].g, a.pixels[i].b};
    const float q[3] = {b.pixels[i].r, b.pixels[i].g, b.pixels[i].b};
    for (int c = 0; c < 3; ++c) {
      const double d = double(p[c]) - double(q[c]);
      se += d * d;
      rel += d * d / (double(q[c]) * q[c] + 0.01);
      abs += std::fabs(d);
    }
  }
  const double n = 3.0 * double(a.pixels.size());
  return {std::sqrt(se / n), rel / n, abs / n};
}

size_t countDifferingPixels(const Image& a, const Image& b) {
  requireSameSize(a, b);
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const Rgb& p = a.pixels[i];
    const Rgb& q = b.pixels[i];
    n += p.r != q.r || p.g != q.g || p.b != q.b;
  }
  return n;
}

}  // namespace hfe::render
