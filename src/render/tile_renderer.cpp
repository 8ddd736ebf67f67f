#include "render/tile_renderer.h"

#include "render/camera.h"
#include "render/integrator.h"
#include "render/sampler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <limits>

namespace hfe::render {

namespace {

constexpr int kTileSize = 16;

}  // namespace

RenderResult renderImage(const RenderScene& scene, const RenderSettings& settings) {
  const SceneDesc& desc = scene.desc();
  const int w = desc.film.xResolution, h = desc.film.yResolution;
  int sx = desc.sampler.xSamples, sy = desc.sampler.ySamples;
  bool jitter = desc.sampler.jitter;
  if (settings.samplesPerPixel > 0) {
    stratify(settings.samplesPerPixel, &sx, &sy);
    jitter = true;
  }
  const PixelSampler sampler(sx, sy, jitter);
  const Camera camera(desc.camera, w, h);
  const DirectLighting integrator(scene, desc.maxDepth);

  RenderResult result;
  result.image = {w, h, std::vector<Rgb>(size_t(w) * size_t(h))};
  const int tilesX = (w + kTileSize - 1) / kTileSize, tilesY = (h + kTileSize - 1) / kTileSize;
  const int tiles = tilesX * tilesY;
  std::atomic<uint64_t> rays{0};
  std::atomic<int> done{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
    std::vector<PixelSample> samples;
    for (int tile = range.begin(); tile < range.end(); ++tile) {
      const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
      uint64_t tileRays = 0;
      for (int y = y0; y < std::min(y0 + kTileSize, h); ++y)
        for (int x = x0; x < std::min(x0 + kTileSize, w); ++x) {
          sampler.pixelSamples(uint64_t(y) * uint64_t(w) + uint64_t(x), &samples);
          Rgb sum;
          for (const PixelSample& s : samples) {
            Ray ray;
            camera.generateRay(float(x) + s.x, float(y) + s.y, &ray.org, &ray.dir);
            ray.tNear = 0;
            ray.tFar = std::numeric_limits<float>::infinity();
            sum += integrator.li(ray, 0, &tileRays);
          }
          result.image.at(x, y) = sum / float(samples.size());
        }
      rays += tileRays;
      const int d = ++done;
      if (settings.progress) settings.progress(d, tiles);
    }
  });
  result.rays = rays.load();
  return result;
}

}  // namespace hfe::render
