// The DDA geometry as an Embree citizen: traversal counters, options that must not change results, masks,
// enabling and detaching, and concurrent tracing. Results are compared with the triangle mesh or with
// the same geometry built otherwise.
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <tuple>
#include <utility>
#include <vector>

#include "core/embree_api.h"
#include "core/walk_config.h"
#include "support/agreement.h"
#include "support/terrains.h"

namespace hfe::test {
namespace {

// The terrain of these tests: n x n samples, relief about +-12, 30 % sea.
std::vector<float> terrainHeights(uint32_t n, uint64_t seed) { return fbmHeights(n, n, seed, 12, 0.3f); }

// One DDA geometry in one scene, released in the documented order.
// The DDA geometry's options with its traversal counters on.
GeometryOptions statsOn() {
  GeometryOptions options;
  options.collectStats = true;
  return options;
}

struct DdaScene {
  DdaScene(RTCDevice device, const Heightfield& hf, const GeometryOptions& options, const detail::WalkConfig& walk = {})
      : scene(rtcNewScene(device)), geometry(detail::newHeightfieldGeometry(device, hf, options, walk)) {
    rtcAttachGeometry(scene, geometry);
    rtcCommitScene(scene);
  }
  ~DdaScene() {
    rtcReleaseScene(scene);
    releaseHeightfieldGeometry(geometry);
  }
  RTCScene scene;
  RTCGeometry geometry;
};

bool sameBits(const TraceResult& a, const TraceResult& b) {
  return a.hit == b.hit && std::memcmp(&a.t, &b.t, sizeof a.t) == 0 && std::memcmp(&a.u, &b.u, sizeof a.u) == 0 &&
         std::memcmp(&a.v, &b.v, sizeof a.v) == 0 && std::memcmp(a.ng.data(), b.ng.data(), sizeof a.ng) == 0 &&
         a.primID == b.primID && a.geomID == b.geomID;
}

std::vector<Ray> mixedRays(const Heightfield& hf, int n) {
  std::vector<Ray> rays = cameraRays(hf, n, 1);
  for (const auto& more : {grazingRays(hf, n / 2, 2), randomRays(hf, n / 2, 3), insideRays(hf, n / 4, 4),
                           belowSurfaceRays(hf, n / 4, 5), segmentRays(hf, n / 4, 6)})
    rays.insert(rays.end(), more.begin(), more.end());
  return rays;
}

class EmbreeApi : public DeviceTest {};

TEST_F(EmbreeApi, TraversalStatsCountWhenOn) {
  const uint32_t n = 256;
  const auto h = terrainHeights(n, 31);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  DdaScene dda(device_.get(), hf, statsOn());
  EXPECT_EQ(traversalStats(dda.geometry).rays, 0u);

  // Straight down from above the box onto its interior: every ray overlaps the box and is counted once.
  std::vector<Ray> down = verticalRays(hf, 3000, 7);
  const Bounds b = hf.bounds();
  std::vector<Ray> inside;
  for (const Ray& r : down)
    if (r.dir.z < 0 && r.org.x > b.lower.x && r.org.x < b.upper.x && r.org.y > b.lower.y && r.org.y < b.upper.y)
      inside.push_back(r);
  ASSERT_GT(inside.size(), 1000u);
  trace(dda.scene, inside, Path::Intersect1);
  TraversalStats s = traversalStats(dda.geometry);
  EXPECT_EQ(s.rays, inside.size());
  // A vertical ray's walk is the one cell below its origin.
  EXPECT_GE(s.cellsVisited, inside.size());
  EXPECT_LE(s.cellsVisited, 2 * inside.size());
  EXPECT_LE(s.cellsPassed, s.cellsVisited);
  EXPECT_GT(s.triangleTests, 0u);

  resetTraversalStats(dda.geometry);
  s = traversalStats(dda.geometry);
  EXPECT_EQ(s.rays, 0u);
  EXPECT_EQ(s.cellsVisited, 0u);
  EXPECT_EQ(s.cellsPassed, 0u);
  EXPECT_EQ(s.triangleTests, 0u);

  // A ray set with misses and long walks, through every path.
  const auto rays = mixedRays(hf, 8000);
  for (Path p : kAllPaths) {
    resetTraversalStats(dda.geometry);
    trace(dda.scene, rays, p);
    s = traversalStats(dda.geometry);
    std::cout << "[stats] " << pathName(p) << ": rays " << s.rays << " cellsVisited " << s.cellsVisited
              << " cellsPassed " << s.cellsPassed << " triangleTests " << s.triangleTests << "\n";
    EXPECT_GT(s.rays, 0u) << pathName(p);
    EXPECT_LE(s.rays, rays.size()) << pathName(p);
    EXPECT_GE(s.cellsVisited, s.rays / 2) << pathName(p);
    EXPECT_LE(s.cellsPassed, s.cellsVisited) << pathName(p);
    EXPECT_GT(s.triangleTests, 0u) << pathName(p);
    // With cell bounds on, only cells whose range passed test their two triangles.
    EXPECT_LE(s.triangleTests, 2 * s.cellsPassed) << pathName(p);
  }
}

TEST_F(EmbreeApi, TraversalStatsStayZeroWhenOff) {
  const uint32_t n = 128;
  const auto h = terrainHeights(n, 32);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  DdaScene dda(device_.get(), hf, {});
  const auto rays = mixedRays(hf, 4000);
  for (Path p : kAllPaths) trace(dda.scene, rays, p);
  const TraversalStats s = traversalStats(dda.geometry);
  EXPECT_EQ(s.rays, 0u);
  EXPECT_EQ(s.cellsVisited, 0u);
  EXPECT_EQ(s.cellsPassed, 0u);
  EXPECT_EQ(s.triangleTests, 0u);
}

// Counters are atomic: the same rays traced from several threads add up to the serial counts.
TEST_F(EmbreeApi, TraversalStatsAreExactUnderConcurrency) {
  const uint32_t n = 200;
  const auto h = terrainHeights(n, 33);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  DdaScene dda(device_.get(), hf, statsOn());
  const auto rays = mixedRays(hf, 8000);
  const auto serialHits = trace(dda.scene, rays, Path::Intersect1);
  const TraversalStats serial = traversalStats(dda.geometry);
  resetTraversalStats(dda.geometry);
  std::vector<TraceResult> parallelHits(rays.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
    const std::vector<Ray> chunk(rays.begin() + r.begin(), rays.begin() + r.end());
    const auto hits = trace(dda.scene, chunk, Path::Intersect1);
    std::copy(hits.begin(), hits.end(), parallelHits.begin() + r.begin());
  });
  const TraversalStats parallel = traversalStats(dda.geometry);
  EXPECT_EQ(parallel.rays, serial.rays);
  EXPECT_EQ(parallel.cellsVisited, serial.cellsVisited);
  EXPECT_EQ(parallel.cellsPassed, serial.cellsPassed);
  EXPECT_EQ(parallel.triangleTests, serial.triangleTests);
  size_t differ = 0;
  for (size_t k = 0; k < rays.size(); ++k) differ += !sameBits(serialHits[k], parallelHits[k]);
  EXPECT_EQ(differ, 0u);
}

// The walk's levers only skip work that cannot hit: every hit is bit for bit the same with any one of them
// off, and the counters show the work each skips.
TEST_F(EmbreeApi, WalkLeversGiveIdenticalHits) {
  const uint32_t n = 400;
  const auto h = terrainHeights(n, 34);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  const auto rays = mixedRays(hf, 12000);
  using detail::WalkConfig;
  WalkConfig shipped;  // the scalar walk's, whose levers these are
  shipped.walk = detail::WalkConfig::Walk::Scalar;
  WalkConfig noCellBounds = shipped, noBlocks = shipped, neither = shipped, finest2 = shipped, finest4 = shipped,
             topStart = shipped, noTopLoop = shipped, noRisingExit = shipped;
  noCellBounds.cellBounds = false;
  noBlocks.blockLevels = false;
  neither.cellBounds = neither.blockLevels = false;
  finest2.finestBlockCells = 2;
  finest4.finestBlockCells = 4;
  topStart.lowStart = false;
  noTopLoop.topLevelLoop = false;
  noRisingExit.risingExit = false;
  DdaScene ref(device_.get(), hf, statsOn(), shipped);
  std::vector<std::vector<TraceResult>> refHits;
  for (Path p : kAllPaths) refHits.push_back(trace(ref.scene, rays, p));
  const TraversalStats refStats = traversalStats(ref.geometry);
  for (const WalkConfig* o :
       {&noCellBounds, &noBlocks, &neither, &finest2, &finest4, &topStart, &noTopLoop, &noRisingExit}) {
    DdaScene other(device_.get(), hf, statsOn(), *o);
    size_t differ = 0;
    for (size_t k = 0; k < std::size(kAllPaths); ++k) {
      const auto hits = trace(other.scene, rays, kAllPaths[k]);
      for (size_t i = 0; i < rays.size(); ++i) differ += !sameBits(hits[i], refHits[k][i]);
    }
    const TraversalStats s = traversalStats(other.geometry);
    std::cout << "[culling] cellBounds " << o->cellBounds << " blockLevels " << o->blockLevels << " finest "
              << o->finestBlockCells << " lowStart " << o->lowStart << " topLevelLoop " << o->topLevelLoop
              << " risingExit " << o->risingExit << ": cellsVisited " << s.cellsVisited << " triangleTests "
              << s.triangleTests << " (all on: " << refStats.cellsVisited << ", " << refStats.triangleTests << ")\n";
    EXPECT_EQ(differ, 0u) << "cellBounds " << o->cellBounds << " blockLevels " << o->blockLevels << " finest "
                          << o->finestBlockCells;
    EXPECT_EQ(s.rays, refStats.rays);
    // The counters show the work each lever skips. Where two walks step differently at a corner within
    // rounding, the corner rule tests one cell more in one or the other: a few cells in 12000 rays, so
    // "the same work" is within a thousandth (plus a corner).
    auto same = [](uint64_t a, uint64_t b) { return double(a > b ? a - b : b - a) <= 1e-3 * double(b) + 2; };
    if (!o->cellBounds) EXPECT_GT(s.triangleTests, refStats.triangleTests + refStats.triangleTests / 2);
    if (!o->blockLevels) EXPECT_GT(s.cellsVisited, refStats.cellsVisited + refStats.cellsVisited / 2);
    if (!o->lowStart) {  // the same walk, but with the descents a low start skips
      EXPECT_PRED2(same, s.cellsVisited, refStats.cellsVisited);
      EXPECT_PRED2(same, s.triangleTests, refStats.triangleTests);
      ASSERT_GE(refStats.blockLevels, 2);
      EXPECT_GT(s.blocksVisited[refStats.blockLevels - 1], refStats.blocksVisited[refStats.blockLevels - 1]);
    }
    if (!o->risingExit) {  // rising rays walk every cell to their finest block's edge: more cells, same tests
      EXPECT_GT(s.cellsVisited, refStats.cellsVisited);
      EXPECT_PRED2(same, s.triangleTests, refStats.triangleTests);
    }
    if (!o->topLevelLoop) {  // the same walk, its top-level steps taken by the general loop
      EXPECT_PRED2(same, s.cellsVisited, refStats.cellsVisited);
      EXPECT_PRED2(same, s.triangleTests, refStats.triangleTests);
      for (int l = 0; l < refStats.blockLevels; ++l) EXPECT_PRED2(same, s.blocksVisited[l], refStats.blocksVisited[l]);
    }
  }
}

// Prefetching the sample rows (on by default where the samples exceed 8 MiB, as both layouts do here)
// only reads ahead: every hit is bit for bit the same without it, and so is the work counted.
TEST_F(EmbreeApi, PrefetchingRowsChangesNoHit) {
  const uint32_t n = 2100;  // 17.6 MB of floats, 8.8 MB of 16-bit samples
  const auto h = terrainHeights(n, 36);
  const Heightfield floatField(n, n, h.data(), Placement{0, 0, 1, 1});
  float maxError = 0;
  const Heightfield quantized = quantizeHeightsLossy(floatField, &maxError);
  for (const Heightfield* hf : {&floatField, &quantized}) {
    ASSERT_GT(hf->sampleBytes(), size_t(8) << 20);
    detail::WalkConfig scalar, without;
    scalar.walk = without.walk = detail::WalkConfig::Walk::Scalar;
    without.prefetchSamples = false;
    DdaScene with(device_.get(), *hf, statsOn(), scalar), other(device_.get(), *hf, statsOn(), without);
    const auto rays = mixedRays(*hf, 6000);
    size_t differ = 0;
    for (Path p : kAllPaths) {
      const auto a = trace(with.scene, rays, p), b = trace(other.scene, rays, p);
      for (size_t i = 0; i < rays.size(); ++i) differ += !sameBits(a[i], b[i]);
    }
    EXPECT_EQ(differ, 0u) << (hf->isQuantized() ? "16-bit" : "float");
    const TraversalStats sa = traversalStats(with.geometry), sb = traversalStats(other.geometry);
    EXPECT_EQ(sa.cellsVisited, sb.cellsVisited);
    EXPECT_EQ(sa.triangleTests, sb.triangleTests);
    EXPECT_GT(sa.triangleTests, 0u);
  }
}

// finestBlockCells = 0 (the default) picks 2x2 finest blocks up to 128 cells a side and 8x8 above: the
// default walk does exactly the work of the explicit choice, and not that of the other one.
TEST_F(EmbreeApi, DefaultFinestBlocksFollowTheGridSize) {
  for (const auto& [n, expected, other] : {std::tuple{129u, 2u, 8u}, std::tuple{130u, 8u, 2u}}) {
    const auto h = terrainHeights(n, 37);
    const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
    const auto rays = mixedRays(hf, 3000);
    auto work = [&](uint32_t finest) {
      detail::WalkConfig walk;
      walk.walk = detail::WalkConfig::Walk::Scalar;
      walk.finestBlockCells = finest;
      DdaScene s(device_.get(), hf, statsOn(), walk);
      trace(s.scene, rays, Path::Intersect1);
      const TraversalStats st = traversalStats(s.geometry);
      return std::pair{st.cellsVisited, st.blocksVisited[0]};
    };
    EXPECT_EQ(work(0), work(expected)) << n << " samples a side";
    EXPECT_NE(work(0), work(other)) << n << " samples a side";
  }
}

// A walk configuration the walk is not built for is refused, never silently replaced by another.
TEST_F(EmbreeApi, UnsupportedWalkConfigurationsAreErrors) {
  const auto h = terrainHeights(16, 35);
  const Heightfield hf(16, 16, h.data(), Placement{0, 0, 1, 1});
  for (uint32_t bad : {1u, 3u, 16u}) {
    detail::WalkConfig walk;
    walk.walk = detail::WalkConfig::Walk::Scalar;
    walk.finestBlockCells = bad;
    EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, walk), Error) << bad;
  }
  detail::WalkConfig twoOff;
  twoOff.walk = detail::WalkConfig::Walk::Scalar;
  twoOff.cellBounds = twoOff.lowStart = false;
  EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, twoOff), Error);
  // The scalar walk's levers mean nothing to the wide walk: set there, they are an error, not ignored.
  detail::WalkConfig wideWithLever;
  wideWithLever.walk = detail::WalkConfig::Walk::Wide;
  wideWithLever.risingExit = false;
  EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, wideWithLever), Error);
  // Nor is an instruction set anything to the scalar walk.
  detail::WalkConfig scalarWithIsa;
  scalarWithIsa.walk = detail::WalkConfig::Walk::Scalar;
  scalarWithIsa.isa = detail::Isa::Sse2;
  EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, scalarWithIsa), Error);
  // Nor tiled samples, which only the wide walk reads.
  detail::WalkConfig scalarTiled;
  scalarTiled.walk = detail::WalkConfig::Walk::Scalar;
  scalarTiled.tiledSamples = true;
  EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, scalarTiled), Error);
  // Nor the wide walk's start at the root, nor its flat nodes off.
  for (auto lever : {&detail::WalkConfig::fastStart, &detail::WalkConfig::flatNodes}) {
    detail::WalkConfig scalarWithWideLever;
    scalarWithWideLever.walk = detail::WalkConfig::Walk::Scalar;
    scalarWithWideLever.*lever = false;
    EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, scalarWithWideLever), Error);
  }
}

// By default the grid picks the walk: the scalar one up to kScalarGridCells cells a side, the wide one
// above; each default does exactly the work of the walk forced.
TEST_F(EmbreeApi, DefaultWalkFollowsTheGridSize) {
  using Walk = detail::WalkConfig::Walk;
  const uint32_t small = detail::kScalarGridCells + 1, large = small + 1;  // samples a side
  for (const auto& [n, expected, other] :
       {std::tuple{small, Walk::Scalar, Walk::Wide}, std::tuple{large, Walk::Wide, Walk::Scalar}}) {
    const auto h = terrainHeights(n, 38);
    const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
    const auto rays = mixedRays(hf, 3000);
    auto work = [&](Walk walk) {
      detail::WalkConfig config;
      config.walk = walk;
      DdaScene s(device_.get(), hf, statsOn(), config);
      trace(s.scene, rays, Path::Intersect1);
      const TraversalStats st = traversalStats(s.geometry);
      return std::tuple{st.blockLevels, st.cellsVisited, st.blocksVisited[0]};
    };
    EXPECT_EQ(work(Walk::ByGrid), work(expected)) << n << " samples a side";
    EXPECT_NE(work(Walk::ByGrid), work(other)) << n << " samples a side";
  }
}

// Geometry masks, disabling and detaching behave as for any Embree geometry.
TEST_F(EmbreeApi, MaskDisableAndDetach) {
  const uint32_t n = 96;
  const auto h = terrainHeights(n, 35);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  const auto rays = cameraRays(hf, 3000, 9);
  DdaScene dda(device_.get(), hf, {});
  auto countHits = [&](RTCScene scene, unsigned mask) {
    int hits = 0;
    for (const Ray& r : rays) {
      RTCRayHit rh{};
      rh.ray = {r.org.x, r.org.y, r.org.z, r.tnear, r.dir.x, r.dir.y, r.dir.z, 0, r.tfar, mask, 0, 0};
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      hfe::rtc::Query().intersect(scene, rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    return hits;
  };
  const int all = countHits(dda.scene, ~0u);
  ASSERT_GT(all, 1000);
  if (rtcGetDeviceProperty(device_.get(), RTC_DEVICE_PROPERTY_RAY_MASK_SUPPORTED)) {
    rtcSetGeometryMask(dda.geometry, 0x2);
    rtcCommitGeometry(dda.geometry);
    rtcCommitScene(dda.scene);
    EXPECT_EQ(countHits(dda.scene, 0x1), 0);
    EXPECT_EQ(countHits(dda.scene, 0x2), all);
    rtcSetGeometryMask(dda.geometry, ~0u);
    rtcCommitGeometry(dda.geometry);
  }
  rtcDisableGeometry(dda.geometry);
  rtcCommitScene(dda.scene);
  EXPECT_EQ(countHits(dda.scene, ~0u), 0);
  rtcEnableGeometry(dda.geometry);
  rtcCommitScene(dda.scene);
  EXPECT_EQ(countHits(dda.scene, ~0u), all);

  // Detached and committed, a geometry may be released while its former scene lives on.
  RTCScene scene = rtcNewScene(device_.get());
  RTCGeometry g = newHeightfieldGeometry(device_.get(), hf, {});
  const unsigned id = rtcAttachGeometry(scene, g);
  rtcCommitScene(scene);
  EXPECT_EQ(countHits(scene, ~0u), all);
  rtcDetachGeometry(scene, id);
  rtcCommitScene(scene);
  releaseHeightfieldGeometry(g);
  EXPECT_EQ(countHits(scene, ~0u), 0);
  rtcReleaseScene(scene);
}

// The wide walk's instruction set as this CPU reports it. HFE_EXPECT_ISA (sse2, avx2, avx512) says which
// it must be: the qemu_nehalem tests (tests/core.cmake) set sse2, so that a run under an emulated CPU
// without AVX proves it took the SSE2 path rather than assuming it.
class Isa : public DeviceTest {};

TEST_F(Isa, ReportsWhatTheCpuHas) {
  const detail::Isa best = detail::bestIsa();
  std::cout << "[ isa      ] best " << detail::isaName(best) << "; avx2 "
            << (detail::isaSupported(detail::Isa::Avx2) ? "yes" : "no") << ", avx512 "
            << (detail::isaSupported(detail::Isa::Avx512) ? "yes" : "no") << "\n";
  EXPECT_NE(best, detail::Isa::Best);
  EXPECT_TRUE(detail::isaSupported(detail::Isa::Sse2));
  EXPECT_TRUE(detail::isaSupported(best));
  const char* expected = std::getenv("HFE_EXPECT_ISA");
  if (!expected || !*expected) return;
  EXPECT_STREQ(detail::isaName(best), expected) << "HFE_EXPECT_ISA";
  if (std::strcmp(expected, "sse2") == 0) {
    EXPECT_FALSE(detail::isaSupported(detail::Isa::Avx2));
    EXPECT_FALSE(detail::isaSupported(detail::Isa::Avx512));
  }
}

// Forcing a wide walk the CPU lacks is an hfe::Error, never a geometry that would fault on its first ray;
// one it has builds and traces as the default does. Under HFE_EXPECT_ISA=sse2 both wider sets must fail.
TEST_F(Isa, ForcingAnIsaTheCpuLacksIsAnError) {
  const uint32_t n = 100;  // above kScalarGridCells: the default is the wide walk
  const auto h = terrainHeights(n, 36);
  const Heightfield hf(n, n, h.data(), Placement{0, 0, 1, 1});
  const char* expected = std::getenv("HFE_EXPECT_ISA");
  const bool sse2Only = expected && std::strcmp(expected, "sse2") == 0;
  const std::vector<Ray> rays = mixedRays(hf, 200);
  const DdaScene reference(device_.get(), hf, {});
  const std::vector<TraceResult> want = trace(reference.scene, rays, Path::Intersect1);
  for (detail::Isa isa : {detail::Isa::Sse2, detail::Isa::Avx2, detail::Isa::Avx512}) {
    detail::WalkConfig walk;
    walk.walk = detail::WalkConfig::Walk::Wide;
    walk.isa = isa;
    if (sse2Only && isa != detail::Isa::Sse2) EXPECT_FALSE(detail::isaSupported(isa)) << detail::isaName(isa);
    if (!detail::isaSupported(isa)) {
      EXPECT_THROW(detail::newHeightfieldGeometry(device_.get(), hf, {}, walk), Error) << detail::isaName(isa);
      continue;
    }
    const DdaScene forced(device_.get(), hf, {}, walk);
    const std::vector<TraceResult> got = trace(forced.scene, rays, Path::Intersect1);
    for (size_t i = 0; i < rays.size(); ++i)
      ASSERT_TRUE(sameBits(got[i], want[i])) << detail::isaName(isa) << ", ray " << i;
  }
}

}  // namespace
}  // namespace hfe::test
