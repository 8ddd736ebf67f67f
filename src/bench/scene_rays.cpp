#include "bench/scene_rays.h"

#include "render/camera.h"
#include "render/scene_parser.h"
#include "util/rng.h"

#include <cmath>

namespace hfe::bench {

SceneTerrain sceneCameraRays(const std::string& file, const std::vector<std::filesystem::path>& searchDirs,
                             size_t count, uint64_t seed) {
  const render::SceneDesc scene = render::parseScene(file, searchDirs);
  const render::ShapeDesc* largest = nullptr;
  for (const render::ShapeDesc& s : scene.shapes)
    if (s.kind == render::ShapeKind::Heightfield &&
        (!largest || s.heightfield->sampleCount() > largest->heightfield->sampleCount()))
      largest = &s;
  if (!largest) throw Error(file + ": the scene has no heightfield to measure");
  if (!largest->objectToWorld.invertible()) throw Error(largest->location.str() + ": transform is not invertible");
  const render::Transform worldToObject = largest->objectToWorld.inverse();

  const int w = scene.film.xResolution, h = scene.film.yResolution;
  const render::Camera camera(scene.camera, w, h);
  // A grid of gx x gy raster cells with the film's aspect, one jittered ray in each.
  const double cells = double(count);
  const int gx = std::max(1, int(std::lround(std::sqrt(cells * w / h)))), gy = std::max(1, int(cells / gx));
  util::SplitMix64 rng(seed * util::kSplitMix64Gamma + 1);
  SceneTerrain out;
  out.camera.name = "scene";
  out.camera.rays.reserve(size_t(gx) * gy);
  for (int y = 0; y < gy; ++y)
    for (int x = 0; x < gx; ++x) {
      render::Vec3f o, d;
      camera.generateRay(float((x + rng.uniform()) * w / gx), float((y + rng.uniform()) * h / gy), &o, &d);
      const render::Vec3f oo = worldToObject.point(o), od = worldToObject.vector(d);
      out.camera.rays.push_back({{oo.x, oo.y, oo.z}, 0.0f, {od.x, od.y, od.z}, __builtin_inff()});
    }
  out.terrain.name = std::filesystem::path(file).stem().string();
  out.terrain.description = file + ": the largest heightfield (" + largest->location.str() +
                            "), in its object space, with the scene camera's rays";
  const Heightfield& hf = *largest->heightfield;
  if (!hf.isQuantized()) {
    out.terrain.hf = std::make_unique<Heightfield>(hf);
    return out;
  }
  // A 16-bit heightfield (a DEM file): the float terrain of its heights, exactly, and its quantization.
  std::vector<float> heights(hf.sampleCount());
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i) heights[size_t(j) * hf.nx() + i] = hf.height(i, j);
  out.terrain.hf = std::make_unique<Heightfield>(hf.nx(), hf.ny(), heights.data(), hf.placement());
  out.terrain.quantization = hf.quantization();
  return out;
}

}  // namespace hfe::bench
