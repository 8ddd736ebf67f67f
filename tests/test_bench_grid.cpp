// hf_bench's grid method must trace the same triangles as the reference mesh (Embree's BVH over pbrt's
// split), with its hits mapped to the same primIDs; and its accuracy measure must tell an error from a
// hit on a shared edge.
#include "bench/accuracy.h"
#include "bench/grid_geometry.h"
#include "bench/methods.h"
#include "bench/rays.h"
#include "bench/trace.h"

#include "support/terrains.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace hfe::bench {
namespace {

struct Device {
  RTCDevice device = rtcNewDevice(nullptr);
  ~Device() { rtcReleaseDevice(device); }
};

std::unique_ptr<Heightfield> field(uint32_t nx, uint32_t ny) {
  return std::make_unique<Heightfield>(test::fbmHeightfield(nx, ny, 7, 0.1f, 0.3f));
}

std::vector<Hit> traceScene(RTCDevice device, RTCGeometry geometry, const RaySet& set) {
  RTCScene scene = rtcNewScene(device);
  rtcAttachGeometry(scene, geometry);
  rtcCommitScene(scene);
  std::vector<Hit> hits;
  traceRays(scene, set, 1, &hits);
  rtcReleaseScene(scene);
  return hits;
}

// Grid and mesh, ray by ray: same hit or miss, same pbrt primID, t within float rounding.
void expectGridMatchesMesh(const Heightfield& hf, uint32_t maxSide, size_t expectedGrids) {
  Device d;
  GridGeometry grid(d.device, hf, maxSide);
  EXPECT_EQ(grid.gridCount(), expectedGrids);
  RTCGeometry mesh = newTriangleGeometry(d.device, hf);
  for (const RaySet& set :
       {cameraRays(hf, 3000, 1), randomRays(hf, 3000, 2), grazingRays(hf, 2000, 3), topdownRays(hf, 2000, 4)}) {
    std::vector<Hit> g = traceScene(d.device, grid.geometry(), set);
    const std::vector<Hit> m = traceScene(d.device, mesh, set);
    size_t hits = 0;
    for (size_t n = 0; n < set.rays.size(); ++n) {
      ASSERT_EQ(g[n].hit(), m[n].hit()) << set.name << " ray " << n;
      if (!m[n].hit()) continue;
      ++hits;
      EXPECT_EQ(grid.pbrtPrimID(g[n].primID, g[n].u, g[n].v), m[n].primID) << set.name << " ray " << n;
      EXPECT_NEAR(g[n].t, m[n].t, 1e-5 * m[n].t) << set.name << " ray " << n;
    }
    EXPECT_GT(hits, set.rays.size() / 10) << set.name << ": the rays must mostly hit to test anything";
  }
  rtcReleaseGeometry(grid.geometry());
  rtcReleaseGeometry(mesh);
}

TEST(BenchGrid, OneGridMatchesTheTriangleMesh) { expectGridMatchesMesh(*field(97, 61), kMaxGridSide, 1); }

TEST(BenchGrid, SplitGridsMatchTheTriangleMesh) {
  // 40 x 23 vertices in grids of at most 9 a side: ceil(39/8) x ceil(22/8) = 5 x 3 grids sharing edges.
  expectGridMatchesMesh(*field(40, 23), 9, 15);
}

TEST(BenchGrid, RejectsAnImpossibleSideLimit) {
  Device d;
  EXPECT_THROW(GridGeometry(d.device, *field(8, 8), 1), Error);
  EXPECT_THROW(GridGeometry(d.device, *field(8, 8), 40000), Error);
}

TEST(BenchAccuracy, SharedEdgeIsExplainedAndFarTriangleIsNot) {
  const std::unique_ptr<Heightfield> hf = field(16, 16);
  // One ray straight down onto the diagonal of cell (5, 7): both its triangles hold the hit point.
  const Vec3 a = hf->vertex(5, 7), b = hf->vertex(6, 8);
  const float x = 0.5f * (a.x + b.x), y = 0.5f * (a.y + b.y);
  RaySet set{"down", false, {Ray{{x, y, 2.0f}, 0.0f, {0, 0, -1}, 1e30f}}};
  Device d;
  RTCGeometry mesh = newTriangleGeometry(d.device, *hf);
  const std::vector<Hit> ref = traceScene(d.device, mesh, set);
  rtcReleaseGeometry(mesh);
  ASSERT_TRUE(ref[0].hit());
  const unsigned cell = 2 * (7 * 15 + 5);
  ASSERT_EQ(ref[0].primID >> 1, cell >> 1);

  std::vector<Hit> other = ref;
  other[0].primID ^= 1u;  // the cell's other triangle: shares the diagonal the ray hit
  Accuracy acc = compareHits(*hf, set, other, ref);
  EXPECT_EQ(acc.primIDExplained, 1u);
  EXPECT_EQ(acc.primIDUnexplained, 0u);

  other[0].primID = 2 * (2 * 15 + 12);  // cell (12, 2): far away
  other[0].t = ref[0].t * 1.01f;
  acc = compareHits(*hf, set, other, ref);
  EXPECT_EQ(acc.primIDUnexplained, 1u);
  EXPECT_NEAR(acc.relDtMax, 0.01, 1e-6);

  other[0].t = Hit::kMiss;
  acc = compareHits(*hf, set, other, ref);
  EXPECT_EQ(acc.hitMissDisagreements, 1u);
  EXPECT_EQ(acc.bothHit, 0u);
}

TEST(BenchMethods, EveryMethodAgreesWithBvhOnASmallField) {
  const std::unique_ptr<Heightfield> hf = field(65, 65);
  Device d;
  util::MemoryMonitor monitor(d.device);
  const RaySet set = randomRays(*hf, 4000, 9);
  std::vector<Hit> ref;
  {
    const BuiltMethod bvh(d.device, monitor, *hf, Method::bvh());
    EXPECT_GT(bvh.embreeBytes(), int64_t(hf->triangleCount()) * 12) << "the monitor must see the index buffer";
    traceRays(bvh.scene(), set, 2, &ref);
  }
  // dda16 and dda16-tiled trace the field's 16-bit heights (quantized on purpose: a step is 1/65535 of the relief).
  const Heightfield hf16 = quantizeHeightsLossy(*hf);
  for (Method m : allMethods()) {
    const BuiltMethod built(d.device, monitor, tracesSixteenBit(m) ? hf16 : *hf, m);
    std::vector<Hit> hits;
    traceRays(built.scene(), set, 2, &hits);
    built.toPbrtPrimIDs(&hits);
    const Accuracy a = compareHits(*hf, set, hits, ref);
    if (!tracesSurface(m)) {
      // floor clips each ray to the box and returns: it must hit nothing.
      EXPECT_EQ(a.bothHit, 0u) << methodName(m);
      EXPECT_GT(a.hitMissDisagreements, 1000u) << methodName(m);
      continue;
    }
    EXPECT_LE(a.hitMissDisagreements, 2u) << methodName(m);
    EXPECT_LE(a.primIDUnexplained, 2u) << methodName(m);
    EXPECT_GT(a.bothHit, 1000u) << methodName(m);
    if (isDda(m))
      EXPECT_GE(built.libraryBytes(), int64_t(hf->sampleCount() * (tracesSixteenBit(m) ? 2 : 4))) << methodName(m);
  }
}

// hf_bench --packet: every ray traced in a packet of 4, 8 or 16 (the last one short: 3000 rays) gets what
// it gets alone; the DDA (its lanes walked one by one) bit for bit, Embree's BVH and grid within rounding.
TEST(BenchTrace, PacketsGiveEachRayItsSingleRayHit) {
  const std::unique_ptr<Heightfield> hf = field(300, 300);
  Device d;
  util::MemoryMonitor monitor(d.device);
  const BuiltMethod bvh(d.device, monitor, *hf, Method::bvh());
  std::vector<RaySet> sets{cameraRays(*hf, 3000, 1), randomRays(*hf, 3000, 2)};
  std::vector<Hit> cameraHits;
  traceRays(bvh.scene(), sets[0], 2, &cameraHits);
  sets.push_back(shadowRays(*hf, sets[0], cameraHits));
  for (Method m : {Method::dda(), Method::bvh(), Method::grid()}) {
    const BuiltMethod built(d.device, monitor, *hf, m);
    for (const RaySet& set : sets) {
      std::vector<Hit> single, packed;
      traceRays(built.scene(), set, 2, &single);
      built.toPbrtPrimIDs(&single);
      for (int packet : {4, 8, 16}) {
        traceRays(built.scene(), set, 2, &packed, packet);
        built.toPbrtPrimIDs(&packed);
        ASSERT_EQ(packed.size(), single.size());
        const std::string what = methodName(m) + " " + set.name + " packet " + std::to_string(packet);
        if (isDda(m)) {
          for (size_t n = 0; n < set.rays.size(); ++n) {
            EXPECT_EQ(packed[n].t, single[n].t) << what << " ray " << n;
            EXPECT_EQ(packed[n].u, single[n].u) << what << " ray " << n;
            EXPECT_EQ(packed[n].v, single[n].v) << what << " ray " << n;
            EXPECT_EQ(packed[n].primID, single[n].primID) << what << " ray " << n;
          }
          continue;
        }
        const Accuracy a = compareHits(*hf, set, packed, single);
        EXPECT_LE(a.hitMissDisagreements, 2u) << what;
        EXPECT_LE(a.primIDUnexplained, 2u) << what;
        if (!set.occlusion) EXPECT_GT(a.bothHit, 300u) << what;
      }
    }
  }
}

TEST(BenchMethods, Dda16NeedsSixteenBitHeights) {
  const std::unique_ptr<Heightfield> hf = field(17, 17);
  Device d;
  util::MemoryMonitor monitor(d.device);
  EXPECT_THROW(BuiltMethod(d.device, monitor, *hf, Method::dda16()), Error);
}

TEST(BenchMethods, MemoryEstimatesScaleWithTheSamples) {
  // bvh's ~164 B/sample held (more at its build peak), grid's ~30, the DDA's hierarchy alone (its heights
  // are the terrain's own).
  const MemoryEstimate bvh = estimateMemory(Method::bvh(), 1000000), grid = estimateMemory(Method::grid(), 1000000),
                       dda = estimateMemory(Method::dda(), 1000000);
  EXPECT_NEAR(bvh.heldPerSample, 164, 5);
  EXPECT_GE(bvh.peakPerSample, bvh.heldPerSample);
  EXPECT_EQ(bvh.peakBytes, bvh.peakPerSample * 1e6);
  EXPECT_NEAR(grid.heldPerSample, 30, 3);
  EXPECT_LT(dda.peakPerSample, 0.5);
}

}  // namespace
}  // namespace hfe::bench
