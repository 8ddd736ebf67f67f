// Stiff and extreme terrains: cliffs of 1e4 between neighbours, single spikes, all flat, 2 x N grids,
// heights of 1e6, relief of 1e-6. Both geometries are compared with the double-precision brute force over
// all triangles; the DDA must miss no robust hit, report no impossible one, and its t must be no less
// accurate than the BVH's. The DDA must also still agree with the BVH (agreement.h).
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "support/agreement.h"
#include "support/brute_force.h"
#include "support/terrains.h"

namespace hfe::test {
namespace {

constexpr double kTol = kToleranceUlps;

// How one geometry's answers compare with the brute force.
struct Accuracy {
  uint64_t rays = 0, robustHits = 0;
  uint64_t robustMissed = 0;  // a hit well inside a triangle and the segment, not reported (or a later one)
  uint64_t impossible = 0;    // a reported hit that no triangle has within rounding
  // Against the exact ray-plane intersection of the reported triangle: max |dt|/t, and |dt| and the
  // barycentric error in units of the ray's float rounding bound (PlaneHit::tRounding, baryRounding).
  double maxRelDt = 0, maxDtUlps = 0, maxUvUlps = 0;
  std::vector<std::string> examples;
};

std::string hex(float f) {
  char b[32];
  std::snprintf(b, sizeof b, "%a", double(f));
  return b;
}

void score(const Heightfield& hf, const Ray& r, const BruteHit& bf, const TraceResult& g, Accuracy& acc) {
  ++acc.rays;
  const DRay ray{toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar};
  const bool robust = robustHit(bf, ray, kTol);
  acc.robustHits += robust;
  auto note = [&](const char* what) {
    if (acc.examples.size() >= 6) return;
    char b[512];
    std::snprintf(b, sizeof b,
                  "%s: org (%s, %s, %s) dir (%s, %s, %s) tnear %s tfar %s; brute force %s primID %u t %.9g; "
                  "got %s primID %u t %s\n",
                  what, hex(r.org.x).c_str(), hex(r.org.y).c_str(), hex(r.org.z).c_str(), hex(r.dir.x).c_str(),
                  hex(r.dir.y).c_str(), hex(r.dir.z).c_str(), hex(r.tnear).c_str(), hex(r.tfar).c_str(),
                  bf.hit ? "hit" : "miss", bf.primID, bf.t, g.hit ? "hit" : "miss", g.primID, hex(g.t).c_str());
    acc.examples.push_back(b);
  };
  if (!g.hit) {
    if (robust) {
      ++acc.robustMissed;
      note("robust hit missed");
    }
    return;
  }
  if (!hitOnTriangle(hf, ray, g.primID, g.t, kTol)) {
    ++acc.impossible;
    note("no such hit");
    return;
  }
  const PlaneHit own = intersectPlane(triangleVertices(hf, g.primID), ray);
  if (robust && own.t > bf.t + kTol * (bf.plane.tRounding + own.tRounding)) {
    ++acc.robustMissed;
    note("robust nearer hit skipped");
    return;
  }
  const double dt = std::abs(double(g.t) - own.t);
  acc.maxRelDt = std::max(acc.maxRelDt, own.t > 0 ? dt / own.t : dt);
  acc.maxDtUlps = std::max(acc.maxDtUlps, dt / own.tRounding);
  acc.maxUvUlps = std::max(acc.maxUvUlps, std::max(std::abs(g.u - own.u), std::abs(g.v - own.v)) / own.baryRounding);
}

void print(const std::string& name, const char* who, const Accuracy& a) {
  char line[512];
  std::snprintf(line, sizeof line,
                "[stability] %-22s %-4s rays %6" PRIu64 " robust hits %6" PRIu64 " robust missed %3" PRIu64
                " impossible %3" PRIu64 " max|dt|/t %.3g  max dt %.3g ulp-bound  max uv %.3g ulp-bound",
                name.c_str(), who, a.rays, a.robustHits, a.robustMissed, a.impossible, a.maxRelDt, a.maxDtUlps,
                a.maxUvUlps);
  std::cout << line << std::endl;
  ::testing::Test::RecordProperty(name + "." + who + ".robustMissed", std::to_string(a.robustMissed));
  ::testing::Test::RecordProperty(name + "." + who + ".maxDtUlps", std::to_string(a.maxDtUlps));
}

std::vector<Ray> stabilityRays(const Heightfield& hf, int n, uint64_t seed) {
  std::vector<Ray> rays;
  for (const auto& set :
       {cameraRays(hf, n, seed), grazingRays(hf, n / 2, seed + 1), randomRays(hf, n / 2, seed + 2),
        topDownRays(hf, n / 4, seed + 3), verticalRays(hf, n / 4, seed + 4), axisParallelRays(hf, n / 4, seed + 5),
        insideRays(hf, n / 4, seed + 6), belowSurfaceRays(hf, n / 4, seed + 7), segmentRays(hf, n / 4, seed + 8)})
    rays.insert(rays.end(), set.begin(), set.end());
  return rays;
}

class Stability : public DeviceTest {
 protected:
  // Each case through both walks, whatever the grid would pick, and the wide walk over tiled samples.
  void check(const std::string& name, const Heightfield& hf, int n = 2400) {
    checkWalk(name + ".wide", hf, n, detail::WalkConfig::Walk::Wide);
    checkWalk(name + ".wide-tiled", hf, n, detail::WalkConfig::Walk::Wide, true);
    checkWalk(name + ".scalar", hf, n, detail::WalkConfig::Walk::Scalar);
  }
  void checkWalk(const std::string& name, const Heightfield& hf, int n, detail::WalkConfig::Walk walk,
                 bool tiled = false) {
    SceneSetup setup;
    setup.walk.walk = walk;
    setup.walk.tiledSamples = tiled;
    setup.heightfields = {&hf};
    const ScenePair scenes(device_.get(), setup);
    const auto rays = stabilityRays(hf, n, 77);
    const auto dda = trace(scenes.dda(), rays, Path::Intersect1);
    const auto bvh = trace(scenes.bvh(), rays, Path::Intersect1);
    Accuracy accDda, accBvh;
    for (size_t k = 0; k < rays.size(); ++k) {
      const Ray& r = rays[k];
      const BruteHit bf = bruteForceNearest(hf, {toDouble(r.org), toDouble(r.dir), r.tnear, r.tfar});
      score(hf, r, bf, dda[k], accDda);
      score(hf, r, bf, bvh[k], accBvh);
    }
    print(name, "DDA", accDda);
    print(name, "BVH", accBvh);
    std::string ex;
    for (const auto& e : accDda.examples) ex += e;
    EXPECT_EQ(accDda.robustMissed, 0u) << name << "\n" << ex;
    EXPECT_EQ(accDda.impossible, 0u) << name << "\n" << ex;
    // No less accurate than Embree's own triangle test, up to a couple of units of the rounding bound.
    EXPECT_LE(accDda.maxDtUlps, 2 * accBvh.maxDtUlps + 2) << name;
    EXPECT_LE(accDda.maxUvUlps, 2 * accBvh.maxUvUlps + 2) << name;
    EXPECT_GT(accBvh.robustHits, 100u) << name << ": too few hits to say anything";

    // And the contract with the BVH, through the single-ray and packet paths.
    AgreementStats total;
    for (Path p : {Path::Intersect1, Path::Occluded1, Path::Intersect8}) {
      const AgreementStats s = compareScenes(scenes, rays, p);
      report(name + "." + pathName(p), s);
      expectAgreement(name + "." + pathName(p), s, 1, 1);
      total.add(s);
    }
    report(name + ".all", total);
    expectAgreement(name + ".all", total, 1e-3, 1e-3);
  }
};

TEST_F(Stability, Cliffs1e4) {
  const uint32_t n = 36;
  std::vector<float> h(n * n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0, 1);
  // Plateaus 1e4 apart, changing every few samples in both directions: cliffs between neighbours.
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) h[j * n + i] = float((i / 3 + j / 5) % 2) * 1e4f + noise(rng);
  check("cliffs1e4", Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
}

TEST_F(Stability, Checkerboard1e4) {
  const uint32_t n = 32;
  std::vector<float> h(n * n);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) h[j * n + i] = ((i + j) % 2) ? 1e4f : 0.0f;
  check("checker1e4", Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
}

TEST_F(Stability, SingleSpike) {
  const uint32_t n = 33;
  std::vector<float> h(n * n, 0.0f);
  h[16 * n + 16] = 500;
  check("spike", Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
}

TEST_F(Stability, AllFlat) {
  const uint32_t n = 32;
  const std::vector<float> h(n * n, 2.5f);
  check("flat", Heightfield(n, n, h.data(), Placement{-3, 7, 0.5f, 0.5f}));
}

TEST_F(Stability, TwoByN) {
  const auto h = fbmHeights(2, 300, 5, 3);
  check("2x300", Heightfield(2, 300, h.data(), Placement{0, 0, 1, 0.25f}));
  const auto g = fbmHeights(300, 2, 6, 3);
  check("300x2", Heightfield(300, 2, g.data(), Placement{0, 0, 0.25f, 1}));
  const std::vector<float> tiny = {0, 1, 2, 0.5f};
  check("2x2", Heightfield(2, 2, tiny.data(), Placement{0, 0, 1, 1}));
}

TEST_F(Stability, HugeHeights1e6) {
  const uint32_t n = 32;
  const auto h = fbmHeights(n, n, 7, 1e6f);
  check("relief1e6", Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
  // Heights around 1e6 with a relief of a few units: the z coordinates carry few bits.
  auto g = fbmHeights(n, n, 8, 4);
  for (float& v : g) v += 1e6f;
  check("offset1e6", Heightfield(n, n, g.data(), Placement{0, 0, 1, 1}));
}

// The stiff cases with 16-bit heights: quantized on purpose, the surface is then the 16-bit one.
TEST_F(Stability, Quantized16) {
  const uint32_t n = 36;
  std::vector<float> h(n * n);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) h[j * n + i] = float((i / 3 + j / 5) % 2) * 1e4f + float((i * 7 + j * 3) % 11);
  check("cliffs1e4q16", quantizeHeightsLossy(Heightfield(n, n, h.data(), Placement{0, 0, 1, 1})));
  std::vector<uint16_t> spike(33 * 33, 0);
  spike[16 * 33 + 16] = 65535;
  check("spikeq16", Heightfield(33, 33, spike.data(), Quantization{-1, 0.01f}, Placement{0, 0, 1, 1}));
  auto g = fbmHeights(n, n, 8, 4);
  for (float& v : g) v += 1e6f;
  check("offset1e6q16", quantizeHeightsLossy(Heightfield(n, n, g.data(), Placement{0, 0, 1, 1})));
}

TEST_F(Stability, TinyRelief1e6) {
  const uint32_t n = 32;
  const auto h = fbmHeights(n, n, 9, 1e-6f);
  check("relief1e-6", Heightfield(n, n, h.data(), Placement{0, 0, 1, 1}));
}

}  // namespace
}  // namespace hfe::test
