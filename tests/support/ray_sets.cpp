#include "support/ray_sets.h"

#include "support/brute_force.h"
#include "util/ray_sampling.h"
#include "util/rng.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace hfe::test {

namespace {
// The tests' draws from the project's one seeded generator (util/rng.h).
struct Rng {
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform() { return g.uniform(); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  uint32_t index(uint32_t n) { return uint32_t(uniform() * n) % n; }
  bool coin() { return (g.next() >> 63) != 0; }
  util::SplitMix64 g;
};

struct Box {
  DVec lo, hi, c, ext;
  double L, H;  // horizontal size; height range, or a small fraction of L for a flat field
};
Box boxOf(const Heightfield& hf) {
  const Bounds b = hf.bounds();
  Box x;
  x.lo = toDouble(b.lower);
  x.hi = toDouble(b.upper);
  x.c = 0.5 * (x.lo + x.hi);
  x.ext = x.hi - x.lo;
  x.L = std::max(x.ext.x, x.ext.y);
  x.H = std::max(x.ext.z, 0.05 * x.L);
  return x;
}
Ray makeRay(DVec org, DVec dir, float tnear = 0, float tfar = std::numeric_limits<float>::infinity()) {
  return {toFloat(org), toFloat(dir), tnear, tfar};
}
DVec sphere(Rng& r) {
  const double u1 = r.uniform();
  return util::uniformSphere(u1, r.uniform());
}
float signedZero(Rng& r) { return r.coin() ? 0.0f : -0.0f; }

// True if a float coordinate lies within 1 % of a cell of a grid line. Far from the origin, float
// coordinates are coarse enough to land on grid lines often; rays meant to be generic avoid them (the
// grid-line set aims at them on purpose).
bool nearGridLine(float coord, float origin, float spacing) {
  const double f = (double(coord) - origin) / spacing;
  return std::abs(f - std::round(f)) < 0.01;
}

// count rays, each made by one(r, b) from the set's generator and the field's box, or none where the set
// rejects a draw (the generator goes on from there).
template <class One>
std::vector<Ray> generate(const Heightfield& hf, int count, uint64_t seed, One&& one) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays;
  while (int(rays.size()) < count)
    if (const std::optional<Ray> ray = one(r, b)) rays.push_back(*ray);
  return rays;
}

// Pinhole rays from eye towards target, over a square field of view.
std::vector<Ray> pinhole(DVec eye, DVec target, double fovDeg, int count, Rng& r) {
  const util::PinholeBasis camera(eye, target, {0, 0, 1}, fovDeg);
  std::vector<Ray> rays;
  for (int k = 0; k < count; ++k) {
    const double px = r.uniform(-1, 1) * camera.tanHalf, py = r.uniform(-1, 1) * camera.tanHalf;
    rays.push_back(makeRay(eye, camera.direction(px, py)));
  }
  return rays;
}
}  // namespace

std::vector<Ray> cameraRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  const double dist = 1.0 * b.L, elev = 12 * M_PI / 180;
  const DVec eye = b.c + DVec{-0.8 * dist, -0.6 * dist, b.ext.z * 0.5 + std::tan(elev) * dist};
  return pinhole(eye, b.c, 55, count, r);
}

std::vector<Ray> topDownRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  const DVec eye = b.c + DVec{0.05 * b.L, -0.03 * b.L, b.ext.z * 0.5 + 1.5 * b.L};
  return pinhole(eye, b.c, 42, count, r);
}

std::vector<Ray> grazingRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const double phi = r.uniform(0, 2 * M_PI);
    const double elev = r.uniform(1, 3) * M_PI / 180 * (r.coin() ? 1 : -1);
    const DVec d = util::elevationAzimuth(elev, phi);
    const DVec p{b.lo.x + r.uniform() * b.ext.x, b.lo.y + r.uniform() * b.ext.y, b.lo.z + r.uniform() * b.ext.z};
    return makeRay(p - (1.5 * b.L) * d, d);
  });
}

std::vector<Ray> randomRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const DVec o{b.c.x + r.uniform(-1, 1) * b.ext.x, b.c.y + r.uniform(-1, 1) * b.ext.y,
                 b.c.z + r.uniform(-1, 1) * b.H};
    return makeRay(o, std::pow(10.0, r.uniform(-1, 1)) * sphere(r));
  });
}

std::vector<Ray> axisParallelRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const int kind = int(r.index(5));
    DVec o{b.c.x + r.uniform(-0.6, 0.6) * b.ext.x, b.c.y + r.uniform(-0.6, 0.6) * b.ext.y, 0};
    DVec d = sphere(r);
    if (d.z > 0 && r.uniform() < 0.8) d.z = -d.z;
    o.z = b.hi.z + r.uniform(0.01, 0.5) * b.H;
    Ray ray = makeRay(o - (0.5 * b.L) * DVec{d.x, d.y, 0}, d);
    // Horizontal rays: heights through the box and a little beyond, never exactly in a flat field's plane.
    auto horizontalZ = [&] { return float(b.lo.z - 0.1 * b.H + r.uniform() * (b.ext.z + 0.2 * b.H)); };
    switch (kind) {
      case 0: ray.dir.x = signedZero(r); break;
      case 1: ray.dir.y = signedZero(r); break;
      case 2:  // horizontal, inside the height range
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
      case 3:  // along x only, horizontal
        ray.dir.y = signedZero(r);
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
      default:  // along y only, horizontal
        ray.dir.x = signedZero(r);
        ray.dir.z = signedZero(r);
        ray.org.z = horizontalZ();
        break;
    }
    if (ray.dir.x == 0 && ray.dir.y == 0 && ray.dir.z == 0) ray.dir.z = -1;
    const Placement& p = hf.placement();
    if ((ray.dir.x == 0 && nearGridLine(ray.org.x, p.x0, p.dx)) ||
        (ray.dir.y == 0 && nearGridLine(ray.org.y, p.y0, p.dy)))
      return std::nullopt;
    return ray;
  });
}

std::vector<Ray> verticalRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const bool down = r.uniform() < 0.75;
    const DVec o{b.c.x + r.uniform(-0.55, 0.55) * b.ext.x, b.c.y + r.uniform(-0.55, 0.55) * b.ext.y,
                 down ? b.hi.z + r.uniform(0.01, 1) * b.H : b.lo.z - r.uniform(0.01, 1) * b.H};
    Ray ray = makeRay(o, {0, 0, (down ? -1 : 1) * std::pow(10.0, r.uniform(-1, 1))});
    ray.dir.x = signedZero(r);
    ray.dir.y = signedZero(r);
    const Placement& p = hf.placement();
    const double fx = (double(ray.org.x) - p.x0) / p.dx, fy = (double(ray.org.y) - p.y0) / p.dy;
    const bool onDiagonal = std::abs((fx - std::floor(fx)) - (fy - std::floor(fy))) < 0.01;
    if (nearGridLine(ray.org.x, p.x0, p.dx) || nearGridLine(ray.org.y, p.y0, p.dy) || onDiagonal) return std::nullopt;
    return ray;
  });
}

std::vector<Ray> vertexRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const Vec3 v = hf.vertex(r.index(hf.nx()), r.index(hf.ny()));
    DVec d = sphere(r);
    if (d.z < 0 && r.uniform() < 0.8) d.z = -d.z;  // mostly from above
    const Vec3 o = toFloat(toDouble(v) + (r.uniform(0.05, 0.7) * b.L) * d);
    Ray ray;
    ray.org = o;
    ray.dir = {v.x - o.x, v.y - o.y, v.z - o.z};
    if (ray.dir.x == 0 && ray.dir.y == 0 && ray.dir.z == 0) ray.dir.z = -1;
    return ray;
  });
}

std::vector<Ray> gridLineRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const int kind = int(r.index(3));
    const double slope = std::tan(r.uniform(2, 60) * M_PI / 180);
    const double s = r.coin() ? 1 : -1;
    Ray ray;
    if (kind == 0) {  // x = x_i
      const Vec3 v = hf.vertex(r.index(hf.nx()), 0);
      ray.org = {v.x, float(b.c.y - s * 0.6 * b.ext.y), float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {signedZero(r), float(s), float(-slope * b.H / b.L)};
    } else if (kind == 1) {  // y = y_j
      const Vec3 v = hf.vertex(0, r.index(hf.ny()));
      ray.org = {float(b.c.x - s * 0.6 * b.ext.x), v.y, float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {float(s), signedZero(r), float(-slope * b.H / b.L)};
    } else {  // along the cells' diagonals, from above a sample
      const Vec3 v = hf.vertex(r.index(hf.nx()), r.index(hf.ny()));
      const Placement& p = hf.placement();
      ray.org = {v.x, v.y, float(b.hi.z + r.uniform(0, 0.5) * b.H)};
      ray.dir = {float(s) * p.dx, float(s) * p.dy, float(-slope * b.H / b.L * std::hypot(p.dx, p.dy))};
    }
    return ray;
  });
}

std::vector<Ray> insideRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    DVec o{b.lo.x + r.uniform() * b.ext.x, b.lo.y + r.uniform() * b.ext.y, b.lo.z + r.uniform() * b.ext.z};
    // A flat field's box has no inside: take a slab around its plane instead of starting on the surface.
    if (b.ext.z == 0) o.z += r.uniform(-0.1, 0.1) * b.H;
    return makeRay(o, sphere(r));
  });
}

std::vector<Ray> belowSurfaceRays(const Heightfield& hf, int count, uint64_t seed) {
  return generate(hf, count, seed, [&](Rng& r, const Box& b) -> std::optional<Ray> {
    const double x = b.lo.x + r.uniform(0.001, 0.999) * b.ext.x, y = b.lo.y + r.uniform(0.001, 0.999) * b.ext.y;
    const double z = surfaceHeight(hf, x, y) - r.uniform(0.001, 0.3) * b.H;
    const Vec3 o = toFloat({x, y, z});
    if (!(double(o.z) < surfaceHeight(hf, o.x, o.y))) return std::nullopt;
    DVec d = sphere(r);
    if (d.z < 0 && r.uniform() < 0.8) d.z = -d.z;
    return Ray{o, toFloat(d), 0, std::numeric_limits<float>::infinity()};
  });
}

std::vector<Ray> segmentRays(const Heightfield& hf, int count, uint64_t seed) {
  Rng r(seed);
  const Box b = boxOf(hf);
  std::vector<Ray> rays = randomRays(hf, count / 2, seed + 1);
  const std::vector<Ray> cam = cameraRays(hf, count - count / 2, seed + 2);
  rays.insert(rays.end(), cam.begin(), cam.end());
  const double diag = length(b.ext) + b.H;
  for (Ray& ray : rays) {
    const double lt = 2 * diag / length(toDouble(ray.dir));
    ray.tnear = float(r.uniform(0, 0.6) * lt);
    ray.tfar = float(ray.tnear + r.uniform(0, 1) * lt);
  }
  return rays;
}

std::vector<Ray> shadowRays(RTCScene bvhScene, const std::vector<Ray>& primary, const Vec3& light) {
  const std::vector<TraceResult> hits = trace(bvhScene, primary, Path::Intersect1);
  std::vector<Ray> rays;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit) continue;
    const DVec o = toDouble(primary[i].org), d = toDouble(primary[i].dir);
    const DVec p = o + double(hits[i].t) * d;
    DVec n = normalize(DVec{hits[i].ng[0], hits[i].ng[1], hits[i].ng[2]});
    if (dot(n, d) > 0) n = -1 * n;
    // Off the surface by a little more than float rounding of the hit point.
    const double offset =
        64 * kFloatEps * (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + hits[i].t * length(d));
    const DVec so = p + offset * n;
    rays.push_back(makeRay(so, toDouble(light) - so, 1e-4f, 1 - 1e-4f));
  }
  return rays;
}

std::vector<Ray> transformRays(const std::vector<Ray>& rays, const std::array<float, 12>& m) {
  std::vector<Ray> out;
  for (const Ray& r : rays) {
    const DVec o = toDouble(r.org), d = toDouble(r.dir);
    auto lin = [&](DVec v) {
      return DVec{m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
                  m[2] * v.x + m[5] * v.y + m[8] * v.z};
    };
    out.push_back(makeRay(lin(o) + DVec{m[9], m[10], m[11]}, lin(d), r.tnear, r.tfar));
  }
  return out;
}

}  // namespace hfe::test
