// The agreement tests' ray sets, deterministic in (heightfield, count, seed). hf_bench has its own sets for
// timing (src/bench/rays.h); both are built from util/ray_sampling.h.
#pragma once
#include "support/tracing.h"

#include <hfembree/hfembree.h>

#include <array>
#include <cstdint>
#include <vector>

namespace hfe::test {

// Low oblique pinhole camera from outside the box, looking at its centre.
std::vector<Ray> cameraRays(const Heightfield& hf, int count, uint64_t seed);
// Perspective from high above, looking down.
std::vector<Ray> topDownRays(const Heightfield& hf, int count, uint64_t seed);
// 1-3 degrees above the horizon, from outside the box towards points inside it.
std::vector<Ray> grazingRays(const Heightfield& hf, int count, uint64_t seed);
// Origins in twice the box, directions uniform on the sphere, lengths from 0.1 to 10.
std::vector<Ray> randomRays(const Heightfield& hf, int count, uint64_t seed);
// One or two direction components exactly +0 or -0.
std::vector<Ray> axisParallelRays(const Heightfield& hf, int count, uint64_t seed);
// Straight down and straight up (dir = (+-0, +-0, +-1)).
std::vector<Ray> verticalRays(const Heightfield& hf, int count, uint64_t seed);
// Aimed exactly at sample positions (the float vertex minus the float origin).
std::vector<Ray> vertexRays(const Heightfield& hf, int count, uint64_t seed);
// Projections along the grid lines x = x_i or y = y_j (origin on the line, that component of dir +-0).
std::vector<Ray> gridLineRays(const Heightfield& hf, int count, uint64_t seed);
// Origins inside the box, above and below the surface, random directions.
std::vector<Ray> insideRays(const Heightfield& hf, int count, uint64_t seed);
// Origins strictly below the surface, directions mostly upwards.
std::vector<Ray> belowSurfaceRays(const Heightfield& hf, int count, uint64_t seed);
// Random and camera rays with tnear > 0 and a finite tfar, so that segments end before and after hits.
std::vector<Ray> segmentRays(const Heightfield& hf, int count, uint64_t seed);
// From the triangle scene's hits of the given rays towards a point light (one per hit); tnear > 0 keeps
// the ray off its own surface, tfar stops it short of the light.
std::vector<Ray> shadowRays(RTCScene bvhScene, const std::vector<Ray>& primary, const Vec3& light);

// The rays mapped by a 3x4 column-major affine matrix (origin as a point, direction as a vector).
std::vector<Ray> transformRays(const std::vector<Ray>& rays, const std::array<float, 12>& m);

}  // namespace hfe::test
