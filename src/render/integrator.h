// pbrt-v2's directlighting integrator (strategy "all"): at each hit, the light of every light through a
// shadow ray, plus perfect specular reflection while depth + 1 < maxDepth. Rays that leave the scene
// bring nothing back (the scenes have no infinite lights).
#pragma once

#include "render/render_scene.h"

#include <cstdint>

namespace hfe::render {

class DirectLighting {
 public:
  DirectLighting(const RenderScene& scene, int maxDepth) : scene_(scene), maxDepth_(maxDepth) {}
  // Radiance along a ray; *rays counts every ray traced for it (camera, shadow, reflection).
  Rgb li(const Ray& ray, int depth, uint64_t* rays) const;

 private:
  const RenderScene& scene_;
  int maxDepth_;
};

}  // namespace hfe::render
