// hitPoint and offsetRayOrigin against an independent oracle, on an fBm terrain, a real SRTM tile and a
// placement 1e6 from the origin:
//   (a) the bound holds: |p - exact| <= error on each axis, exact being the double-precision barycentric
//       point of the hit's (u, v) over the same float vertices;
//   (b) the offset origin lies strictly on w's side of the triangle's plane (in double);
//   (c) a secondary ray from it with tnear = 0, an upward shadow ray in a random direction and the mirror
//       reflection, never hits its own triangle (same primID) again: through the DDA geometry, the
//       triangle mesh, and the mesh in a robust scene (Embree's other triangle test).
// The same rays from p itself (for every 10th primary ray: they only need to show something) re-hit their
// triangle about half the time: (c) can fail.
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>
#ifdef HFE_TEST_WITH_IO
#include <hfembree/io.h>
#endif
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/embree_api.h"
#include "support/device.h"
#include "support/shared_data.h"
#include "terrain/fbm.h"
#include "util/ray_sampling.h"
#include "util/rng.h"
#include "util/vec3d.h"

namespace hfe::test {
namespace {

using util::toDouble;
using util::Vec3d;

// Primary rays a case (each traced through every geometry); under the sanitizers fewer (see core.cmake).
#ifdef HFE_HIT_POINT_RAYS
constexpr size_t kRays = HFE_HIT_POINT_RAYS;
#else
constexpr size_t kRays = 1000000;
#endif

struct Triangle {
  Vec3 v0, v1, v2;  // Embree's order, as newTriangleGeometry lists them
};
Triangle triangleOf(const Heightfield& hf, unsigned primID) {
  const CellTriangle c = cellOfPrimitive(hf, primID);
  if (c.k == 0) return {hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j), hf.vertex(c.i + 1, c.j + 1)};
  return {hf.vertex(c.i, c.j), hf.vertex(c.i + 1, c.j + 1), hf.vertex(c.i, c.j + 1)};
}

struct Hit {
  bool hit = false;
  unsigned primID = 0;
  float u = 0, v = 0;
  Vec3 Ng;
};
Hit intersect(RTCScene scene, const Vec3& o, const Vec3& d) {
  RTCRayHit rh{};
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = 0, rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xffffffffu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  hfe::rtc::Query().intersect(scene, rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
  return {true, rh.hit.primID, rh.hit.u, rh.hit.v, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}};
}

// One geometry in a scene of its own.
class Scene {
 public:
  Scene(RTCDevice device, RTCGeometry geometry, bool dda, RTCSceneFlags flags)
      : scene_(rtcNewScene(device)), geometry_(geometry), dda_(dda) {
    rtcSetSceneFlags(scene_, flags);
    rtcAttachGeometry(scene_, geometry_);
    rtcCommitScene(scene_);
  }
  ~Scene() {
    rtcReleaseScene(scene_);
    if (dda_)
      releaseHeightfieldGeometry(geometry_);
    else
      rtcReleaseGeometry(geometry_);
  }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  RTCScene get() const { return scene_; }

 private:
  RTCScene scene_;
  RTCGeometry geometry_;
  bool dda_;
};

// Primary rays from anywhere over and around the box (above or below the surface) to random points of
// its footprint: every incidence, grazing included.
struct PrimaryRay {
  Vec3 org, dir;
};
PrimaryRay primaryRay(const Bounds& b, uint64_t seed, size_t n) {
  util::SplitMix64 rng(util::splitMix64Mix(seed + n * util::kSplitMix64Gamma));
  const double ex = b.upper.x - b.lower.x, ey = b.upper.y - b.lower.y, ez = b.upper.z - b.lower.z;
  const double ext = std::max(ex, ey);
  const Vec3d o{b.lower.x - 0.2 * ex + 1.4 * ex * rng.uniform(), b.lower.y - 0.2 * ey + 1.4 * ey * rng.uniform(),
                b.lower.z + (ez + 0.3 * ext) * rng.uniform()};
  const Vec3d target{b.lower.x + ex * rng.uniform(), b.lower.y + ey * rng.uniform(), b.lower.z + ez * rng.uniform()};
  return {util::toFloat(o), util::toFloat(target - o)};
}

// What one primary ray gave on one geometry.
struct RayResult {
  bool hit = false;
  bool boundHolds = true, sidesHold = true;
  float worstRatio = 0;                     // max over axes of |p - exact| / error
  uint8_t rehitOffset = 0, rehitPlain = 0;  // of its two secondary rays, from the offset origin and from p
  uint8_t plainRays = 0;                    // secondary rays traced from p (every 10th primary ray)
};

struct Figures {
  size_t rays = 0, hits = 0, secondary = 0, rehitOffset = 0, plainRays = 0, rehitPlain = 0, boundFails = 0,
         sideFails = 0;
  double worstRatio = 0;
};

RayResult traceOne(const Heightfield& hf, RTCScene scene, const PrimaryRay& ray, uint64_t seed, size_t n) {
  RayResult r;
  const Hit h = intersect(scene, ray.org, ray.dir);
  if (!h.hit) return r;
  r.hit = true;
  const HitPoint hp = hitPoint(hf, h.primID, h.u, h.v);
  const Triangle t = triangleOf(hf, h.primID);

  // (a) The oracle: (1-u-v)*v0 + u*v1 + v*v2 in double over the same float vertices (its own rounding,
  // a few 2^-53 of the terms, is below 2^-28 of the bound).
  const double b1 = h.u, b2 = h.v, b0 = 1.0 - b1 - b2;
  const Vec3d exact = b0 * toDouble(t.v0) + b1 * toDouble(t.v1) + b2 * toDouble(t.v2);
  const double p[3] = {hp.p.x, hp.p.y, hp.p.z}, e[3] = {hp.error.x, hp.error.y, hp.error.z};
  const double x[3] = {exact.x, exact.y, exact.z};
  for (int a = 0; a < 3; ++a) {
    const double err = std::fabs(p[a] - x[a]);
    if (!(err <= e[a])) r.boundHolds = false;
    if (e[a] > 0) r.worstRatio = std::max(r.worstRatio, float(err / e[a]));
  }

  // The triangle's plane in double (differences and products of floats: exact but for the last sum).
  const Vec3d v0 = toDouble(t.v0);
  const Vec3d N = cross(toDouble(t.v1) - v0, toDouble(t.v2) - v0);

  // The secondary rays: towards a random point of the upper hemisphere (a sun anywhere in the sky), and
  // the mirror reflection of the primary about the geometric normal.
  util::SplitMix64 rng(util::splitMix64Mix(~seed + n * util::kSplitMix64Gamma));
  Vec3d up = util::uniformSphere(rng.uniform(), rng.uniform());
  up.z = std::fabs(up.z);
  const Vec3d d = toDouble(ray.dir), ng = util::normalize(toDouble(h.Ng));
  const Vec3d reflected = d - (2 * dot(d, ng)) * ng;
  for (const Vec3d& wd : {up, reflected}) {
    const Vec3 w = util::toFloat(wd);
    const Vec3 o = offsetRayOrigin(hp, h.Ng, w);
    // (b) Strictly on the exact plane's side that w takes with respect to the Ng given (w in that plane
    // counts as Ng's side). Ng is Embree's float cross product, a hair off N: a w between the two planes
    // has no side within rounding, and the contract is Ng's.
    const double side = dot(toDouble(o) - v0, N), wside = dot(toDouble(w), toDouble(h.Ng));
    if (!(wside < 0 ? side < 0 : side > 0)) r.sidesHold = false;
    // (c)
    const Hit again = intersect(scene, o, w);
    if (again.hit && again.primID == h.primID) ++r.rehitOffset;
    if (n % 10 == 0) {
      ++r.plainRays;
      const Hit plain = intersect(scene, hp.p, w);
      if (plain.hit && plain.primID == h.primID) ++r.rehitPlain;
    }
  }
  return r;
}

Figures runGeometry(const Heightfield& hf, RTCScene scene, uint64_t seed) {
  const Bounds b = hf.bounds();
  std::vector<RayResult> results(kRays);
  tbb::parallel_for(size_t(0), kRays,
                    [&](size_t n) { results[n] = traceOne(hf, scene, primaryRay(b, seed, n), seed, n); });
  Figures f;
  f.rays = kRays;
  for (const RayResult& r : results) {
    if (!r.hit) continue;
    ++f.hits;
    f.secondary += 2;
    f.rehitOffset += r.rehitOffset;
    f.plainRays += r.plainRays;
    f.rehitPlain += r.rehitPlain;
    f.boundFails += !r.boundHolds;
    f.sideFails += !r.sidesHold;
    f.worstRatio = std::max(f.worstRatio, double(r.worstRatio));
  }
  return f;
}

class HitPointTest : public DeviceTest {
 protected:
  // Every geometry of hf, each figure printed and checked; returns the re-hits without the offset.
  size_t checkCase(const std::string& name, const Heightfield& hf, uint64_t seed) {
    struct Geometry {
      const char* name;
      bool dda;
      RTCSceneFlags flags;
    };
    const Geometry geometries[] = {{"dda", true, RTC_SCENE_FLAG_NONE},
                                   {"mesh", false, RTC_SCENE_FLAG_NONE},
                                   {"mesh-robust", false, RTC_SCENE_FLAG_ROBUST}};
    size_t plain = 0;
    for (const Geometry& g : geometries) {
      const auto start = std::chrono::steady_clock::now();
      const Scene scene(device_.get(),
                        g.dda ? newHeightfieldGeometry(device_.get(), hf) : newTriangleGeometry(device_.get(), hf),
                        g.dda, g.flags);
      const Figures f = runGeometry(hf, scene.get(), seed);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::string what = name + " " + g.name;
      std::printf(
          "[ figures ] %s: %zu rays, %zu hits; re-hits: %zu of %zu secondary rays from the offset origin, %zu of "
          "%zu from p; worst |err|/bound %.3g; %.1f s\n",
          what.c_str(), f.rays, f.hits, f.rehitOffset, f.secondary, f.rehitPlain, f.plainRays, f.worstRatio, s);
      // Most primary rays are aimed at the terrain: a case that hits little tests little.
      EXPECT_GT(f.hits, f.rays / 2) << what;
      EXPECT_EQ(f.boundFails, 0u) << what;
      EXPECT_EQ(f.sideFails, 0u) << what;
      EXPECT_EQ(f.rehitOffset, 0u) << what;
      plain += f.rehitPlain;
    }
    return plain;
  }
};

Heightfield fbmField(uint32_t n, uint64_t seed, float amplitude, float sea, const Placement& placement) {
  terrain::FbmParams p;
  p.nx = p.ny = n;
  p.seed = seed;
  p.amplitude = amplitude;
  p.seaFraction = sea;
  const std::vector<float> h = terrain::fbm(p);
  return Heightfield(n, n, h.data(), placement);
}

TEST_F(HitPointTest, Fbm) {
  const Heightfield hf = fbmField(1000, 21, 150, 0.3f, Placement{0, 0, 1, 1});
  // Without the offset the ray starts on the plane within rounding, on either side of it: on the far side
  // it meets its own triangle at once. Were that never so, (c) would prove nothing.
  EXPECT_GT(checkCase("fbm1000", hf, 1), 0u);
}

TEST_F(HitPointTest, FarFromOrigin) {
  const Heightfield hf = fbmField(256, 22, 20, 0.2f, Placement{1e6f, 1e6f, 1, 1});
  EXPECT_GT(checkCase("far1e6", hf, 2), 0u);
}

#ifdef HFE_TEST_WITH_IO
// White Mountains (NH), SRTM-3, land only: 115-1908 m over 111 x 80 km in metres, 16-bit samples.
TEST_F(HitPointTest, SrtmTile) {
  HFE_REQUIRE_SHARED(path, "dem/N44W072.hgt");
  const Heightfield hf = io::makeHeightfield(io::loadSrtmHgt(path.string()), io::HeightStorage::Uint16);
  EXPECT_GT(checkCase("srtm N44W072", hf, 3), 0u);
}
#endif

// The contract's edges: a primID past the grid, a normal that cannot give a direction.
TEST(HitPoint, RejectsWhatNamesNoTriangleOrPlane) {
  const float h[4] = {0, 1, 2, 3};
  const Heightfield hf(2, 2, h);
  EXPECT_NO_THROW(hitPoint(hf, 1, 0.25f, 0.25f));
  EXPECT_THROW(hitPoint(hf, 2, 0.25f, 0.25f), Error);
  const HitPoint hp = hitPoint(hf, 0, 0.25f, 0.25f);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_THROW(offsetRayOrigin(hp, {0, 0, 0}, {0, 0, 1}), Error);
  EXPECT_THROW(offsetRayOrigin(hp, {inf, 0, 1}, {0, 0, 1}), Error);
  EXPECT_THROW(offsetRayOrigin(hp, {std::nanf(""), 0, 1}, {0, 0, 1}), Error);
}

// The offset does not depend on Ng's length: Embree's Ng is a cross product of edges, of any scale.
TEST(HitPoint, OffsetIndependentOfNormalLength) {
  const float h[9] = {0, 1e3f, -2, 5, 0.5f, 7, 1, 2, 3};
  const Heightfield hf(3, 3, h, Placement{-4e3f, 2e5f, 30, 20});
  for (unsigned prim = 0; prim < hf.triangleCount(); ++prim) {
    const HitPoint hp = hitPoint(hf, prim, 0.3f, 0.6f);
    const Triangle t = triangleOf(hf, prim);
    const Vec3d N = util::cross(toDouble(t.v1) - toDouble(t.v0), toDouble(t.v2) - toDouble(t.v0));
    for (const Vec3 w : {Vec3{0.1f, 0.2f, 1}, Vec3{-0.3f, 0.1f, -1}}) {
      const Vec3 a = offsetRayOrigin(hp, util::toFloat(N), w);
      for (const double s : {0x1p-60, 0x1p-20, 0x1p40}) {
        const Vec3 b = offsetRayOrigin(hp, util::toFloat(s * N), w);
        EXPECT_EQ(a.x, b.x) << prim << " " << s;
        EXPECT_EQ(a.y, b.y) << prim << " " << s;
        EXPECT_EQ(a.z, b.z) << prim << " " << s;
      }
    }
  }
}

}  // namespace
}  // namespace hfe::test
