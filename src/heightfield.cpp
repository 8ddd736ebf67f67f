// Heightfield: validation, bounds and texture coordinates of the sampled terrain.
#include <hfembree/hfembree.h>

#include <cmath>
#include <sstream>
#include <string>

namespace hfe {
namespace {

std::string describeFloat(float f) {
  std::ostringstream s;
  s << f;
  return s.str();
}

void validateGrid(uint32_t nx, uint32_t ny, const float* heights, const Placement& p) {
  if (nx < 2 || ny < 2)
    throw Error("heightfield needs at least 2x2 samples, got nx=" + std::to_string(nx) +
                " ny=" + std::to_string(ny));
  if (nx > kMaxSide || ny > kMaxSide)
    throw Error("heightfield side too large: nx=" + std::to_string(nx) + " ny=" + std::to_string(ny) +
                " (at most " + std::to_string(kMaxSide) + " samples a side)");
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
    throw Error("heightfield extent overflows float: far corner (" + describeFloat(x1) + ", " + describeFloat(y1) + ")");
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
  std::shared_ptr<float[]> copy(new float[n]);
  float lo = heights[0], hi = heights[0];
  for (size_t k = 0; k < n; ++k) {
    const float h = heights[k];
    if (!std::isfinite(h))
      throw Error("heightfield sample (" + std::to_string(k % nx) + ", " + std::to_string(k / nx) +
                  ") is not finite: " + describeFloat(h));
    copy[k] = h;
    lo = std::fmin(lo, h);
    hi = std::fmax(hi, h);
  }
  heights_ = std::move(copy);
  zmin_ = lo;
  zmax_ = hi;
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
