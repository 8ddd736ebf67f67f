#include "render/integrator.h"

#include "render/lights.h"
#include "render/materials.h"

#include <limits>

namespace hfe::render {

Rgb DirectLighting::li(const Ray& ray, int depth, uint64_t* rays) const {
  ++*rays;
  SurfaceHit hit;
  if (!scene_.intersect(ray, &hit)) return {};
  const ShadingPoint& sp = hit.sp;
  const Bsdf bsdf(scene_.desc().materials[size_t(hit.material)], scene_.textures(), sp);
  const Vec3f wo = normalize(-ray.dir);
  Rgb l;
  if (bsdf.hasDiffuseOrGlossy()) {
    for (const LightDesc& light : scene_.desc().lights) {
      const LightSample ls = sampleLight(light, sp.p);
      if (ls.li.isBlack()) continue;
      const Rgb f = bsdf.f(wo, ls.wi);
      if (f.isBlack()) continue;
      ++*rays;
      if (scene_.occluded(scene_.spawnRay(hit, ls.shadowDir, ls.tFar))) continue;
      l += f * ls.li * absDot(ls.wi, sp.ns);
    }
  }
  if (bsdf.hasSpecularReflection() && depth + 1 < maxDepth_) {
    const Vec3f n = bsdf.shadingNormal();
    const Vec3f wi = -wo + 2 * dot(wo, n) * n;
    const Rgb kr = bsdf.specularReflectance();
    if (!kr.isBlack() && absDot(wi, n) != 0)
      l += kr * li(scene_.spawnRay(hit, wi, std::numeric_limits<float>::infinity()), depth + 1, rays);
  }
  return l;
}

}  // namespace hfe::render
