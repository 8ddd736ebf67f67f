#include "rays.h"

#include <algorithm>
#include <cmath>

namespace hfe::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

// splitmix64: a tiny seeded generator whose stream is the same on every platform and standard library.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  uint64_t state_;
};

struct D3 {
  double x, y, z;
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 normalize(D3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }
D3 d3(Vec3 v) { return {v.x, v.y, v.z}; }

Ray makeRay(D3 org, D3 dir, float tfar = __builtin_inff()) {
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
  const auto cellIndex = [](double f, uint32_t n) {
    return uint32_t(std::clamp(std::floor(f), 0.0, double(n - 2)));
  };
  const uint32_t i = cellIndex((x - p.x0) / p.dx, hf.nx()), j = cellIndex((y - p.y0) / p.dy, hf.ny());
  return std::max({hf.height(i, j), hf.height(i + 1, j), hf.height(i, j + 1), hf.height(i + 1, j + 1)});
}

// A pinhole camera's rays in scanline order (coherent, as a renderer traces them), one jittered ray per
// pixel of a width x height image with the given aspect, width*height close to count.
RaySet pinhole(const char* name, D3 eye, D3 target, D3 upHint, double fovDegrees, double aspect,
               size_t count, uint64_t seed) {
  const size_t width = std::max<size_t>(1, size_t(std::lround(std::sqrt(double(count) * aspect))));
  const size_t height = std::max<size_t>(1, count / width);
  const D3 f = normalize(target - eye), r = normalize(cross(f, upHint)), u = cross(r, f);
  const double tanHalf = std::tan(0.5 * fovDegrees * kPi / 180);
  Rng rng(seed);
  RaySet set{name, false, {}};
  set.rays.reserve(width * height);
  for (size_t py = 0; py < height; ++py)
    for (size_t px = 0; px < width; ++px) {
      const double sx = (2 * (px + rng.uniform()) / width - 1) * tanHalf;
      const double sy = (1 - 2 * (py + rng.uniform()) / height) * tanHalf / aspect;
      set.rays.push_back(makeRay(eye, normalize(f + sx * r + sy * u)));
    }
  return set;
}

}  // namespace

RaySet cameraRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  // Just outside the south edge, a tenth of the field above its top, looking about 14 degrees down.
  const D3 eye{fr.cx, fr.box.lower.y - 0.1 * fr.ext, fr.box.upper.z + 0.1 * fr.ext};
  const D3 target{fr.cx, fr.box.lower.y + 0.5 * fr.ext, fr.zmid};
  return pinhole("camera", eye, target, {0, 0, 1}, 50, 4.0 / 3.0, count, seed);
}

RaySet topdownRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  const D3 eye{fr.cx, fr.cy, fr.box.upper.z + 1.5 * fr.ext};
  return pinhole("topdown", eye, {fr.cx, fr.cy, fr.zmid}, {0, 1, 0}, 40, 1.0, count, seed);
}

RaySet grazingRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  Rng rng(seed);
  RaySet set{"grazing", false, {}};
  set.rays.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const double x = fr.box.lower.x + rng.uniform() * (fr.box.upper.x - fr.box.lower.x);
    const double y = fr.box.lower.y + rng.uniform() * (fr.box.upper.y - fr.box.lower.y);
    const double z = cellTop(hf, x, y) + 1e-3 * fr.relief;
    const double elevation = (1 + 2 * rng.uniform()) * kPi / 180, azimuth = 2 * kPi * rng.uniform();
    const D3 dir{std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                 std::sin(elevation)};
    set.rays.push_back(makeRay({x, y, z}, dir));
  }
  return set;
}

RaySet randomRays(const Heightfield& hf, size_t count, uint64_t seed) {
  const Frame fr(hf);
  Rng rng(seed);
  RaySet set{"random", false, {}};
  set.rays.reserve(count);
  for (size_t n = 0; n < count; ++n) {
    const double x = fr.box.lower.x + rng.uniform() * (fr.box.upper.x - fr.box.lower.x);
    const double y = fr.box.lower.y + rng.uniform() * (fr.box.upper.y - fr.box.lower.y);
    const double z = cellTop(hf, x, y) + rng.uniform() * fr.relief;
    const double cosTheta = 2 * rng.uniform() - 1, phi = 2 * kPi * rng.uniform();
    const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    set.rays.push_back(makeRay({x, y, z}, {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta}));
  }
  return set;
}

Vec3 shadowLight(const Heightfield& hf) {
  const Frame fr(hf);
  // West of the field and well above it: a low sun that casts long shadows across the terrain.
  return {float(fr.box.lower.x - 0.3 * fr.ext), float(fr.cy + 0.2 * fr.ext),
          float(fr.box.upper.z + 0.4 * fr.ext)};
}

RaySet shadowRays(const Heightfield& hf, const RaySet& camera, const std::vector<Hit>& cameraHits) {
  const D3 light = d3(shadowLight(hf));
  const Placement& p = hf.placement();
  // Off the surface along its normal by a thousandth of a cell, so the ray cannot hit its own triangle.
  const double offset = 1e-3 * std::min(std::abs(p.dx), std::abs(p.dy));
  RaySet set{"shadow", true, {}};
  for (size_t n = 0; n < camera.rays.size(); ++n) {
    const Hit& h = cameraHits[n];
    if (!h.hit()) continue;
    const Ray& r = camera.rays[n];
    const D3 o{r.org[0], r.org[1], r.org[2]}, d{r.dir[0], r.dir[1], r.dir[2]};
    const D3 hitPoint = o + double(h.t) * d;
    const CellTriangle c = cellOfPrimitive(hf, h.primID);
    const D3 v0 = d3(hf.vertex(c.i, c.j)), v2 = d3(hf.vertex(c.i + 1, c.j + 1));
    const D3 v1 = c.k == 0 ? d3(hf.vertex(c.i + 1, c.j)) : d3(hf.vertex(c.i, c.j + 1));
    D3 normal = normalize(cross(v1 - v0, v2 - v0));
    if (dot(normal, d) > 0) normal = -1.0 * normal;
    const D3 origin = hitPoint + offset * normal;
    set.rays.push_back(makeRay(origin, light - origin, 1.0f));
  }
  return set;
}

}  // namespace hfe::bench
