// Heightfield: validation, bounds and texture coordinates of the sampled terrain.
#include <hfembree/hfembree.h>

#include "core/large_array.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace hfe {
namespace {

std::string describeFloat(float f) {
  std::ostringstream s;
  s << f;
  return s.str();
}

void validateGrid(uint32_t nx, uint32_t ny, const void* heights, const Placement& p) {
  if (nx < 2 || ny < 2)
    throw Error("heightfield needs at least 2x2 samples, got nx=" + std::to_string(nx) + " ny=" + std::to_string(ny));
  if (nx > kMaxSide || ny > kMaxSide)
    throw Error("heightfield side too large: nx=" + std::to_string(nx) + " ny=" + std::to_string(ny) + " (at most " +
                std::to_string(kMaxSide) + " samples a side)");
  if (uint64_t(nx) * ny > kMaxSamples)
    throw Error("heightfield too large: nx*ny=" + std::to_string(uint64_t(nx) * ny) + " samples (at most " +
                std::to_string(kMaxSamples) + ")");
  if (!heights) throw Error("heightfield heights pointer is null");
  if (!std::isfinite(p.dx) || !(p.dx > 0))
    throw Error("heightfield spacing dx must be finite and > 0, got " + describeFloat(p.dx));
  if (!std::isfinite(p.dy) || !(p.dy > 0))
    throw Error("heightfield spacing dy must be finite and > 0, got " + describeFloat(p.dy));
  if (!std::isfinite(p.x0) || !std::isfinite(p.y0))
    throw Error("heightfield origin must be finite, got x0=" + describeFloat(p.x0) + " y0=" + describeFloat(p.y0));
  // The far corner must be finite too, and distinct from the origin, or the cells collapse.
  const float x1 = p.x0 + float(nx - 1) * p.dx, y1 = p.y0 + float(ny - 1) * p.dy;
  if (!std::isfinite(x1) || !std::isfinite(y1))
    throw Error("heightfield extent overflows float: far corner (" + describeFloat(x1) + ", " + describeFloat(y1) +
                ")");
  for (const float c : {p.x0, x1, p.y0, y1})
    if (!(std::fabs(c) <= kMaxCoordinate))
      throw Error("heightfield placement reaches " + describeFloat(c) + ", past +-" + describeFloat(kMaxCoordinate) +
                  " (hfe::kMaxCoordinate: past it the triangle test overflows float)");
  // Neighbouring vertices must differ, or cells have zero width and the walk cannot advance.
  if (!(p.x0 + p.dx > p.x0) || !(x1 - p.dx < x1) || !(p.y0 + p.dy > p.y0) || !(y1 - p.dy < y1))
    throw Error("heightfield spacing below float resolution at this placement: dx=" + describeFloat(p.dx) +
                " dy=" + describeFloat(p.dy) + " at x0=" + describeFloat(p.x0) + " y0=" + describeFloat(p.y0));
}

Placement unitSquare(uint32_t nx, uint32_t ny) {
  Placement p;
  p.dx = nx >= 2 ? 1.0f / float(nx - 1) : 1.0f;
  p.dy = ny >= 2 ? 1.0f / float(ny - 1) : 1.0f;
  return p;
}

}  // namespace

Heightfield::Heightfield(uint32_t nx, uint32_t ny, const float* heights)
    : Heightfield(nx, ny, heights, unitSquare(nx, ny)) {}

Heightfield::Heightfield(uint32_t nx, uint32_t ny, const float* heights, const Placement& placement)
    : nx_(nx), ny_(ny), placement_(placement) {
  validateGrid(nx, ny, heights, placement);
  const size_t n = size_t(nx) * ny;
  std::shared_ptr<float[]> copy = detail::newLargeArray<float>(n);
  float lo = heights[0], hi = heights[0];
  for (size_t k = 0; k < n; ++k) {
    const float h = heights[k];
    if (!std::isfinite(h))
      throw Error("heightfield sample (" + std::to_string(k % nx) + ", " + std::to_string(k / nx) +
                  ") is not finite: " + describeFloat(h));
    if (!(std::fabs(h) <= kMaxCoordinate))
      throw Error("heightfield sample (" + std::to_string(k % nx) + ", " + std::to_string(k / nx) + ") is " +
                  describeFloat(h) + ", past +-" + describeFloat(kMaxCoordinate) +
                  " (hfe::kMaxCoordinate: past it the triangle test overflows float)");
    copy[k] = h;
    // Finite here, so plain compares (single instructions) do what std::fmin/fmax (library calls) would.
    lo = h < lo ? h : lo;
    hi = h > hi ? h : hi;
  }
  heights_ = std::move(copy);
  zmin_ = lo;
  zmax_ = hi;
}

Heightfield::Heightfield(uint32_t nx, uint32_t ny, const uint16_t* samples, const Quantization& quantization)
    : Heightfield(nx, ny, samples, quantization, unitSquare(nx, ny)) {}

Heightfield::Heightfield(uint32_t nx, uint32_t ny, const uint16_t* samples, const Quantization& q,
                         const Placement& placement)
    : nx_(nx), ny_(ny), placement_(placement), quantization_(q) {
  validateGrid(nx, ny, samples, placement);
  if (!std::isfinite(q.offset) || !std::isfinite(q.scale) || !(q.scale > 0))
    throw Error("heightfield quantization needs a finite offset and a finite scale > 0, got offset=" +
                describeFloat(q.offset) + " scale=" + describeFloat(q.scale));
  if (!std::isfinite(q.offset + q.scale * 65535.0f))
    throw Error("heightfield quantization overflows float: offset=" + describeFloat(q.offset) +
                " + scale=" + describeFloat(q.scale) + " * 65535");
  const size_t n = size_t(nx) * ny;
  std::shared_ptr<uint16_t[]> copy = detail::newLargeArray<uint16_t>(n);
  uint16_t lo = samples[0], hi = samples[0];
  for (size_t k = 0; k < n; ++k) {
    copy[k] = samples[k];
    lo = std::min(lo, samples[k]);
    hi = std::max(hi, samples[k]);
  }
  samples16_ = std::move(copy);
  // The decoding is monotonic in q (scale > 0, both roundings monotonic).
  zmin_ = q.offset + q.scale * float(lo);
  zmax_ = q.offset + q.scale * float(hi);
  for (const float z : {zmin_, zmax_})
    if (!(std::fabs(z) <= kMaxCoordinate))
      throw Error("heightfield 16-bit heights reach " + describeFloat(z) + " (offset=" + describeFloat(q.offset) +
                  " scale=" + describeFloat(q.scale) + "), past +-" + describeFloat(kMaxCoordinate) +
                  " (hfe::kMaxCoordinate: past it the triangle test overflows float)");
}

// The one place a 16-bit sample becomes a height (traversal.h's Uint16Samples is the same expression,
// also compiled with -ffp-contract=off).
float Heightfield::decodedHeight(size_t k) const {
  return quantization_.offset + quantization_.scale * float(samples16_[k]);
}

Heightfield quantizeHeights(const Heightfield& hf, const Quantization& q) {
  if (hf.isQuantized() && hf.quantization().offset == q.offset && hf.quantization().scale == q.scale) return hf;
  const uint32_t nx = hf.nx(), ny = hf.ny();
  std::vector<uint16_t> samples(hf.sampleCount());
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      const float h = hf.height(i, j);
      const double n = std::nearbyint((double(h) - double(q.offset)) / double(q.scale));
      const bool inRange = n >= 0 && n <= 65535;
      if (!inRange || q.offset + q.scale * float(n) != h)
        throw Error("heightfield sample (" + std::to_string(i) + ", " + std::to_string(j) + ") = " + describeFloat(h) +
                    " is not offset + scale * n for an integer n in [0, 65535] (offset=" + describeFloat(q.offset) +
                    ", scale=" + describeFloat(q.scale) + ")");
      samples[size_t(j) * nx + i] = uint16_t(n);
    }
  return Heightfield(nx, ny, samples.data(), q, hf.placement());
}

Heightfield quantizeHeightsLossy(const Heightfield& hf, float* maxError) {
  const uint32_t nx = hf.nx(), ny = hf.ny();
  Quantization q{hf.minHeight(), 1.0f};
  const float span = float((double(hf.maxHeight()) - double(hf.minHeight())) / 65535.0);
  if (span > 0) q.scale = span;
  std::vector<uint16_t> samples(hf.sampleCount());
  double worst = 0;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      const float h = hf.height(i, j);
      const double n = std::clamp(std::nearbyint((double(h) - double(q.offset)) / double(q.scale)), 0.0, 65535.0);
      // Rounding of offset + scale * n may make a neighbour of n the nearer; take the best of the three.
      uint16_t best = uint16_t(n);
      double bestError = std::fabs(double(q.offset + q.scale * float(best)) - h);
      for (const double m : {n - 1, n + 1}) {
        if (m < 0 || m > 65535) continue;
        const double e = std::fabs(double(q.offset + q.scale * float(m)) - h);
        if (e < bestError) best = uint16_t(m), bestError = e;
      }
      samples[size_t(j) * nx + i] = best;
      worst = std::max(worst, bestError);
    }
  if (maxError) *maxError = float(worst);
  return Heightfield(nx, ny, samples.data(), q, hf.placement());
}

// The one place a vertex position is computed (the DDA's grid lines use the same expression, in dda.h,
// also compiled with -ffp-contract=off).
Vec3 Heightfield::vertex(uint32_t i, uint32_t j) const {
  return {placement_.x0 + float(i) * placement_.dx, placement_.y0 + float(j) * placement_.dy, height(i, j)};
}

Bounds Heightfield::bounds() const {
  const Vec3 a = vertex(0, 0), b = vertex(nx_ - 1, ny_ - 1);
  return {{a.x, a.y, zmin_}, {b.x, b.y, zmax_}};
}

void Heightfield::textureCoords(unsigned primID, float u, float v, float* s, float* t) const {
  const CellTriangle c = cellOfPrimitive(*this, primID);
  // Grid coordinates of the triangle's second and third vertices relative to v(i,j):
  // k=0: (1,0), (1,1); k=1: (1,1), (0,1).
  const float gx = c.k == 0 ? u + v : u;
  const float gy = c.k == 0 ? v : u + v;
  *s = (float(c.i) + gx) / float(nx_ - 1);
  *t = (float(c.j) + gy) / float(ny_ - 1);
}

}  // namespace hfe
