// For comparison only (hf_bench --horizon, the tests): the horizon as HORAYZON finds it, by bisection on
// the elevation angle with occlusion rays through an Embree scene of the surface, either hfembree's
// heightfield geometry or Embree's triangle mesh of the same triangles. Not part of the public API.
#pragma once

#include <hfembree/analysis.h>

#include <vector>

namespace hfe::analysis::detail {

enum class OcclusionScene { Heightfield, TriangleMesh };

// How the elevation angle is searched (HORAYZON's "binary search" and "guess from the previous azimuth").
enum class ElevationSearch {
  Bisection,  // from [-pi/2, pi/2], halving until at most 2 x accuracy wide
  // The first azimuth by bisection; each next one from just below the previous azimuth's horizon, in
  // steps of 2 x accuracy up (while occluded) or down (while not) until the occlusion changes.
  FromPreviousAzimuth
};

struct BisectionResult {
  std::vector<float> angles;  // out[p * azimuths + k], as horizon()
  uint64_t rays = 0;          // occlusion rays traced
  size_t libraryBytes = 0;    // hfembree's own for the heightfield geometry (Embree's are the device's)
};

// From points in cell units (X = (x - x0) / dx, Y = (y - y0) / dy) at the observer's height above the
// surface, for each azimuth (in the order given): the middle of an interval at most 2 * accuracy wide whose
// lower end's ray is occluded (the horizon is above it) and whose upper end's is not, found by `search`. Rays reach
// maxDistance horizontally (a ray of elevation e, maxDistance / cos e). The scene is built on `device`.
BisectionResult horizonByBisection(RTCDevice device, const Heightfield& hf, OcclusionScene scene,
                                   const std::vector<double>& azimuths, const std::vector<Point2>& cellPoints,
                                   const HorizonOptions& options, double accuracy,
                                   ElevationSearch search = ElevationSearch::Bisection);

}  // namespace hfe::analysis::detail
