#include "bench/rays.h"

#include "util/ray_sampling.h"
#include "util/rng.h"

#include <algorithm>
#include <cmath>

namespace hfe::bench {
namespace {

using util::kPi;
using util::SplitMix64;
using util::toDouble;
using util::Vec3d;

Ray makeRay(Vec3d org, Vec3d dir, float tfar = __builtin_inff()) {
  return {{float(org.x), float(org.y), float(org.z)}, 0.0f, {float(dir.x), float(dir.y), float(dir.z)}, tfar};
}

// The frame all ray sets are placed in: the field's box, its larger horizontal side and its relief.
struct Frame {
  Bounds box;
  double ext, relief, cx, cy, zmid;
  explicit Frame(const Heightfield& hf) : box(hf.bounds()) {
    ext = std::max(box.upper.x - box.lower.x, box.upper.y - box.lower.y);
    relief = std::max(double(box.upper.z - box.lower.z), 1e-3 * ext);  // flat fields still get a scale
    cx = 0.5 * (box.lower.x + box.upper.x);
    cy = 0.5 * (box.lower.y + box.upper.y);
    zmid = 0.5 * (box.lower.z + box.upper.z);
  }
};

// The highest of the four samples around (x, y): a point above it lies above the surface there.
double cellTop(const Heightfield& hf, double x, double y) {
  const Placement& p = hf.placement();
  const auto cellIndex = [](double f, uint32_t n) { return uint32_t(std::clamp(std::floor(f), 0.0, double(n - 2))); };
  const uint32_t i = cellIndex((x - p.x0) / p.dx, hf.nx()), j = cellIndex((y - p.y0) / p.dy, hf.ny());
  return std::max({hf.height(i, j), hf.height(i + 1, j), hf.height(i, j + 1), hf.height(i + 1, j + 1)});
}

// A point uniform over the field's box, at the height of the highest sample around it.
Vec3d pointOnTop(const Heightfield& hf, const Frame& fr, SplitMix64& rng) {
  const double x = fr.box.lower.x + rng.uniform() * (fr.box.upper.x - fr.box.lower.x);
  const double y = fr.box.lower.y + rng.uniform() * (fr.box.upper.y - fr.box.lower.y);
  return {x, y, cellTop(hf, x, y)};
}

// `count` rays from points uniform over the field, on top of the surface there (pointOnTop): ray(frame, rng,
// origin) raises each origin and aims it, drawing from the set's own random numbers.
template <class MakeRay>
RaySet fromAboveSurface(const char* name, const Heightfield& hf, size_t count, uint64_t seed, MakeRay ray) {
  const Frame fr(hf);
  SplitMix64 rng(seed);
  RaySet set{name, false, {}};
  set.rays.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const Vec3d origin = pointOnTop(hf, fr, rng);
    set.rays.push_back(ray(fr, rng, origin));
  }
  return set;
}

// A pinhole camera's rays in scanline order (coherent, as a renderer traces them), one jittered ray per
// pixel of a width x height image with the given aspect, width*height close to count.
RaySet pinhole(const char* name, Vec3d eye, Vec3d target, Vec3d upHint, double fovDegrees, double aspect, size_t count,
               uint64_t seed) {
  const size_t width = std::max<size_t>(1, size_t(std::lround(std::sqrt(double(count) * aspect))));
  const size_t height = std::max<size_t>(1, count / width);
  const util::PinholeBasis camera(eye, target, upHint, fovDegrees);
  SplitMix64 rng(seed);
  RaySet set{name, false, {}};
  set.rays.reserve(width * height);
  for (size_t py = 0; py < height; ++py)
    for (size_t px = 0; px < width; ++px) {
      const double sx = (2 * (px + rng.uniform()) / width - 1) * camera.tanHalf;
      const double sy = (1 - 2 * (py + rng.uniform()) / height) * camera.tanHalf / aspect;
      set.rays.push_back(makeRay(eye, normalize(camera.direction(sx, sy))));
    }
  return set;
}

}  // namespace

RaySet cameraRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  // Just outside the south edge, a tenth of the field above its top, looking about 14 degrees down.
  const Vec3d eye{fr.cx, fr.box.lower.y - 0.1 * fr.ext, fr.box.upper.z + 0.1 * fr.ext};
  const Vec3d target{fr.cx, fr.box.lower.y + 0.5 * fr.ext, fr.zmid};
  return pinhole("camera", eye, target, {0, 0, 1}, 50, 4.0 / 3.0, count, seed);
}

RaySet topdownRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  const Vec3d eye{fr.cx, fr.cy, fr.box.upper.z + 1.5 * fr.ext};
  return pinhole("topdown", eye, {fr.cx, fr.cy, fr.zmid}, {0, 1, 0}, 40, 1.0, count, seed);
}

RaySet grazingRays(const Heightfield& hf, size_t count, uint64_t seed) {
  return fromAboveSurface("grazing", hf, count, seed, [](const Frame& fr, SplitMix64& rng, Vec3d origin) {
    origin.z += 1e-3 * fr.relief;
    const double elevation = (1 + 2 * rng.uniform()) * kPi / 180, azimuth = 2 * kPi * rng.uniform();
    return makeRay(origin, util::elevationAzimuth(elevation, azimuth));
  });
}

RaySet randomRays(const Heightfield& hf, size_t count, uint64_t seed) {
  return fromAboveSurface("random", hf, count, seed, [](const Frame& fr, SplitMix64& rng, Vec3d origin) {
    origin.z += rng.uniform() * fr.relief;
    const double u1 = rng.uniform();
    return makeRay(origin, util::uniformSphere(u1, rng.uniform()));
  });
}

Vec3 shadowLight(const Heightfield& hf) {
  const Frame fr(hf);
  // West of the field and well above it: a low sun that casts long shadows across the terrain.
  return {float(fr.box.lower.x - 0.3 * fr.ext), float(fr.cy + 0.2 * fr.ext), float(fr.box.upper.z + 0.4 * fr.ext)};
}

RaySet shadowRays(const Heightfield& hf, const RaySet& camera, const std::vector<Hit>& cameraHits, float surfaceSlack) {
  const Vec3d light = toDouble(shadowLight(hf));
  RaySet set{"shadow", true, {}};
  for (size_t n = 0; n < camera.rays.size(); ++n) {
    const Hit& h = cameraHits[n];
    if (!h.hit()) continue;
    const Ray& r = camera.rays[n];
    const Vec3d o{r.org[0], r.org[1], r.org[2]}, d{r.dir[0], r.dir[1], r.dir[2]};
    const CellTriangle c = cellOfPrimitive(hf, h.primID);
    const Vec3d v0 = toDouble(hf.vertex(c.i, c.j));
    const Vec3d v1 = toDouble(c.k == 0 ? hf.vertex(c.i + 1, c.j) : hf.vertex(c.i + 1, c.j + 1));
    const Vec3d v2 = toDouble(c.k == 0 ? hf.vertex(c.i + 1, c.j + 1) : hf.vertex(c.i, c.j + 1));
    // The hit's barycentrics on its pbrt triangle, from t: the reference may be the grid geometry, whose
    // u, v are the tile's. The triangle is a graph over (x, y), so its 2x2 system in x and y gives them.
    const Vec3d e1 = v1 - v0, e2 = v2 - v0, q = o + double(h.t) * d - v0;
    const double det = e1.x * e2.y - e1.y * e2.x;
    const double b1 = std::clamp((q.x * e2.y - q.y * e2.x) / det, 0.0, 1.0);
    const double b2 = std::clamp((e1.x * q.y - e1.y * q.x) / det, 0.0, 1.0 - b1);
    // Off the surface towards the light past the hit point's rounding error (hfe::offsetRayOrigin), so the
    // ray cannot hit its own triangle, and past surfaceSlack in height, so that it leaves a surface that
    // far off too: moved along the normal by |n_z| * slack, a point rises by slack above the plane. It then
    // reaches the light at t = 1.
    HitPoint p = hitPoint(hf, h.primID, float(b1), float(b2));
    p.error.z += surfaceSlack;
    const Vec3 origin = offsetRayOrigin(p, util::toFloat(cross(e1, e2)), util::toFloat(light - toDouble(p.p)));
    set.rays.push_back(makeRay(toDouble(origin), light - toDouble(origin), 1.0f));
  }
  return set;
}

}  // namespace hfe::bench
