// pbrt-v2's delta lights: point (I / r^2), spot (I / r^2 with pbrt-v2's quartic cone falloff) and
// distant (radiance L from one direction).
#pragma once

#include "render/scene.h"

#include <limits>

namespace hfe::render {

struct LightSample {
  Vec3f wi;  // unit direction from the point towards the light
  Rgb li;    // incident radiance (black: nothing arrives)
  // The shadow ray, as pbrt-v2's VisibilityTester: origin p, direction shadowDir, t in (eps, tFar).
  // For point and spot lights shadowDir = lightPos - p and tFar = 1, so its near end scales with distance.
  Vec3f shadowDir;
  float tFar = std::numeric_limits<float>::infinity();
};

LightSample sampleLight(const LightDesc& light, Vec3f p);

}  // namespace hfe::render
