// Renders the image in 16x16 tiles in parallel with TBB, in the caller's task arena (so the caller
// picks the thread count). Every pixel's samples and sums depend only on its position: the image is the
// same for any thread count and tile order.
#pragma once

#include "render/film.h"
#include "render/render_scene.h"

#include <cstdint>
#include <functional>

namespace hfe::render {

struct RenderSettings {
  int samplesPerPixel = 0;  // 0: the scene's sampler
  // Called as tiles finish, with (tiles done, tiles in all), from whichever thread finished one.
  std::function<void(int, int)> progress;
};

struct RenderResult {
  Image image;
  uint64_t rays = 0;  // camera, shadow and reflection rays traced
};

RenderResult renderImage(const RenderScene& scene, const RenderSettings& settings);

}  // namespace hfe::render
