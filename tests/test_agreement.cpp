// The contract: newHeightfieldGeometry (DDA) returns, ray by ray, what newTriangleGeometry (Embree's own
// BVH over pbrt's split) returns, through every Embree query path. Allowed exceptions (shared edges,
// grazing within rounding) are classified by the brute force and must be rare.
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>
#include <hfembree/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/agreement.h"
#include "support/brute_force.h"
#include "support/shared_data.h"
#include "support/terrains.h"
#include "util/rng.h"

namespace hfe::test {
namespace {

// Outside the ray sets aimed at vertices and grid lines, shared-edge and grazing cases must each stay
// below this fraction of the rays. Measured: at most 1.6e-5 (far1e6 shared edges, 4 of 245586 rays).
constexpr double kRare = 5e-5;

struct RaySet {
  std::string name;
  std::vector<Ray> rays;
  // Sets aimed at vertices and grid lines on purpose have their own, per-set bounds; the generic sets are
  // bounded together (kRare of all their rays), since a single case in a few thousand rays says nothing.
  bool generic = true;
  double maxSharedEdge = 1, maxGrazing = 1;
};

// Runs cases and keeps the totals the rarity bounds apply to.
class Tally {
 public:
  explicit Tally(std::string name) : name_(std::move(name)) {}
  void run(const ScenePair& scenes, const RaySet& set, Path path) {
    const std::string full = name_ + "." + set.name + "." + pathName(path);
    const AgreementStats s = compareScenes(scenes, set.rays, path);
    report(full, s);
    expectAgreement(full, s, set.maxSharedEdge, set.maxGrazing);
    (set.generic ? generic_ : special_).add(s);
  }
  ~Tally() {
    report(name_ + ".generic", generic_);
    expectAgreement(name_ + ".generic", generic_, kRare, kRare);
    if (special_.rays) report(name_ + ".vertex+gridline", special_);
  }

 private:
  std::string name_;
  AgreementStats generic_, special_;
};

// The ray sets every terrain is tested with; n is the size of the larger sets.
std::vector<RaySet> raySets(const Heightfield& hf, int n, uint64_t seed) {
  std::vector<RaySet> sets;
  sets.push_back({"camera", cameraRays(hf, n, seed + 1)});
  sets.push_back({"topdown", topDownRays(hf, n / 2, seed + 2)});
  sets.push_back({"grazing", grazingRays(hf, n / 2, seed + 3)});
  sets.push_back({"random", randomRays(hf, n / 2, seed + 4)});
  sets.push_back({"axis", axisParallelRays(hf, n / 2, seed + 5)});
  sets.push_back({"vertical", verticalRays(hf, n / 4, seed + 6)});
  sets.push_back({"inside", insideRays(hf, n / 4, seed + 7)});
  sets.push_back({"below", belowSurfaceRays(hf, n / 4, seed + 8)});
  sets.push_back({"segment", segmentRays(hf, n / 2, seed + 9)});
  // Aimed at shared vertices and edges: every hit may legitimately be reported on any adjacent triangle,
  // and float rounding decides whether the ray slips through at a vertex. On a small grid most vertices
  // and lines are on the border, i.e. on the silhouette (hf4x4: 15 % grazing); the bound only keeps the
  // classifier from accepting everything.
  sets.push_back({"vertex", vertexRays(hf, n / 4, seed + 10), false, 1.0, 0.25});
  sets.push_back({"gridline", gridLineRays(hf, n / 4, seed + 11), false, 1.0, 0.25});
  return sets;
}

// A light above the terrain and one low over its horizon, for shadow rays.
std::vector<Vec3> lights(const Heightfield& hf) {
  const Bounds b = hf.bounds();
  const float cx = 0.5f * (b.lower.x + b.upper.x), cy = 0.5f * (b.lower.y + b.upper.y);
  const float L = std::max(b.upper.x - b.lower.x, b.upper.y - b.lower.y);
  const float H = std::max(b.upper.z - b.lower.z, 0.05f * L);
  return {{cx + 0.3f * L, cy + 0.5f * L, b.upper.z + 1.5f * L}, {cx - 2.0f * L, cy + 0.7f * L, b.upper.z + 0.15f * H}};
}

// Every ray set through rtcIntersect1 and rtcOccluded1, a subset through the packet paths, and shadow
// rays from the hits through all occlusion paths.
void checkTerrain(const std::string& name, RTCDevice device, const Heightfield& hf, int n, uint64_t seed,
                  SceneSetup setup = {}) {
  setup.heightfields = {&hf};
  const ScenePair scenes(device, setup);
  Tally tally(name);
  const auto sets = raySets(hf, n, seed);
  for (const RaySet& set : sets) {
    tally.run(scenes, set, Path::Intersect1);
    tally.run(scenes, set, Path::Occluded1);
  }
  // Packets: camera, random, axis-parallel and vertex rays (sets 0, 3, 4, 9).
  for (int k : {0, 3, 4, 9}) {
    RaySet sub = sets[k];
    sub.rays.resize(std::min<size_t>(sub.rays.size(), n / 4));
    for (Path p :
         {Path::Intersect4, Path::Intersect8, Path::Intersect16, Path::Occluded4, Path::Occluded8, Path::Occluded16})
      tally.run(scenes, sub, p);
  }
  int l = 0;
  for (const Vec3& light : lights(hf)) {
    const RaySet shadow{"shadow" + std::to_string(l++), shadowRays(scenes.bvh(), sets[0].rays, light)};
    for (Path p : {Path::Occluded1, Path::Occluded4, Path::Occluded8, Path::Occluded16}) tally.run(scenes, shadow, p);
  }
}

// An n x n fBm field on [0, n-1]^2, by default with 40 % sea.
Heightfield fbmField(uint32_t n, uint64_t seed, float amplitude, float sea = 0.4f) {
  return fbmHeightfield(n, n, seed, amplitude, sea, Placement{0, 0, 1, 1});
}

class Agreement : public DeviceTest {};

TEST_F(Agreement, Fbm1000WithSea) {
  const Heightfield hf = fbmField(1000, 7, 150);
  checkTerrain("fbm1000sea", device_.get(), hf, 40000, 100);
}

// 16-bit heights: the mesh and the DDA decode the same samples, so the contract holds unchanged.
TEST_F(Agreement, Fbm500Quantized16) {
  const uint32_t n = 500;
  const auto h = fbmHeights(n, n, 11, 150, 0.4f);
  const Heightfield hf = quantizeHeightsLossy(Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
  ASSERT_TRUE(hf.isQuantized());
  checkTerrain("fbm500q16", device_.get(), hf, 20000, 150);
}

// Integer heights as an SRTM tile has them (offset -500 m, 1 m steps), far from the origin.
TEST_F(Agreement, Integer16FarFromOrigin) {
  const uint32_t n = 200;
  const auto h = fbmHeights(n, n, 12, 3000, 0.2f);
  std::vector<uint16_t> q(h.size());
  for (size_t k = 0; k < h.size(); ++k) q[k] = uint16_t(std::lround(h[k] + 3000));
  const Heightfield hf(n, n, q.data(), Quantization{-3000, 1}, Placement{4.0e5f, -2.5e5f, 30, 30});
  checkTerrain("int16far", device_.get(), hf, 12000, 160);
}

TEST_F(Agreement, FarFromOrigin) {
  const uint32_t n = 200;
  const auto h = fbmHeights(n, n, 11, 20, 0.2f);
  const Heightfield hf(n, n, h.data(), Placement{1e6f, 1e6f, 1, 1});
  checkTerrain("far1e6", device_.get(), hf, 16000, 200);
}

TEST_F(Agreement, TinySpacing) {
  const uint32_t n = 150;
  const auto h = fbmHeights(n, n, 12, 150 * 1e-4f * 0.1f, 0.3f);
  const Heightfield hf(n, n, h.data(), Placement{-3e-3f, 2e-3f, 1e-4f, 1e-4f});
  checkTerrain("spacing1e-4", device_.get(), hf, 16000, 300);
}

TEST_F(Agreement, HugeSpacing) {
  const uint32_t n = 150;
  const auto h = fbmHeights(n, n, 13, 150 * 1e4f * 0.1f, 0.3f);
  const Heightfield hf(n, n, h.data(), Placement{-5e5f, 1e5f, 1e4f, 1e4f});
  checkTerrain("spacing1e4", device_.get(), hf, 16000, 400);
}

TEST_F(Agreement, NonSquareAnisotropic) {
  const auto h = fbmHeights(301, 97, 14, 8, 0.0f);
  const Heightfield hf(301, 97, h.data(), Placement{-12.5f, 3.25f, 0.25f, 1.5f});
  checkTerrain("aniso301x97", device_.get(), hf, 16000, 500);
}

TEST_F(Agreement, InsideAnInstance) {
  const Heightfield hf = fbmField(128, 15, 12, 0.25f);
  SceneSetup setup;
  setup.heightfields = {&hf};
  setup.instanced = true;
  setup.instanceID = 5;
  // Rotation by 30 degrees about z, non-uniform scale, a shear and a translation.
  const float c = std::cos(0.5236f), s = std::sin(0.5236f);
  setup.objectToWorld = {2 * c, 2 * s, 0, -1.5f * s, 1.5f * c, 0.2f, 0, 0, 3, 1000, -50, 20};
  const ScenePair scenes(device_.get(), setup);
  Tally tally("instance");
  for (const RaySet& objectSet : raySets(hf, 12000, 600)) {
    RaySet set = objectSet;
    set.rays = transformRays(objectSet.rays, setup.objectToWorld);
    for (Path p : kAllPaths) tally.run(scenes, set, p);
  }
}

TEST_F(Agreement, TwoHeightfieldsInOneScene) {
  const auto ha = fbmHeights(128, 128, 16, 10, 0.3f);
  const auto hb = fbmHeights(96, 80, 17, 10, 0.0f);
  const Heightfield a(128, 128, ha.data(), Placement{0, 0, 1, 1});
  // Overlapping a in xy, rotated grid spacing, so each occludes the other somewhere.
  const Heightfield b(96, 80, hb.data(), Placement{40.5f, 30.25f, 0.75f, 1.25f});
  SceneSetup setup;
  setup.heightfields = {&a, &b};
  setup.geomIDs = {3, 7};
  const ScenePair scenes(device_.get(), setup);
  uint64_t hitsB = 0;
  Tally tally("two");
  for (const RaySet& set : raySets(a, 12000, 700))
    for (Path p : kAllPaths) {
      tally.run(scenes, set, p);
      if (p == Path::Intersect1)
        for (const TraceResult& r : trace(scenes.bvh(), set.rays, p)) hitsB += r.hit && r.geomID == 7;
    }
  EXPECT_GT(hitsB, 1000u) << "the second heightfield should be hit often enough to matter";
}

TEST_F(Agreement, FilterRejectingOddPrimIDs) {
  const Heightfield hf = fbmField(160, 18, 15, 0.3f);
  SceneSetup setup;
  setup.heightfields = {&hf};
  setup.rejectOddPrimIDs = true;
  const ScenePair filtered(device_.get(), setup);
  SceneSetup plain;
  plain.heightfields = {&hf};
  const ScenePair unfiltered(device_.get(), plain);
  uint64_t rejectedFirst = 0;
  Tally tally("filter");
  for (const RaySet& set : raySets(hf, 12000, 800)) {
    // Rays through a vertex slip between the accepted triangles of its fan as often as not: only the
    // generic sets say something about the filter.
    if (!set.generic) continue;
    for (Path p : kAllPaths) tally.run(filtered, set, p);
    for (const TraceResult& r : trace(unfiltered.bvh(), set.rays, Path::Intersect1))
      rejectedFirst += r.hit && (r.primID & 1u);
  }
  // The filter must have turned many nearest hits into later ones, or the case proves nothing.
  EXPECT_GT(rejectedFirst, 5000u);
}

TEST_F(Agreement, FilterInTheIntersectContext) {
  const Heightfield hf = fbmField(160, 21, 15, 0.3f);
  SceneSetup setup;
  setup.heightfields = {&hf};
  setup.rejectOddPrimIDs = true;
  setup.filterInContext = true;
  const ScenePair scenes(device_.get(), setup);
  Tally tally("contextfilter");
  uint64_t hits = 0, oddHits = 0;
  for (const RaySet& set : raySets(hf, 8000, 850)) {
    if (!set.generic) continue;
    for (Path p : kAllPaths) tally.run(scenes, set, p);
    // Agreement alone would also hold if neither geometry ran the query's filter (Embree 4 runs it only
    // where asked): every hit of both must have passed it.
    for (RTCScene scene : {scenes.dda(), scenes.bvh()})
      for (Path p : {Path::Intersect1, Path::Intersect8})
        for (const TraceResult& r : trace(scene, set.rays, p, rejectOddFilter)) {
          hits += r.hit;
          oddHits += r.hit && (r.primID & 1u);
        }
  }
  EXPECT_GT(hits, 10000u);
  EXPECT_EQ(oddHits, 0u);
}

// The scalar walk (hf_bench's dda-scalar), which the levers below belong to.
TEST_F(Agreement, ScalarWalkAgrees) {
  const Heightfield hf = fbmField(600, 23, 80);
  SceneSetup setup;
  setup.walk.walk = detail::WalkConfig::Walk::Scalar;
  checkTerrain("scalar", device_.get(), hf, 12000, 940, setup);
}

// The wide walk for every instruction set this CPU has (the default picks the widest), float and 16-bit.
TEST_F(Agreement, EveryWideIsaAgrees) {
  const Heightfield hf = fbmField(300, 25, 40);
  const Heightfield quantized = quantizeHeightsLossy(fbmField(170, 26, 40));
  const Heightfield small = fbmField(40, 27, 10);  // the scalar walk's by default
  for (detail::Isa isa : wideIsasOfThisCpu()) {
    SceneSetup setup;
    setup.walk.walk = detail::WalkConfig::Walk::Wide;
    setup.walk.isa = isa;
    checkTerrain(std::string("wide-") + detail::isaName(isa), device_.get(), hf, 8000, 960, setup);
    checkTerrain(std::string("wide16-") + detail::isaName(isa), device_.get(), quantized, 6000, 970, setup);
    checkTerrain(std::string("wide-small-") + detail::isaName(isa), device_.get(), small, 4000, 980, setup);
  }
}

// The wide walk started at the root (WalkConfig::fastStart off, hf_bench's dda-rootstart) traces the same
// surface, float and 16-bit.
TEST_F(Agreement, WideWalkFromTheRootAgrees) {
  const Heightfield hf = fbmField(300, 36, 40);
  const Heightfield quantized = quantizeHeightsLossy(fbmField(170, 37, 40));
  SceneSetup setup;
  setup.walk.walk = detail::WalkConfig::Walk::Wide;
  setup.walk.fastStart = false;
  checkTerrain("wide-rootstart", device_.get(), hf, 8000, 1300, setup);
  checkTerrain("wide16-rootstart", device_.get(), quantized, 6000, 1310, setup);
}

// Tiled samples (WalkConfig::tiledSamples) for every instruction set, float and 16-bit, on grids whose
// tiles (4x4) and pages of tiles (32x32) the far edges cut: odd sizes, a grid narrower than one page.
TEST_F(Agreement, TiledSamplesAgree) {
  const Heightfield square = fbmField(300, 28, 40);
  const Heightfield tall = fbmHeightfield(170, 233, 29, 30, 0.4f, Placement{0, 0, 1, 1});
  const Heightfield thin = fbmHeightfield(1000, 37, 30, 40, 0.4f, Placement{0, 0, 1, 1});
  const Heightfield tall16 = quantizeHeightsLossy(fbmHeightfield(170, 233, 31, 30, 0.4f, Placement{0, 0, 1, 1}));
  const Heightfield thin16 = quantizeHeightsLossy(fbmHeightfield(37, 1000, 32, 40, 0.4f, Placement{0, 0, 1, 1}));
  for (detail::Isa isa : wideIsasOfThisCpu()) {
    SceneSetup setup;
    setup.walk.walk = detail::WalkConfig::Walk::Wide;
    setup.walk.isa = isa;
    setup.walk.tiledSamples = true;
    const std::string name = std::string("tiled-") + detail::isaName(isa);
    checkTerrain(name + "-300", device_.get(), square, 6000, 1200, setup);
    checkTerrain(name + "-170x233", device_.get(), tall, 5000, 1210, setup);
    checkTerrain(name + "-1000x37", device_.get(), thin, 5000, 1220, setup);
    checkTerrain(name + "-16bit-170x233", device_.get(), tall16, 5000, 1230, setup);
    checkTerrain(name + "-16bit-37x1000", device_.get(), thin16, 5000, 1240, setup);
  }
}

// Two traces' results bit for bit (a NaN is the same as itself, -0 is not +0).
bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameResult(const TraceResult& a, const TraceResult& b) {
  return a.active == b.active && a.untouched == b.untouched && a.hit == b.hit && sameBits(a.t, b.t) &&
         sameBits(a.u, b.u) && sameBits(a.v, b.v) && sameBits(a.ng[0], b.ng[0]) && sameBits(a.ng[1], b.ng[1]) &&
         sameBits(a.ng[2], b.ng[2]) && a.primID == b.primID && a.geomID == b.geomID && a.instID == b.instID;
}

// The tiles hold the very samples: the tiled walk's results are the row-major walk's, bit for bit.
TEST_F(Agreement, TiledSamplesGiveTheRowMajorWalksResults) {
  const Heightfield tall = fbmHeightfield(170, 233, 33, 30, 0.4f, Placement{0, 0, 1, 1});
  const Heightfield tall16 = quantizeHeightsLossy(fbmHeightfield(233, 170, 34, 30, 0.4f, Placement{0, 0, 1, 1}));
  for (const Heightfield* hf : {&tall, &tall16}) {
    SceneSetup rowMajor, tiled;
    rowMajor.walk.walk = tiled.walk.walk = detail::WalkConfig::Walk::Wide;
    tiled.walk.tiledSamples = true;
    rowMajor.heightfields = tiled.heightfields = {hf};
    const ScenePair a(device_.get(), rowMajor), b(device_.get(), tiled);
    for (const RaySet& set : raySets(*hf, 4000, 1250))
      for (Path p : {Path::Intersect1, Path::Occluded1, Path::Intersect16}) {
        const auto ra = trace(a.dda(), set.rays, p), rb = trace(b.dda(), set.rays, p);
        size_t differ = 0;
        for (size_t k = 0; k < ra.size(); ++k) differ += !sameResult(ra[k], rb[k]);
        EXPECT_EQ(differ, 0u) << set.name << " " << pathName(p) << (hf->isQuantized() ? " 16-bit" : " float");
      }
  }
}

// Heights with large regions at exactly one height each: fBm's sea (30 % of the samples), plateaus where
// it is cut at half its amplitude, and terraces every `step` below that (flat at heights inside their
// nodes' ranges, not only at their minimum).
std::vector<float> flatRegionHeights(uint32_t n, uint64_t seed, float amplitude, float step) {
  std::vector<float> h = fbmHeights(n, n, seed, amplitude, 0.3f);
  for (float& z : h) z = std::min(std::floor(z / step) * step, 0.5f * amplitude);
  return h;
}

// The heights that at least a 50th of the samples share: the planes of the flat regions.
std::vector<float> planeHeights(const Heightfield& hf) {
  std::map<float, size_t> count;
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i) ++count[hf.vertex(i, j).z];
  std::vector<float> planes;
  for (const auto& [h, c] : count)
    if (c * 50 >= size_t(hf.nx()) * hf.ny()) planes.push_back(h);
  return planes;
}

// Rays at those planes: lying in one (dz = 0, a quarter along an axis, some on a grid line), starting on
// one going up or down at slopes from 1e-6 to 1, grazing one from just above, straight down at a vertex or
// a point of a grid line, and aimed at a vertex in the plane.
std::vector<Ray> planeRays(const Heightfield& hf, int n, uint64_t seed) {
  const std::vector<float> planes = planeHeights(hf);
  util::SplitMix64 rng(seed);
  const auto uniform = [&](double lo, double hi) { return float(lo + (hi - lo) * rng.uniform()); };
  const auto index = [&](uint32_t count) { return uint32_t(rng.next() % count); };
  const Bounds b = hf.bounds();
  const float ext = std::max(b.upper.x - b.lower.x, b.upper.y - b.lower.y);
  const float slopes[] = {1e-6f, 1e-4f, 1e-2f, 0.3f, 1.0f};
  std::vector<Ray> rays;
  for (int k = 0; k < n; ++k) {
    const float h = planes[index(uint32_t(planes.size()))];
    const Vec3 v = hf.vertex(index(hf.nx()), index(hf.ny()));
    const float phi = uniform(0, 2 * M_PI);
    Vec3 along{std::cos(phi), std::sin(phi), 0};
    if (index(4) == 0) along = index(2) ? Vec3{index(2) ? 1.0f : -1.0f, 0, 0} : Vec3{0, index(2) ? 1.0f : -1.0f, 0};
    // Anywhere over the box (and a little beyond), or on a grid line or vertex.
    Vec3 org{uniform(b.lower.x - 0.05 * ext, b.upper.x + 0.05 * ext),
             uniform(b.lower.y - 0.05 * ext, b.upper.y + 0.05 * ext), h};
    const uint32_t where = index(4);
    if (where == 1) org.x = v.x;
    if (where == 2) org.y = v.y;
    if (where == 3) org.x = v.x, org.y = v.y;
    const float slope = slopes[index(5)];
    Ray r;
    switch (k % 6) {
      case 0: r.org = org, r.dir = along; break;
      case 1: r.org = org, r.dir = {along.x, along.y, slope}; break;
      case 2: r.org = org, r.dir = {along.x, along.y, -slope}; break;
      case 3: {  // from just above, meeting the plane within the box
        const float lift = ext * slope * 1e-2f;
        r.org = {org.x - along.x * 0.5f * ext, org.y - along.y * 0.5f * ext, h + lift};
        r.dir = {along.x, along.y, -2 * lift / ext};
        break;
      }
      case 4: r.org = {org.x, org.y, b.upper.z + 1}, r.dir = {0, 0, -1}; break;
      default: r.org = {org.x, org.y, h + ext * slope}, r.dir = {v.x - r.org.x, v.y - r.org.y, h - r.org.z}; break;
    }
    rays.push_back(r);
  }
  return rays;
}

// The wide walk with flat nodes met as planes (WalkConfig::flatNodes) against the mesh, and against the
// same walk without them, which must give every ray's result bit for bit, by every path: on terrains of
// sea, plateaus and terraces (float and 16-bit), entirely flat ones, and with rays in, on and along the
// planes. For every instruction set this CPU has.
TEST_F(Agreement, FlatNodesAgree) {
  const Heightfield regions(300, 300, flatRegionHeights(300, 31, 40, 4).data(), Placement{0, 0, 1, 1});
  const Heightfield regions16 = quantizeHeightsLossy(regions);
  const std::vector<float> level(size_t(200) * 170, 2.5f);
  const Heightfield flat(200, 170, level.data(), Placement{-30, 12, 0.75f, 1.25f});
  const std::vector<uint16_t> q(size_t(150) * 150, 777);
  const Heightfield flat16(150, 150, q.data(), Quantization{-3000, 1}, Placement{4.0e5f, -2.5e5f, 30, 30});
  ASSERT_TRUE(regions16.isQuantized());
  ASSERT_GE(planeHeights(regions).size(), 5u);
  uint64_t compared = 0;
  for (detail::Isa isa : wideIsasOfThisCpu()) {
    SceneSetup on;
    on.walk.walk = detail::WalkConfig::Walk::Wide;
    on.walk.isa = isa;
    SceneSetup off = on;
    off.walk.flatNodes = false;
    const std::string name = std::string("flat-") + detail::isaName(isa);
    checkTerrain(name + "-regions", device_.get(), regions, 6000, 1200, on);
    checkTerrain(name + "-regions16", device_.get(), regions16, 4000, 1210, on);
    int seed = 1220;
    for (const Heightfield* hf : {&regions, &regions16, &flat, &flat16}) {
      on.heightfields = off.heightfields = {hf};
      const ScenePair withPlanes(device_.get(), on), without(device_.get(), off);
      std::vector<std::vector<Ray>> sets;
      for (const RaySet& set : raySets(*hf, 3000, uint64_t(seed))) sets.push_back(set.rays);
      sets.push_back(planeRays(*hf, 6000, uint64_t(seed) + 1));
      seed += 10;
      for (const std::vector<Ray>& rays : sets)
        for (Path path : kAllPaths) {
          const std::vector<TraceResult> a = trace(withPlanes.dda(), rays, path), b = trace(without.dda(), rays, path);
          size_t differ = 0, first = 0;
          for (size_t k = 0; k < rays.size(); ++k)
            if (!sameResult(a[k], b[k]) && differ++ == 0) first = k;
          compared += rays.size();
          EXPECT_EQ(differ, 0u) << name << " " << hf->nx() << "x" << hf->ny() << " " << pathName(path) << ": ray "
                                << first << " of " << rays.size() << " (org " << rays[first].org.x << ", "
                                << rays[first].org.y << ", " << rays[first].org.z << " dir " << rays[first].dir.x
                                << ", " << rays[first].dir.y << ", " << rays[first].dir.z << "): t " << a[first].t
                                << " / " << b[first].t << ", primID " << a[first].primID << " / " << b[first].primID;
        }
    }
  }
  std::cout << "[flat] " << compared << " rays the same with flat nodes met as planes and without\n";
}

TEST_F(Agreement, BlockLevelsOffAgrees) {
  const Heightfield hf = fbmField(600, 22, 80);
  SceneSetup setup;
  setup.walk.walk = detail::WalkConfig::Walk::Scalar;
  setup.walk.blockLevels = false;
  checkTerrain("noblocks", device_.get(), hf, 8000, 950, setup);
}

TEST_F(Agreement, CellBoundsOffAgrees) {
  const Heightfield hf = fbmField(200, 19, 15);
  SceneSetup setup;
  setup.walk.walk = detail::WalkConfig::Walk::Scalar;
  setup.walk.cellBounds = false;
  checkTerrain("nocellbounds", device_.get(), hf, 8000, 900, setup);
}

// The hierarchy's other shapes trace the same surface.
// (The default is 2 up to 128 cells a side, 8 above: each grid here also runs the other shapes.)
TEST_F(Agreement, OtherHierarchyShapesAgree) {
  for (const uint32_t n : {100u, 300u}) {
    const Heightfield hf = fbmField(n, 24, 30);
    for (uint32_t finest : {2u, 4u, 8u}) {
      SceneSetup setup;
      setup.walk.walk = detail::WalkConfig::Walk::Scalar;
      setup.walk.finestBlockCells = finest;
      checkTerrain("finest" + std::to_string(finest) + " at " + std::to_string(n), device_.get(), hf, 6000,
                   1100 + finest + n, setup);
    }
  }
}

TEST_F(Agreement, ShadingNormalsAndStatsOnAgree) {
  const Heightfield hf = fbmField(200, 20, 15);
  SceneSetup setup;
  setup.options.shadingNormals = true;
  setup.options.collectStats = true;
  checkTerrain("normals+stats", device_.get(), hf, 8000, 1000, setup);
}

// The harness itself must see a wrong surface: the DDA of a field against the BVH of the same field with
// one sample raised by a tenth of a cell is a mismatch on the rays that hit near that sample, and only there.
TEST_F(Agreement, HarnessDetectsAWrongSurface) {
  const uint32_t n = 64;
  const auto h = fbmHeights(n, n, 23, 6, 0.0f);
  auto raised = h;
  raised[30 * n + 20] += 0.1f;
  const Heightfield a(n, n, h.data(), Placement{0, 0, 1, 1}), b(n, n, raised.data(), Placement{0, 0, 1, 1});
  SceneSetup sa, sb;
  sa.heightfields = {&a};
  sb.heightfields = {&b};
  const ScenePair pa(device_.get(), sa), pb(device_.get(), sb);
  // Straight down around sample (20, 30) and across the whole field.
  std::vector<Ray> rays = topDownRays(a, 4000, 5);
  for (int k = 0; k < 2000; ++k)
    rays.push_back({{19.0f + 0.001f * k, 29.3f + 0.0007f * k, 50}, {0.0f, 0.0f, -1}, 0, INFINITY});
  // Segments ending halfway between the two surfaces near the raised sample: occluded for one only.
  for (int k = 0; k < 400; ++k) {
    const float x = 19.7f + 0.0015f * k, y = 29.8f + 0.001f * k;
    const double za = surfaceHeight(a, x, y), zb = surfaceHeight(b, x, y);
    rays.push_back({{x, y, 50}, {0.0f, 0.0f, -1}, 0, float(50 - 0.5 * (za + zb))});
  }
  for (Path p : {Path::Intersect1, Path::Intersect16, Path::Occluded1}) {
    const AgreementStats wrong = compareResults(sb, rays, p, trace(pa.dda(), rays, p), trace(pb.bvh(), rays, p));
    const AgreementStats right = compareResults(sb, rays, p, trace(pb.dda(), rays, p), trace(pb.bvh(), rays, p));
    report(std::string("mutant.") + pathName(p), wrong);
    EXPECT_GT(wrong.mismatches(), isOcclusion(p) ? 100u : 500u) << pathName(p);
    EXPECT_EQ(right.mismatches(), 0u) << pathName(p);
  }
}

TEST_F(Agreement, Pbrt4x4) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/hf4x4.pbrt");
  const Heightfield hf = io::makeHeightfield(io::loadPbrtHeightfield(path.string()));
  checkTerrain("hf4x4", device_.get(), hf, 16000, 1100);
}

TEST_F(Agreement, PbrtLand64) {
  HFE_REQUIRE_SHARED(path, "scenes/cs348b/land.pbrt");
  const Heightfield hf = io::makeHeightfield(io::loadPbrtHeightfield(path.string()));
  checkTerrain("land64", device_.get(), hf, 24000, 1200);
}

TEST_F(Agreement, PugetSound1k) {
  HFE_REQUIRE_SHARED(path, "dem/ps_height_1k.png");
  // 0.1 m units, 160 m spacing (dem/SOURCES.md).
  io::RasterOptions options;
  options.heightScale = 0.1f;
  options.spacing = 160.0f;
  const Heightfield hf = io::makeHeightfield(io::loadImageHeightfield(path.string(), options));
  checkTerrain("ps1k", device_.get(), hf, 24000, 1300);
}

}  // namespace
}  // namespace hfe::test
