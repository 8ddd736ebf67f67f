// What the analyses share besides the walk: their arguments' checks, each error naming the function and
// the argument, and the azimuths as directions.
#pragma once

#include <hfembree/analysis.h>

#include <cmath>
#include <string>
#include <vector>

namespace hfe::analysis::detail {

std::string describe(double v);

// HorizonOptions::accuracy's largest, radians (5.7 degrees).
constexpr double kMaxAccuracy = 0.1;
void checkOptions(const char* function, const HorizonOptions& options);

// A window of samples checked against the grid; the whole grid for the default.
SampleWindow sampleWindow(const char* function, const Heightfield& hf, const SampleWindow& window);

// sin(pi) is 1.2e-16 in double, not 0: a sine or cosine that small is taken as 0, so that an azimuth of
// k pi/2 looks exactly along an axis (and along a grid's edge from a point on it).
inline double axisSnapped(double v) { return std::abs(v) < 1e-15 ? 0.0 : v; }

struct Direction {
  double azimuth, sin, cos;
};
// Finite azimuths, at least one.
std::vector<Direction> directions(const char* function, const std::vector<double>& azimuths);

// points[k] in cell units (X = (x - x0) / dx, Y = (y - y0) / dy), checked to be inside the grid.
Point2 cellPoint(const char* function, const Heightfield& hf, const Point2& point, size_t k);

// The elevation angle of a tangent from HorizonWalker::maxTangent (-inf: no terrain, -pi/2).
inline float elevation(double tangent) { return float(std::atan(tangent)); }

}  // namespace hfe::analysis::detail
