// For comparison only (hf_bench --horizon, the tests): the horizon as HORAYZON finds it, by bisection on
// the elevation angle with occlusion rays through an Embree scene of the surface, either hfembree's
// heightfield geometry or Embree's triangle mesh of the same triangles. Not part of the public API.
#pragma once

#include <hfembree/analysis.h>

#include <vector>

namespace hfe::analysis::detail {

enum class OcclusionScene { Heightfield, TriangleMesh };

struct BisectionResult {
  std::vector<float> angles;  // out[p * azimuths + k], as horizon()
  uint64_t rays = 0;          // occlusion rays traced
  size_t libraryBytes = 0;    // hfembree's own for the heightfield geometry (Embree's are the device's)
};

// From points in cell units (X = (x - x0) / dx, Y = (y - y0) / dy) at the observer's height above the
// surface, for each azimuth: starting from [-pi/2, pi/2], halve the interval by one occlusion ray at its
// middle (occluded: the horizon is above) until it is at most 2 * accuracy wide; its middle. Rays reach
// maxDistance horizontally (a ray of elevation e, maxDistance / cos e). The scene is built on `device`.
BisectionResult horizonByBisection(RTCDevice device, const Heightfield& hf, OcclusionScene scene,
                                   const std::vector<double>& azimuths, const std::vector<Point2>& cellPoints,
                                   const HorizonOptions& options, double accuracy);

}  // namespace hfe::analysis::detail
