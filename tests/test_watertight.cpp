// Watertightness and finite t. A ray segment that starts above a heightfield and ends below it, staying
// over the grid, must cross the surface (it is one continuous function over the rectangle), so it must
// hit, wherever it crosses: here exactly at a vertex, on a cell side or on a cell diagonal, where a
// test that is not watertight lets rays slip between two triangles. The oracle is that argument, with
// both ends checked in double against the surface. Embree's own triangle mesh is traced too, in its
// default and robust modes, for comparison only (its counts are printed, not judged).
//
// And rays with denormal or tiny directions (t up to 1e38 and beyond): every hit the DDA reports must have
// a finite t >= tnear on a real triangle, and it must find what a double-precision brute force finds
// robustly.
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "support/agreement.h"
#include "support/brute_force.h"
#include "support/terrains.h"
#include "util/rng.h"

#if defined(__SANITIZE_ADDRESS__)
#define HFE_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HFE_TEST_SANITIZED 1
#endif
#endif

namespace hfe::test {
namespace {

constexpr double kTol = kToleranceUlps;
#ifdef HFE_TEST_SANITIZED
constexpr int kWatertightRays = 100000;  // ASan's cost; still thousands per kind of target and origin
#else
constexpr int kWatertightRays = 400000;
#endif

// The aimed rays of each set: kWatertightRays, or HFE_WATERTIGHT_RAYS where a slower run sets fewer (the
// qemu_nehalem tests, under an emulated CPU, tests/core.cmake).
int watertightRays() {
  const char* env = std::getenv("HFE_WATERTIGHT_RAYS");
  const int n = env && *env ? std::atoi(env) : 0;
  return n > 0 ? n : kWatertightRays;
}

std::string hex(float f) {
  char b[32];
  std::snprintf(b, sizeof b, "%a", double(f));
  return b;
}

std::string describe(const Ray& r) {
  return "org (" + hex(r.org.x) + ", " + hex(r.org.y) + ", " + hex(r.org.z) + ") dir (" + hex(r.dir.x) + ", " +
         hex(r.dir.y) + ", " + hex(r.dir.z) + ") tnear " + hex(r.tnear) + " tfar " + hex(r.tfar);
}

// The scenes the rays go through: the DDA geometry (the shipped walk, or one configured) and Embree's
// triangle mesh, each in a default and a RTC_SCENE_FLAG_ROBUST scene.
class Scenes {
 public:
  Scenes(RTCDevice device, const Heightfield& hf, const detail::WalkConfig& walk = {}) {
    for (int robust = 0; robust < 2; ++robust) {
      for (int mesh = 0; mesh < 2; ++mesh) {
        RTCScene s = rtcNewScene(device);
        if (robust) rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);
        RTCGeometry g = mesh ? newTriangleGeometry(device, hf) : detail::newHeightfieldGeometry(device, hf, {}, walk);
        rtcAttachGeometry(s, g);
        rtcCommitScene(s);
        scenes_[robust][mesh] = s;
        geometries_[robust][mesh] = g;
      }
    }
  }
  ~Scenes() {
    for (int robust = 0; robust < 2; ++robust) {
      for (int mesh = 0; mesh < 2; ++mesh) rtcReleaseScene(scenes_[robust][mesh]);
      releaseHeightfieldGeometry(geometries_[robust][0]);
      rtcReleaseGeometry(geometries_[robust][1]);
    }
  }
  Scenes(const Scenes&) = delete;
  Scenes& operator=(const Scenes&) = delete;
  RTCScene dda(bool robust) const { return scenes_[robust][0]; }
  RTCScene mesh(bool robust) const { return scenes_[robust][1]; }

 private:
  RTCScene scenes_[2][2];
  RTCGeometry geometries_[2][2];
};

// A reported hit that no triangle has (hitOnTriangle).
bool impossibleHit(const Heightfield& hf, const Ray& r, const TraceResult& g) {
  return !hitOnTriangle(hf, {toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar}, g.primID, g.t, kTol);
}

// ---- watertightness ----

enum Target { kVertex, kSide, kDiagonal, kTargets };
const char* const kTargetNames[kTargets] = {"vertex", "side", "diagonal"};
// Where the origin is: a random azimuth; in the vertical plane of a grid line through the target (one
// horizontal component of dir exactly 0); in the vertical plane along the diagonals' direction; straight
// above the target.
enum Approach { kAzimuth, kGridPlane, kDiagonalPlane, kVertical, kApproaches };
const char* const kApproachNames[kApproaches] = {"azimuth", "grid-plane", "diagonal-plane", "vertical"};

struct AimedRay {
  Ray ray;
  Target target;
  Approach approach;
};

// The float lerp a + s (b - a), one component at a time: on a side, the coordinate the two ends share
// comes out exactly theirs.
Vec3 floatLerp(const Vec3& a, const Vec3& b, float s) {
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
}

bool overGrid(const Heightfield& hf, double x, double y) { return !std::isnan(surfaceHeight(hf, x, y)); }

// Which targets the rays aim at, and how steeply (degrees above the horizon).
struct Aim {
  bool verticesOnly = false;
  double minElevation = 10, maxElevation = 90;
  // dir the unit vector from the origin to the target, rounded: the ray then passes within rounding of
  // the target, not through it, as most rays do (target - origin in float puts org + dir on a vertex
  // exactly, so its edges' values there are exactly 0).
  bool unitDirection = false;
};

// Rays at interior vertices, at points of cell sides (both kinds) and of pbrt's diagonals v(i,j)-v(i+1,j+1)
// (or at vertices only): the target in float as the geometries see it, the origin above the highest sample,
// dir = target - origin in float (or its unit vector), aim's elevation range above the horizon (60 % random azimuth, 20 % grid
// plane, 10 % diagonal plane, 10 % vertical). tfar puts the segment's end below the lowest sample, or else
// just below the surface past the target; rays whose ends would not both lie over the grid are drawn again.
std::vector<AimedRay> aimedRays(const Heightfield& hf, int count, uint64_t seed, const Aim& aim = {}) {
  util::SplitMix64 rng(seed);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  const auto index = [&](uint32_t lo, uint32_t hi) { return lo + uint32_t(rng.next() % (uint64_t(hi) - lo + 1)); };
  const Placement& p = hf.placement();
  const double zmin = hf.minHeight(), zmax = hf.maxHeight(), relief = zmax - zmin;
  std::vector<AimedRay> rays;
  while (int(rays.size()) < count) {
    const Target kind = aim.verticesOnly ? kVertex : Target(rays.size() % kTargets);
    const uint32_t i = index(1, hf.nx() - 3), j = index(1, hf.ny() - 3);
    const float s = float(uniform(0, 1));
    Vec3 target;
    bool alongX = false;  // a side target's grid line runs along x (y = y_j)
    if (kind == kVertex)
      target = hf.vertex(i, j);
    else if (kind == kSide) {
      alongX = index(0, 1);
      target = floatLerp(hf.vertex(i, j), alongX ? hf.vertex(i + 1, j) : hf.vertex(i, j + 1), s);
    } else
      target = floatLerp(hf.vertex(i, j), hf.vertex(i + 1, j + 1), s);

    const float top = float(zmax + relief * uniform(0.01, 1));
    const double drop = double(top) - target.z;
    const double mode = uniform(0, 1);
    const Approach approach = mode < 0.6 ? kAzimuth : mode < 0.8 ? kGridPlane : mode < 0.9 ? kDiagonalPlane : kVertical;
    double ux = 0, uy = 0;  // horizontal unit direction of travel
    if (approach == kAzimuth) {
      const double phi = uniform(0, 2 * M_PI);
      ux = std::cos(phi), uy = std::sin(phi);
    } else if (approach == kGridPlane) {
      const bool x = kind == kSide ? alongX : index(0, 1);
      const double sign = index(0, 1) ? 1 : -1;
      ux = x ? sign : 0, uy = x ? 0 : sign;
    } else if (approach == kDiagonalPlane) {
      const double sign = index(0, 1) ? 1 : -1, len = std::hypot(p.dx, p.dy);
      ux = sign * p.dx / len, uy = sign * p.dy / len;
    }
    const double reach =
        approach == kVertical ? 0 : drop / std::tan(uniform(aim.minElevation, aim.maxElevation) * M_PI / 180);
    Ray ray;
    // Along a grid line the origin keeps the target's coordinate on that line exactly (ux or uy is 0).
    ray.org = {ux == 0 ? target.x : float(target.x - reach * ux), uy == 0 ? target.y : float(target.y - reach * uy),
               top};
    ray.dir = {target.x - ray.org.x, target.y - ray.org.y, target.z - ray.org.z};
    // The target's t: 1, or its distance for a unit direction.
    double tTarget = 1;
    if (aim.unitDirection) {
      const DVec toTarget = toDouble(target) - toDouble(ray.org);
      tTarget = util::length(toTarget);
      ray.dir = toFloat((1 / tTarget) * toTarget);
    }
    if (!overGrid(hf, ray.org.x, ray.org.y)) continue;

    // The end: below the lowest sample if that is still over the grid, else just past the target.
    const DRay d{toDouble(ray.org), toDouble(ray.dir)};
    const auto endBelow = [&](double t) {
      const DVec e = d.org + t * d.dir;
      return overGrid(hf, e.x, e.y) && e.z < surfaceHeight(hf, e.x, e.y) - 1e-4 * relief;
    };
    double tEnd = (d.org.z - (zmin - 0.01 * relief)) / -d.dir.z;
    if (!endBelow(tEnd)) {
      tEnd = 0;
      for (double t : {1.1, 1.02, 1.005})
        if (endBelow(t * tTarget)) {
          tEnd = t * tTarget;
          break;
        }
      if (tEnd == 0) continue;
    }
    ray.tnear = 0;
    ray.tfar = std::nextafter(float(tEnd), FLT_MAX);
    if (!endBelow(ray.tfar)) continue;
    rays.push_back({ray, kind, approach});
  }
  return rays;
}

// What the double-precision brute force finds on the segment (edges inclusive), for the messages.
std::string bruteForceAlong(const Heightfield& hf, const Ray& r) {
  const DRay ray{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
  BruteHit best;
  forEachCandidate(hf, ray, [&](unsigned prim) {
    const PlaneHit h = intersectPlane(triangleVertices(hf, prim), ray);
    if (!h.valid || h.minBary() < 0 || h.t < ray.tnear || h.t > ray.tfar || h.t >= best.t) return;
    best.hit = true, best.t = h.t, best.primID = prim, best.plane = h;
  });
  if (!best.hit) return "brute force: no hit";
  char b[128];
  std::snprintf(b, sizeof b, "brute force: primID %u t %.9g min barycentric %.3g", best.primID, best.t,
                best.plane.minBary());
  return b;
}

struct Slips {
  uint64_t misses[kTargets][kApproaches] = {}, impossible = 0;
  std::vector<std::string> examples;
  uint64_t of(Target t) const {
    uint64_t n = 0;
    for (uint64_t m : misses[t]) n += m;
    return n;
  }
  uint64_t total() const { return of(kVertex) + of(kSide) + of(kDiagonal); }
};

Slips countSlips(const Heightfield& hf, RTCScene scene, const std::vector<AimedRay>& aimed, Path path) {
  std::vector<Ray> rays;
  for (const AimedRay& a : aimed) rays.push_back(a.ray);
  const std::vector<TraceResult> res = trace(scene, rays, path);
  Slips s;
  for (size_t k = 0; k < rays.size(); ++k) {
    if (!res[k].hit) {
      ++s.misses[aimed[k].target][aimed[k].approach];
      if (s.examples.size() < 5)
        s.examples.push_back(std::string("missed (") + kTargetNames[aimed[k].target] + ", " +
                             kApproachNames[aimed[k].approach] + "): " + describe(rays[k]) + "; " +
                             bruteForceAlong(hf, rays[k]));
    } else if (!isOcclusion(path) && impossibleHit(hf, rays[k], res[k])) {
      ++s.impossible;
      if (s.examples.size() < 5)
        s.examples.push_back("impossible hit t " + hex(res[k].t) + " primID " + std::to_string(res[k].primID) + ": " +
                             describe(rays[k]));
    }
  }
  return s;
}

// One line, and the misses by target and approach (azimuth/grid-plane/diagonal-plane/vertical).
void print(const std::string& name, const Slips& s, size_t rays) {
  char line[512];
  int n = std::snprintf(line, sizeof line, "[watertight] %-24s rays %7zu slipped through %6" PRIu64 ":", name.c_str(),
                        rays, s.total());
  for (int t = 0; t < kTargets; ++t)
    n += std::snprintf(line + n, sizeof line - size_t(n), " %s %" PRIu64 "/%" PRIu64 "/%" PRIu64 "/%" PRIu64,
                       kTargetNames[t], s.misses[t][kAzimuth], s.misses[t][kGridPlane], s.misses[t][kDiagonalPlane],
                       s.misses[t][kVertical]);
  std::snprintf(line + n, sizeof line - size_t(n), "; impossible hits %" PRIu64, s.impossible);
  std::cout << line << std::endl;
  ::testing::Test::RecordProperty(name + ".slipped", std::to_string(s.total()));
}

std::unique_ptr<Heightfield> fbmField(uint32_t n, uint64_t seed) {
  // Spacings with full mantissas, away from the origin: no coordinate is a round binary number.
  return std::make_unique<Heightfield>(
      fbmHeightfield(n, n, seed, 0.08f, 0, Placement{-0.37f, 1.13f, 0.0021f, 0.0019f}));
}

// Heights computed in float, not rounded from smooth doubles, on the unit square with a spacing of 1/512:
// the terrain on which steep rays slipped through grid vertices (issue 18).
std::unique_ptr<Heightfield> floatSineField() {
  constexpr uint32_t n = 513;
  std::vector<float> z(size_t(n) * n);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i)
      z[size_t(j) * n + i] =
          0.05f * std::sin(0.37f * float(i)) * std::cos(0.23f * float(j)) + 0.01f * float((7 * i + 13 * j) % 5);
  return std::make_unique<Heightfield>(n, n, z.data(), Placement{0, 0, 1.0f / 512, 1.0f / 512});
}

// The rays through the DDA geometry, default and robust, by both single-ray paths: none may slip through
// or report an impossible hit. Then Embree's own triangle test, for comparison (not watertight in its
// default mode).
void expectAllHit(const std::string& set, const Heightfield& hf, const Scenes& scenes,
                  const std::vector<AimedRay>& rays) {
  std::cout << "[watertight] " << set << ": misses by target, each as azimuth/grid-plane/diagonal-plane/vertical\n";
  for (const bool robust : {false, true})
    for (const Path path : {Path::Intersect1, Path::Occluded1}) {
      const std::string name = set + ".dda." + (robust ? "robust." : "") + pathName(path);
      const Slips s = countSlips(hf, scenes.dda(robust), rays, path);
      print(name, s, rays.size());
      std::string ex;
      for (const std::string& e : s.examples) ex += e + "\n";
      EXPECT_EQ(s.total(), 0u) << name << ": rays slipped through the DDA geometry\n" << ex;
      EXPECT_EQ(s.impossible, 0u) << name << "\n" << ex;
    }
  for (const bool robust : {false, true})
    for (const Path path : {Path::Intersect1, Path::Occluded1}) {
      const std::string name = set + ".mesh." + (robust ? "robust." : "") + pathName(path);
      print(name, countSlips(hf, scenes.mesh(robust), rays, path), rays.size());
    }
}

class Watertight : public DeviceTest {};

TEST_F(Watertight, RaysAtVerticesSidesAndDiagonalsAllHit) {
  const auto hf = fbmField(513, 21);
  const Scenes scenes(device_.get(), *hf);
  expectAllHit("fbm", *hf, scenes, aimedRays(*hf, watertightRays(), 5));
}

// Terraces: fBm cut into steps a twentieth of its relief apart, so most 4x4 and 16x16 blocks are flat and
// the walk meets them as planes (WalkConfig::flatNodes), picking the cell the plane point is in: rays at
// their vertices, sides and diagonals must still all hit.
TEST_F(Watertight, RaysAtVerticesOfFlatTerracesAllHit) {
  const auto smooth = fbmField(513, 22);
  std::vector<float> z(size_t(smooth->nx()) * smooth->ny());
  for (uint32_t j = 0; j < smooth->ny(); ++j)
    for (uint32_t i = 0; i < smooth->nx(); ++i)
      z[size_t(j) * smooth->nx() + i] = std::floor(smooth->vertex(i, j).z / 0.008f) * 0.008f;
  const Heightfield hf(smooth->nx(), smooth->ny(), z.data(), smooth->placement());
  const Scenes scenes(device_.get(), hf);
  expectAllHit("terraces", hf, scenes, aimedRays(hf, watertightRays() / 2, 23));
}

// Steep rays (0.5 to 1.5 radians above the horizon) at vertices, where six triangles meet: a test that
// rounds the edge values around a vertex independently of each other lets some pass between all six.
TEST_F(Watertight, SteepRaysAtVerticesAllHit) {
  const auto hf = floatSineField();
  const Scenes scenes(device_.get(), *hf);
  expectAllHit("steep-vertex", *hf, scenes,
               aimedRays(*hf, watertightRays(), 18, {true, 0.5 * 180 / M_PI, 1.5 * 180 / M_PI, true}));
}

// The same rays through the wide walk's leaves for every instruction set the CPU has (the tests above
// take the widest).
TEST_F(Watertight, SteepRaysAtVerticesAllHitEveryWideIsa) {
  const auto hf = floatSineField();
  const std::vector<AimedRay> rays =
      aimedRays(*hf, watertightRays() / 4, 19, {true, 0.5 * 180 / M_PI, 1.5 * 180 / M_PI, true});
  for (detail::Isa isa : wideIsasOfThisCpu()) {
    detail::WalkConfig walk;
    walk.walk = detail::WalkConfig::Walk::Wide;
    walk.isa = isa;
    const Scenes scenes(device_.get(), *hf, walk);
    expectAllHit(std::string("steep-vertex-") + detail::isaName(isa), *hf, scenes, rays);
  }
}

// The ray of issue 18 that slipped through vertex (223, 155): Embree's mesh hits triangle 159167 (cell
// (223, 155), k=1) at t = 0.107638568.
TEST_F(Watertight, SteepRayAtVertex223x155Hits) {
  const auto hf = floatSineField();
  Ray r;
  r.org = {0x1.c9f044p-2f, 0x1.392744p-2f, 0x1.999998p-4f};
  r.dir = {-0x1.bba71cp-4f, -0x1.d4bc78p-6f, -0x1.fcc6e8p-1f};
  r.tnear = 0;
  r.tfar = 0x1.49c17cp-3f;
  // The oracle: the segment starts above the surface and ends below it, over the grid.
  const DRay d{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
  const DVec end = d.org + d.tfar * d.dir;
  ASSERT_GT(d.org.z, surfaceHeight(*hf, d.org.x, d.org.y));
  ASSERT_LT(end.z, surfaceHeight(*hf, end.x, end.y));
  const Scenes scenes(device_.get(), *hf);
  const std::array<uint32_t, 2> vertex{223, 155};
  for (const bool robust : {false, true})
    for (const Path path : {Path::Intersect1, Path::Occluded1}) {
      const std::string name = std::string(robust ? "robust " : "") + pathName(path);
      const TraceResult h = trace(scenes.dda(robust), {r}, path)[0];
      ASSERT_TRUE(h.hit) << name << ": " << describe(r) << "; " << bruteForceAlong(*hf, r);
      if (isOcclusion(path)) continue;
      EXPECT_NEAR(h.t, 0.107638568, 1e-6) << name;
      EXPECT_FALSE(impossibleHit(*hf, r, h)) << name << ": t " << hex(h.t) << " primID " << h.primID;
      const auto corners = gridCorners(*hf, h.primID);
      EXPECT_NE(std::find(corners.begin(), corners.end(), vertex), corners.end())
          << name << ": primID " << h.primID << " does not touch vertex (223, 155)";
    }
}

// ---- finite t ----

// Directions with denormal or tiny components: rdir = 1/dir overflows to infinity, and the hits' t reach
// about 1e38. The last four take t past the largest float from most origins: there the only right answer
// is a miss (no float t is the hit's), and a hit with a finite but clamped t counts as impossible.
const std::vector<Vec3> kTinyDirections{{1e-40f, -1e-40f, -1e-38f}, {0, 0, -1e-38f},
                                        {1e-30f, 1e-30f, -1e-38f},  {-1e-39f, 0, -1e-38f},
                                        {0, 1e-41f, -1e-37f},       {1e-45f, -1e-45f, -1e-38f},
                                        {-3e-39f, 2e-39f, -5e-39f}, {1e-38f, 1e-38f, -1e-38f},
                                        {-1e-36f, 0, -1e-38f},      {0, 0, 1e-38f},
                                        {1e-40f, 1e-40f, 1e-38f},   {0, 0, -1e-45f},
                                        {1e-45f, 0, -1e-44f},       {0, -1e-44f, -1e-42f},
                                        {-1e-45f, 1e-45f, -1e-41f}};

TEST_F(Watertight, TinyDirectionsGiveFiniteTOrAMiss) {
  const auto hf = fbmField(65, 22);
  const Placement& p = hf->placement();
  const double relief = double(hf->maxHeight()) - hf->minHeight();
  util::SplitMix64 rng(9);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  // Origins over the grid: just above the surface, higher above it, and above the highest sample.
  std::vector<Ray> rays;
  for (int k = 0; k < 40; ++k) {
    const double x = p.x0 + uniform(0.02, 0.98) * p.dx * (hf->nx() - 1);
    const double y = p.y0 + uniform(0.02, 0.98) * p.dy * (hf->ny() - 1);
    const double above = k % 4 == 0 ? 1e-4 * relief : k % 4 == 1 ? 1e-2 * relief : k % 4 == 2 ? 0.3 * relief : -1;
    const double z = above > 0 ? surfaceHeight(*hf, x, y) + above : hf->maxHeight() + 0.2 * relief;
    for (const Vec3& d : kTinyDirections) {
      Ray r;
      r.org = {float(x), float(y), float(z)};
      r.dir = d;
      rays.push_back(r);
    }
  }
  const Scenes scenes(device_.get(), *hf);
  const auto hits = trace(scenes.dda(false), rays, Path::Intersect1);
  const auto occluded = trace(scenes.dda(false), rays, Path::Occluded1);
  uint64_t robustHits = 0, nonFinite = 0, impossible = 0, missed = 0, occlusionMissed = 0, falseOcclusion = 0;
  std::string ex;
  const auto note = [&](const std::string& what, const Ray& r, const BruteHit& bf, float t) {
    if (ex.size() > 3000) return;
    char b[64];
    std::snprintf(b, sizeof b, bf.hit ? "hit t %.9g" : "miss", bf.t);
    ex += what + ": " + describe(r) + "; brute force " + b + "; got t " + hex(t) + "\n";
  };
  for (size_t k = 0; k < rays.size(); ++k) {
    const Ray& r = rays[k];
    const DRay ray{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
    const BruteHit bf = bruteForceNearest(*hf, ray);
    const bool robust = robustHit(bf, ray, kTol);
    robustHits += robust;
    if (hits[k].hit && !std::isfinite(hits[k].t)) {
      ++nonFinite;
      note("non-finite t", r, bf, hits[k].t);
    } else if (hits[k].hit && impossibleHit(*hf, r, hits[k])) {
      ++impossible;
      note("impossible hit", r, bf, hits[k].t);
    } else if (robust && (!hits[k].hit || hits[k].t > bf.t + kTol * bf.plane.tRounding)) {
      ++missed;
      note("robust hit missed", r, bf, hits[k].t);
    }
    if (robust && !occluded[k].hit) {
      ++occlusionMissed;
      note("robust hit not occluded", r, bf, occluded[k].t);
    }
    // Occluded with nothing near: no triangle within rounding of a hit on the segment.
    if (occluded[k].hit && !bf.hit) {
      bool near = false;
      for (unsigned prim = 0; prim < hf->triangleCount() && !near; ++prim) {
        const PlaneHit h = intersectPlane(triangleVertices(*hf, prim), ray);
        near = h.valid && h.minBary() >= -kTol * h.baryRounding && h.t >= ray.tnear - kTol * h.tRounding;
      }
      if (!near) {
        ++falseOcclusion;
        note("occluded with nothing there", r, bf, occluded[k].t);
      }
    }
  }
  std::printf("[finite-t] rays %zu robust hits %" PRIu64 ": non-finite t %" PRIu64 ", impossible %" PRIu64
              ", robust missed %" PRIu64 ", not occluded %" PRIu64 ", falsely occluded %" PRIu64 "\n",
              rays.size(), robustHits, nonFinite, impossible, missed, occlusionMissed, falseOcclusion);
  std::fputs(ex.c_str(), stdout);
  EXPECT_EQ(nonFinite, 0u);
  EXPECT_EQ(impossible, 0u);
  EXPECT_EQ(missed, 0u);
  EXPECT_EQ(occlusionMissed, 0u);
  EXPECT_EQ(falseOcclusion, 0u);
  EXPECT_GT(robustHits, rays.size() / 4) << "too few hits to say anything";
}

// Rays from far outside the box with a horizontal component so small that its slab's bounds overflow to
// infinity (found by fuzz_geometry: the slab's pad made -inf + inf, a NaN that erased the other slabs'
// verdict, and a ray 5e7 away walked the grid and reported a hit). Every hit must be on its triangle and
// every robust one found, by both walks.
TEST_F(Watertight, OverflowingSlabsStillClipTheRay) {
  std::vector<float> heights(64);
  util::SplitMix64 rng(5);
  for (float& h : heights) h = float(0.1 + 7.8 * rng.uniform());
  const Heightfield hf(8, 8, heights.data(), Placement{0, 0, 1.0f / 7, 1.0f / 7});
  std::vector<Ray> rays;
  for (int k = 0; k < 400; ++k) {
    // Half from far off the grid in x (a miss), half from above it (a hit straight down, nearly).
    const bool far = k % 2 == 0;
    const double ox = far ? 4.9e7 * (k % 4 == 0 ? 1 : -1) : rng.uniform(), oy = far ? 5.3e7 : rng.uniform();
    // Scaled with the direction to float's range (its largest part to [1, 2): 2^-46 here), 1.2e-38 to
    // 1.5e-31: 1 / tiny is finite, but 5e7 / tiny is not.
    const float tiny = float(std::ldexp(1.0 + rng.uniform(), -57 - int(rng.uniform() * 22)));
    Ray r;
    r.org = {float(ox), float(oy), float(10 + 5.3e7 * (k % 3 == 0))};
    r.dir = {float((far ? 5.3e7 : 1e-3) * (rng.uniform() - 0.5)), k % 4 < 2 ? tiny : -tiny, -1.3e14f};
    rays.push_back(r);
  }
  for (const auto walk : {detail::WalkConfig::Walk::Wide, detail::WalkConfig::Walk::Scalar}) {
    detail::WalkConfig config;
    config.walk = walk;
    const Scenes scenes(device_.get(), hf, config);
    const auto hits = trace(scenes.dda(false), rays, Path::Intersect1);
    uint64_t impossible = 0, missed = 0, robust = 0;
    std::string ex;
    for (size_t k = 0; k < rays.size(); ++k) {
      const Ray& r = rays[k];
      const DRay ray{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
      const BruteHit bf = bruteForceNearest(hf, ray);
      robust += robustHit(bf, ray, kTol);
      if (hits[k].hit && impossibleHit(hf, r, hits[k])) {
        ++impossible;
        if (ex.size() < 1000) ex += "impossible hit: " + describe(r) + "\n";
      } else if (robustHit(bf, ray, kTol) && !hits[k].hit) {
        ++missed;
        if (ex.size() < 1000) ex += "robust hit missed: " + describe(r) + "\n";
      }
    }
    const char* name = walk == detail::WalkConfig::Walk::Wide ? "wide" : "scalar";
    std::printf("[overflowing slabs] %s walk: rays %zu robust hits %" PRIu64 ": impossible %" PRIu64
                ", robust missed %" PRIu64 "\n",
                name, rays.size(), robust, impossible, missed);
    EXPECT_EQ(impossible, 0u) << name << "\n" << ex;
    EXPECT_EQ(missed, 0u) << name << "\n" << ex;
    EXPECT_GT(robust, rays.size() / 4) << name << ": too few hits to say anything";
  }
}

// Rays whose origin and direction are both subnormal, at a grid corner at the origin (found by
// fuzz_geometry): the triangle test's products underflow, so t carries an absolute rounding of the
// subnormal spacing on top of the relative one (PlaneHit's underflow term). Every hit must still be
// finite and on its triangle within that rounding, and occluded must agree. No such hit is robust (the
// barycentrics are as small as the ray), so the test asks for hits the brute force also has. Embree's
// triangle mesh is traced beside it for the record: it reports some of these hits with t = NaN.
TEST_F(Watertight, SubnormalRaysGiveHitsWithinUnderflowRounding) {
  const std::vector<float> heights{0, 3, 1, 0, 0.5f, 0.53125f};
  const Heightfield hf(2, 3, heights.data(), Placement{0, 0, 1, 0.5f});
  util::SplitMix64 rng(21);
  std::vector<Ray> rays;
  for (const float scale : {0x1p-110f, 0x1p-126f, 0x1p-134f, 0x1p-140f}) {
    for (int k = 0; k < 200; ++k) {
      // A target on the surface and an origin above it, both within `scale` of the corner.
      const double tx = scale * rng.uniform(), ty = scale * rng.uniform();
      const double ox = scale * rng.uniform(), oy = scale * rng.uniform();
      const double oz = surfaceHeight(hf, ox, oy) + scale * (0.05 + 2 * rng.uniform());
      Ray r;
      r.org = {float(ox), float(oy), float(oz)};
      r.dir = {float(tx - ox), float(ty - oy), float(surfaceHeight(hf, tx, ty) - oz)};
      if (k % 5 == 0) r.dir = {r.dir.x, 0, 0};  // along x, as the fuzzer's ray
      rays.push_back(r);
    }
  }
  const Scenes scenes(device_.get(), hf);
  const auto hits = trace(scenes.dda(false), rays, Path::Intersect1);
  const auto occluded = trace(scenes.dda(false), rays, Path::Occluded1);
  const auto mesh = trace(scenes.mesh(false), rays, Path::Intersect1);
  uint64_t sharedHits = 0, impossible = 0, occlusionDisagrees = 0, meshNonFinite = 0;
  std::string ex;
  for (size_t k = 0; k < rays.size(); ++k) {
    const Ray& r = rays[k];
    const BruteHit bf = bruteForceNearest(hf, {toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar});
    sharedHits += bf.hit && hits[k].hit;
    meshNonFinite += mesh[k].hit && !std::isfinite(mesh[k].t);
    occlusionDisagrees += occluded[k].hit != hits[k].hit;
    if (hits[k].hit && impossibleHit(hf, r, hits[k])) {
      ++impossible;
      if (ex.size() < 2000) ex += "impossible hit: " + describe(r) + "; got t " + hex(hits[k].t) + "\n";
    }
  }
  std::printf("[subnormal] rays %zu hits the brute force has %" PRIu64 ": impossible %" PRIu64
              ", occluded disagrees %" PRIu64 "; Embree's mesh: %" PRIu64 " hits with a non-finite t\n",
              rays.size(), sharedHits, impossible, occlusionDisagrees, meshNonFinite);
  std::fputs(ex.c_str(), stdout);
  EXPECT_EQ(impossible, 0u);
  EXPECT_EQ(occlusionDisagrees, 0u);
  EXPECT_GT(sharedHits, rays.size() / 2) << "too few hits to say anything";
}

// Rays of a tiny direction from a subnormal distance, towards a vertex at the grid's edge (found by
// fuzz_geometry on this grid: cells of 5.6e10 by 4e-28, the ray along y). t = distance / |dir| is a normal
// float; a walk that took the direction to 1 would hold distance / 1, a subnormal of a few bits (t off by
// 1.1e-5 relative). Every ray must hit, at the exact t within rounding, wide and scalar walks alike.
TEST_F(Watertight, TinyRaysFromASubnormalDistanceKeepTheirT) {
  const float h = 0x1.a2a2a2p+35f;
  const std::vector<float> heights{0, h, h, h, h, 0x1.a2a2b6p+35f};
  const Heightfield hf(3, 2, heights.data(), Placement{0, 0, 0x1.a2faa2p+35f, 0x1.fea2a2p-92f});
  std::vector<Ray> rays;
  std::vector<double> exact;
  for (int distance = -149; distance <= -127; distance += 2) {
    for (int dir = -140; dir <= -100; dir += 4) {
      Ray r;
      r.org = {0, -std::ldexp(1.8984375f, distance), 0};
      r.dir = {0, std::ldexp(1.998f, dir), 0};
      rays.push_back(r);
      exact.push_back(-double(r.org.y) / double(r.dir.y));
    }
  }
  for (const auto walk : {detail::WalkConfig::Walk::Wide, detail::WalkConfig::Walk::Scalar}) {
    detail::WalkConfig config;
    config.walk = walk;
    const Scenes scenes(device_.get(), hf, config);
    const auto hits = trace(scenes.dda(false), rays, Path::Intersect1);
    for (size_t k = 0; k < rays.size(); ++k) {
      ASSERT_TRUE(hits[k].hit) << describe(rays[k]);
      EXPECT_LE(std::abs(hits[k].t - exact[k]), floatTRounding(exact[k]))
          << describe(rays[k]) << ": t " << hex(hits[k].t) << ", exactly " << exact[k];
      EXPECT_FALSE(impossibleHit(hf, rays[k], hits[k])) << describe(rays[k]);
    }
  }
}

// Rays in the plane of one of a cell's triangles, to rounding, on grids of cells far longer than wide
// (found by fuzz_geometry: cells of 5.6e10 by 4e-28, a ray along the sloped triangle of the first cell).
// Such a ray meets the triangle along a segment, and the triangle test's t = T / den is a ratio of two
// rounding errors: it put the hit at t = 0.5, off the grid, on no triangle. Every hit must lie on its
// triangle (the brute force's plane hit, or for a ray exactly in the plane in double, its point), by both
// walks, and the fuzzer's ray must still hit.
TEST_F(Watertight, RaysInATrianglesPlaneHitOnIt) {
  struct Case {
    std::vector<float> heights;
    Placement placement;
    std::vector<Ray> rays;
  };
  std::vector<Case> cases;
  Ray found;
  found.org = {-0x1.fd58d8p+36f, -0x1.fea2a2p-92f, 0x1.6e8decp+36f};
  found.dir = {0x1.a2faa2p+37f, 0x1.fea2a2p-91f, -0x1.3a79d8p+36f};
  found.tfar = 2;
  const float hLow = 0x1.a0a0ap+33f;
  cases.push_back({{0x1.a2a2p+35f, 0x1.a2a2a2p+33f, hLow, hLow, hLow, hLow},
                   Placement{0, 0, 0x1.a2faa2p+35f, 0x1.fea2a2p-92f},
                   {found}});
  // The same shape at other scales and slopes. Triangle 1 of cell (0, 0) (p00, p11, p01, with h11 = h01)
  // is the plane z = h00 + (h01 - h00) y / dy; the rays run in it (y a multiple of dy, as the fuzzer's),
  // from before the grid in x, every value rounded to float.
  util::SplitMix64 rng(29);
  for (int c = 0; c < 24; ++c) {
    const double dx = std::ldexp(1.0 + rng.uniform(), 10 + int(rng.uniform() * 27));
    const double dy = std::ldexp(1.0 + rng.uniform(), -100 + int(rng.uniform() * 60));
    const double h00 = dx * (0.5 + rng.uniform()), h01 = h00 * rng.uniform();
    Case k{{float(h00), float(h00 * rng.uniform()), float(h01), float(h01), float(h01), float(h01)},
           Placement{0, 0, float(dx), float(dy)},
           {}};
    const double slope = double(k.heights[3]) - double(k.heights[0]);  // z per dy
    for (int r = 0; r < 40; ++r) {
      // Through the point (fa dx, ya dy) of the triangle (ya >= fa) at t0, in steps of a quarter of dy.
      const double fa = 0.5 * rng.uniform(), ya = fa + (1 - fa) * rng.uniform(), t0 = 0.25 + 1.5 * rng.uniform();
      const double n = 0.25 * (1 + int(rng.uniform() * 16)), dirX = dx * (1 + 4 * rng.uniform());
      Ray ray;
      ray.org = {float(fa * dx - t0 * dirX), float((ya - t0 * n) * k.placement.dy),
                 float(k.heights[0] + (ya - t0 * n) * slope)};
      ray.dir = {float(dirX), float(n * k.placement.dy), float(n * slope)};
      ray.tfar = 2;
      k.rays.push_back(ray);
    }
    cases.push_back(std::move(k));
  }
  for (const auto walk : {detail::WalkConfig::Walk::Wide, detail::WalkConfig::Walk::Scalar}) {
    detail::WalkConfig config;
    config.walk = walk;
    const char* name = walk == detail::WalkConfig::Walk::Wide ? "wide" : "scalar";
    uint64_t rays = 0, hitCount = 0, impossible = 0;
    std::string ex;
    for (size_t c = 0; c < cases.size(); ++c) {
      const Heightfield hf(3, 2, cases[c].heights.data(), cases[c].placement);
      const Scenes scenes(device_.get(), hf, config);
      const auto hits = trace(scenes.dda(false), cases[c].rays, Path::Intersect1);
      if (c == 0) EXPECT_TRUE(hits[0].hit) << name << ": the fuzzer's ray";
      for (size_t k = 0; k < hits.size(); ++k) {
        ++rays;
        if (!hits[k].hit) continue;
        ++hitCount;
        if (impossibleHit(hf, cases[c].rays[k], hits[k])) {
          ++impossible;
          if (ex.size() < 2000)
            ex += "impossible hit: " + describe(cases[c].rays[k]) + "; got t " + hex(hits[k].t) + "\n";
        }
      }
    }
    std::printf("[in a triangle's plane] %s walk: rays %" PRIu64 " hits %" PRIu64 ": impossible %" PRIu64 "\n", name,
                rays, hitCount, impossible);
    EXPECT_EQ(impossible, 0u) << name << "\n" << ex;
    // Most miss, as Embree's mesh does: in its plane to rounding, the projected triangle is a sliver.
    EXPECT_GT(hitCount, rays / 8) << name << ": too few hits to say anything";
  }
}

}  // namespace
}  // namespace hfe::test
