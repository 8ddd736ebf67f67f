// The exact horizon by brute force, in double: along one azimuth the surface is piecewise linear, so the
// largest tangent of the elevation angle is reached where the line crosses a grid line (X = i, Y = j) or a
// cell's diagonal (X - Y = k), or where its reach ends. Every such crossing is enumerated and the surface
// there found as the plane of its triangle (intersectPlane of a vertical ray), in cell units: samples at
// integer (X, Y), as <hfembree/analysis.h> places them.
#pragma once

#include <hfembree/hfembree.h>

#include "support/brute_force.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfe::test {

// The surface at (X, Y) in cell units, inside the grid, from the plane of the triangle there.
inline double cellSurface(const Heightfield& hf, double X, double Y) {
  const uint32_t i = std::min(uint32_t(std::max(X, 0.0)), hf.nx() - 2);
  const uint32_t j = std::min(uint32_t(std::max(Y, 0.0)), hf.ny() - 2);
  const auto v = [&](uint32_t a, uint32_t b) { return DVec{double(a), double(b), double(hf.height(a, b))}; };
  const bool below = X - i >= Y - j;  // pbrt's split: below the diagonal from (i, j) to (i+1, j+1)
  const std::array<DVec, 3> tri = below ? std::array<DVec, 3>{v(i, j), v(i + 1, j), v(i + 1, j + 1)}
                                        : std::array<DVec, 3>{v(i, j), v(i + 1, j + 1), v(i, j + 1)};
  const DRay down{{X, Y, 0}, {0, 0, -1}, -1e300, 1e300};
  return -intersectPlane(tri, down).t;
}

// The largest (z - z0) / s over surface points at horizontal distances 0 < s <= maxDistance (metres) from
// (X, Y) along azimuth a; -inf if none.
inline double exactMaxTangent(const Heightfield& hf, double X, double Y, double z0, double azimuth,
                              double maxDistance = std::numeric_limits<double>::infinity()) {
  const Placement& p = hf.placement();
  // The convention of <hfembree/analysis.h>: k pi/2 is exactly an axis.
  const auto snapped = [](double v) { return std::abs(v) < 1e-15 ? 0.0 : v; };
  const double ux = snapped(std::sin(azimuth)) / p.dx, uy = snapped(std::cos(azimuth)) / p.dy;
  const double cx = hf.nx() - 1.0, cy = hf.ny() - 1.0;
  double best = -std::numeric_limits<double>::infinity();
  const auto at = [&](double s) {
    if (!(s > 0 && s <= maxDistance)) return;
    const double x = X + s * ux, y = Y + s * uy, slack = 1e-12 * (1 + std::max(cx, cy));
    if (x < -slack || x > cx + slack || y < -slack || y > cy + slack) return;
    const double z = cellSurface(hf, std::clamp(x, 0.0, cx), std::clamp(y, 0.0, cy));
    best = std::max(best, (z - z0) / s);
  };
  if (ux != 0)
    for (uint32_t i = 0; i < hf.nx(); ++i) at((i - X) / ux);
  if (uy != 0)
    for (uint32_t j = 0; j < hf.ny(); ++j) at((j - Y) / uy);
  if (ux != uy)
    for (int64_t k = -int64_t(hf.ny() - 1); k <= int64_t(hf.nx() - 1); ++k) at((k - (X - Y)) / (ux - uy));
  if (std::isfinite(maxDistance)) at(maxDistance);
  return best;
}

}  // namespace hfe::test
