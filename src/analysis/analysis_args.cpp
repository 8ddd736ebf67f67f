#include "analysis/analysis_args.h"

#include <cstdio>

namespace hfe::analysis::detail {

std::string describe(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

void checkOptions(const char* function, const HorizonOptions& options) {
  if (!std::isfinite(options.observerHeight))
    throw Error(std::string(function) + ": observerHeight must be finite, got " + describe(options.observerHeight));
  if (!(options.maxDistance > 0))
    throw Error(std::string(function) + ": maxDistance must be > 0, got " + describe(options.maxDistance));
  if (!(options.accuracy >= 0 && options.accuracy <= kMaxAccuracy))
    throw Error(std::string(function) + ": accuracy must be in [0, " + describe(kMaxAccuracy) + "] radians, got " +
                describe(options.accuracy));
}

SampleWindow sampleWindow(const char* function, const Heightfield& hf, const SampleWindow& w) {
  if (w.nx == 0 && w.ny == 0 && w.i0 == 0 && w.j0 == 0) return {0, 0, hf.nx(), hf.ny()};
  if (w.nx == 0 || w.ny == 0 || uint64_t(w.i0) + w.nx > hf.nx() || uint64_t(w.j0) + w.ny > hf.ny())
    throw Error(std::string(function) + ": samples window of " + std::to_string(w.nx) + " x " + std::to_string(w.ny) +
                " from (" + std::to_string(w.i0) + ", " + std::to_string(w.j0) + ") is not inside the " +
                std::to_string(hf.nx()) + " x " + std::to_string(hf.ny()) + " grid");
  return w;
}

std::vector<Direction> directions(const char* function, const std::vector<double>& azimuths) {
  if (azimuths.empty()) throw Error(std::string(function) + ": azimuths must not be empty");
  std::vector<Direction> dirs;
  for (size_t k = 0; k < azimuths.size(); ++k) {
    const double a = azimuths[k];
    if (!std::isfinite(a))
      throw Error(std::string(function) + ": azimuths[" + std::to_string(k) + "] must be finite, got " + describe(a));
    dirs.push_back({a, axisSnapped(std::sin(a)), axisSnapped(std::cos(a))});
  }
  return dirs;
}

Point2 cellPoint(const char* function, const Heightfield& hf, const Point2& point, size_t k) {
  const Placement& p = hf.placement();
  const Point2 c{(point.x - p.x0) / p.dx, (point.y - p.y0) / p.dy};
  if (!(c.x >= 0 && c.x <= hf.nx() - 1.0 && c.y >= 0 && c.y <= hf.ny() - 1.0))
    throw Error(std::string(function) + ": points[" + std::to_string(k) + "] = (" + describe(point.x) + ", " +
                describe(point.y) + ") is not inside the grid, [" + describe(p.x0) + ", " +
                describe(p.x0 + (hf.nx() - 1.0) * p.dx) + "] x [" + describe(p.y0) + ", " +
                describe(p.y0 + (hf.ny() - 1.0) * p.dy) + "]");
  return c;
}

}  // namespace hfe::analysis::detail
