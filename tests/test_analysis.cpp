// hfembree::analysis against its oracles: the horizon against the exact brute force over every crossing
// (support/horizon_oracle.h) on cliffs, flat sea with an island, a far placement, 16-bit samples, axis and
// diagonal azimuths, an observer above the ground, a finite reach, and a real SRTM tile; the sky-view
// factor against closed forms (a flat plane, a tilted plane, a V-shaped valley, a conical pit); sun shadows
// against the horizon; bad arguments as errors naming them.
#include <gtest/gtest.h>
#include <hfembree/analysis.h>

#include "analysis/horizon_bisection.h"
#include "analysis/horizon_walk.h"
#include "support/horizon_oracle.h"
#include "support/shared_data.h"
#include "support/terrains.h"
#include "util/rng.h"

#ifdef HFE_TEST_WITH_IO
#include <hfembree/io.h>
#endif

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace hfe::test {
namespace {

using analysis::HorizonOptions;
using analysis::Point2;

// The horizon's promise: exact up to rounding (the walk in double, the angle stored as a float), or
// below the exact angle by at most HorizonOptions::accuracy, and never above it.
constexpr double kAngleTolerance = 1e-5;

std::vector<double> evenAzimuths(int n, double offset = 0) {
  std::vector<double> a;
  for (int k = 0; k < n; ++k) a.push_back(offset + 2 * M_PI * k / n);
  return a;
}

// 16 even azimuths (the axes among them), the grid's diagonals, and two near the axes.
std::vector<double> testAzimuths(const Heightfield& hf) {
  std::vector<double> a = evenAzimuths(16);
  const double d = std::atan2(hf.placement().dx, hf.placement().dy);
  for (double v : {d, M_PI - d, M_PI + d, -d, 1e-9, M_PI / 2 + 1e-7}) a.push_back(v);
  return a;
}

struct Worst {
  double error = 0;  // beyond the promise: above the exact angle, or below it by more than the accuracy
  double below = 0;  // the most below the exact angle, within the accuracy or not
  std::string where;
};

// Every sample (horizonAtSamples; with a stride, every stride-th through horizon) and random points
// (horizon) against the oracle.
Worst compareWithOracle(const Heightfield& hf, const HorizonOptions& options, int randomPoints, uint64_t seed,
                        uint32_t sampleStride = 1, const analysis::detail::WalkLevers& levers = {}) {
  const std::vector<double> az = testAzimuths(hf);
  Worst worst;
  const auto check = [&](double X, double Y, float got, double a, const char* kind) {
    const double z0 = cellSurface(hf, X, Y) + options.observerHeight;
    const double exact = std::atan(exactMaxTangent(hf, X, Y, z0, a, options.maxDistance));
    const double below = exact - double(got);
    const double err = below <= 0 ? -below : std::max(0.0, below - options.accuracy);
    worst.below = std::max(worst.below, below);
    if (!(err <= worst.error)) {
      worst.error = std::isnan(err) ? INFINITY : err;
      worst.where = std::string(kind) + " (" + std::to_string(X) + ", " + std::to_string(Y) + ") azimuth " +
                    std::to_string(a) + ": got " + std::to_string(got) + " exact " + std::to_string(exact);
    }
  };
  const Placement& p = hf.placement();
  std::vector<Point2> points;
  if (sampleStride == 1) {
    const std::vector<float> all = analysis::detail::horizonAtSamples(hf, az, options, {}, levers);
    for (uint32_t j = 0; j < hf.ny(); ++j)
      for (uint32_t i = 0; i < hf.nx(); ++i)
        for (size_t k = 0; k < az.size(); ++k)
          check(i, j, all[(size_t(j) * hf.nx() + i) * az.size() + k], az[k], "sample");
  } else {
    for (uint32_t j = 0; j < hf.ny(); j += sampleStride)
      for (uint32_t i = 0; i < hf.nx(); i += sampleStride)
        points.push_back({p.x0 + double(i) * p.dx, p.y0 + double(j) * p.dy});
  }
  util::SplitMix64 rng(seed);
  for (int k = 0; k < randomPoints; ++k)
    points.push_back({p.x0 + rng.uniform() * (hf.nx() - 1.0) * p.dx, p.y0 + rng.uniform() * (hf.ny() - 1.0) * p.dy});
  const std::vector<float> some = analysis::horizon(hf, az, points, options);
  for (size_t n = 0; n < points.size(); ++n)
    for (size_t k = 0; k < az.size(); ++k)
      check((points[n].x - p.x0) / p.dx, (points[n].y - p.y0) / p.dy, some[n * az.size() + k], az[k], "point");
  return worst;
}

Heightfield cliffs(uint32_t n, uint64_t seed) {
  util::SplitMix64 rng(seed);
  std::vector<float> h(size_t(n) * n);
  for (float& v : h) v = rng.uniform() < 0.1 ? float(1e4 * rng.uniform()) : float(rng.uniform());
  return Heightfield(n, n, h.data(), Placement{0, 0, 1, 1});
}

TEST(Horizon, MatchesTheExactHorizonOnStiffTerrains) {
  struct Case {
    std::string name;
    Heightfield hf;
    HorizonOptions options;
  };
  std::vector<float> sea(40 * 33, 0.0f);
  for (int j = 14; j < 19; ++j)
    for (int i = 18; i < 23; ++i) sea[j * 40 + i] = 50.0f;  // one island in a flat sea
  const std::vector<float> fbm = fbmHeights(65, 49, 5, 300, 0.3f);
  std::vector<uint16_t> q(fbm.size());
  for (size_t k = 0; k < q.size(); ++k) q[k] = uint16_t(std::lround((fbm[k] + 300) * 100));
  std::vector<Case> cases;
  cases.push_back({"fbm", fbmHeightfield(65, 49, 5, 300, 0.3f, Placement{0, 0, 30, 20}), {}});
  cases.push_back(
      {"fbm, observer 10 above, reach 400", fbmHeightfield(65, 49, 5, 300, 0.3f, Placement{0, 0, 30, 20}), {10, 400}});
  cases.push_back({"cliffs of 1e4", cliffs(33, 3), {}});
  cases.push_back({"flat sea with an island", Heightfield(40, 33, sea.data(), Placement{0, 0, 90, 90}), {}});
  cases.push_back({"far placement", fbmHeightfield(65, 49, 5, 300, 0.3f, Placement{4.5e5f, -6.2e6f, 30, 30}), {}});
  cases.push_back({"16-bit", Heightfield(65, 49, q.data(), Quantization{-300, 0.01f}, Placement{0, 0, 30, 30}), {}});
  cases.push_back({"2 x 2", fbmHeightfield(2, 2, 9, 10), {}});
  cases.push_back({"300 x 7 (block levels)", fbmHeightfield(300, 7, 11, 50, 0, Placement{0, 0, 10, 10}), {}});
  for (const Case& c : cases) {
    for (const double accuracy : {0.0, 0.25 * M_PI / 180, 2 * M_PI / 180}) {
      HorizonOptions options = c.options;
      options.accuracy = accuracy;
      const Worst w = compareWithOracle(c.hf, options, 200, 17);
      std::printf("[horizon] %-36s accuracy %.4f: beyond it %.3g rad, most below %.3g rad\n", c.name.c_str(), accuracy,
                  w.error, w.below);
      EXPECT_LE(w.error, kAngleTolerance) << c.name << ", accuracy " << accuracy << ": " << w.where;
    }
  }
}

// The row walk (kRowLanes samples of a row at once) in each instruction set this CPU runs, and the one
// picked for it (Best: SSE2 under qemu_nehalem.analysis), on grids whose rows hold no full set of lanes,
// exactly one, and one and a remainder, so that lanes end at every side; and on 16-bit samples.
TEST(Horizon, EveryRowWalkIsaMatchesTheExactHorizon) {
  const std::vector<float> fbm = fbmHeights(41, 19, 3, 300, 0.3f);
  std::vector<uint16_t> q(fbm.size());
  for (size_t k = 0; k < q.size(); ++k) q[k] = uint16_t(std::lround((fbm[k] + 300) * 100));
  std::vector<std::pair<std::string, Heightfield>> grids;
  grids.emplace_back("cliffs 7 x 7", cliffs(7, 9));
  grids.emplace_back("cliffs 8 x 8", cliffs(8, 10));
  grids.emplace_back("cliffs 9 x 9", cliffs(9, 11));
  grids.emplace_back("cliffs 37 x 37", cliffs(37, 12));
  grids.emplace_back("fbm 16-bit 41 x 19",
                     Heightfield(41, 19, q.data(), Quantization{-300, 0.01f}, Placement{1e5f, 2e5f, 30, 20}));
  for (const detail::Isa isa : {detail::Isa::Best, detail::Isa::Sse2, detail::Isa::Avx2, detail::Isa::Avx512}) {
    if (!detail::isaSupported(isa)) {
      std::printf("[ SKIPPED  ] the row walk for %s: this CPU lacks it\n", detail::isaName(isa));
      continue;
    }
    analysis::detail::WalkLevers levers;
    levers.isa = isa;
    for (const auto& [name, hf] : grids)
      for (const HorizonOptions options : {HorizonOptions{}, HorizonOptions{0.5, 200, 0.25 * M_PI / 180}}) {
        const Worst w = compareWithOracle(hf, options, 0, 1, 1, levers);
        EXPECT_LE(w.error, kAngleTolerance) << detail::isaName(isa) << ", " << name << ": " << w.where;
      }
  }
}

#ifdef HFE_TEST_WITH_IO
// White Mountains (NH), SRTM-3: 1201 x 1201 samples, 16-bit, about 90 m apart; every 40th sample and 100
// random points, within and past a reach of 20 km.
TEST(Horizon, MatchesTheExactHorizonOnAnSrtmTile) {
  HFE_REQUIRE_SHARED(path, "dem/N44W072.hgt");
  const Heightfield hf = io::makeHeightfield(io::loadSrtmHgt(path.string()), io::HeightStorage::Uint16);
  for (const HorizonOptions options :
       {HorizonOptions{}, HorizonOptions{2, 20e3}, HorizonOptions{0.1, INFINITY, 0.25 * M_PI / 180}}) {
    const Worst w = compareWithOracle(hf, options, 100, 23, 40);
    std::printf("[horizon] N44W072, reach %g, accuracy %.4f: beyond it %.3g rad, most below %.3g rad\n",
                options.maxDistance, options.accuracy, w.error, w.below);
    EXPECT_LE(w.error, kAngleTolerance) << w.where;
  }
}
#endif

// HORAYZON's methods, kept for the benchmark's comparison: bisection with occlusion rays, and the search
// from the previous azimuth's horizon, through the heightfield geometry and Embree's mesh alike, land
// within their accuracy of the exact horizon.
TEST(Horizon, BisectionWithOcclusionRaysIsWithinItsAccuracy) {
  const Heightfield hf = fbmHeightfield(65, 49, 5, 300, 0.3f, Placement{0, 0, 30, 20});
  const std::vector<double> az = testAzimuths(hf);
  util::SplitMix64 rng(41);
  std::vector<Point2> cells;
  for (int k = 0; k < 150; ++k) cells.push_back({rng.uniform() * 64, rng.uniform() * 48});
  const HorizonOptions options{0.1, 600};
  const double accuracy = 0.25 * M_PI / 180;
  RTCDevice device = rtcNewDevice(nullptr);
  using analysis::detail::ElevationSearch;
  using analysis::detail::OcclusionScene;
  for (const auto search : {ElevationSearch::Bisection, ElevationSearch::FromPreviousAzimuth})
    for (const auto scene : {OcclusionScene::Heightfield, OcclusionScene::TriangleMesh}) {
      const auto r = analysis::detail::horizonByBisection(device, hf, scene, az, cells, options, accuracy, search);
      double worst = 0;
      for (size_t p = 0; p < cells.size(); ++p)
        for (size_t k = 0; k < az.size(); ++k) {
          const double z0 = cellSurface(hf, cells[p].x, cells[p].y) + options.observerHeight;
          const double exact = std::atan(exactMaxTangent(hf, cells[p].x, cells[p].y, z0, az[k], options.maxDistance));
          worst = std::max(worst, std::abs(r.angles[p * az.size() + k] - exact));
        }
      std::printf("[horizon] %s through the %s: %.1f rays a query, worst |error| %.3f deg\n",
                  search == ElevationSearch::Bisection ? "bisection" : "from the previous azimuth",
                  scene == OcclusionScene::Heightfield ? "heightfield" : "mesh",
                  double(r.rays) / (cells.size() * az.size()), worst * 180 / M_PI);
      EXPECT_LE(worst, accuracy * 1.01);
    }
  rtcReleaseDevice(device);
}

// ---- sky-view factor ----

// z = f(x, y) sampled on an n x n grid of unit spacing centred on the origin.
template <class F>
Heightfield sampled(uint32_t n, F f) {
  std::vector<float> h(size_t(n) * n);
  const double c = (n - 1) / 2.0;
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) h[size_t(j) * n + i] = float(f(i - c, j - c));
  return Heightfield(n, n, h.data(), Placement{float(-c), float(-c), 1, 1});
}

float svfAtCentre(const Heightfield& hf, analysis::SkyViewModel model, const std::vector<double>& az) {
  const std::vector<float> svf = analysis::skyViewFactor(hf, az, model);
  return svf[size_t(hf.ny() / 2) * hf.nx() + hf.nx() / 2];
}

TEST(SkyViewFactor, MatchesClosedForms) {
  const std::vector<double> az = evenAzimuths(360, 0.5 * M_PI / 180);
  const double beta = 30 * M_PI / 180, g = std::tan(beta);
  using M = analysis::SkyViewModel;
  // An open flat plane: 1 everywhere, both models.
  const Heightfield flat = sampled(33, [](double, double) { return 7.0; });
  for (const M m : {M::Flat, M::SlopeAware})
    for (const float v : analysis::skyViewFactor(flat, evenAzimuths(16), m)) EXPECT_NEAR(v, 1.0, 1e-6);
  // A plane tilted by beta: a horizontal element sees (1 + cos beta) / 2 of the sky, the tilted element all
  // of its own hemisphere (1).
  const Heightfield tilted = sampled(33, [&](double, double y) { return g * y; });
  EXPECT_NEAR(svfAtCentre(tilted, M::Flat, az), (1 + std::cos(beta)) / 2, 1e-4);
  EXPECT_NEAR(svfAtCentre(tilted, M::SlopeAware, az), 1.0, 1e-4);
  // The bottom of a V-shaped valley along y with walls at beta: tan h(a) = tan beta |sin a|, and
  // (1/2pi) integral of cos^2 h = cos beta; the normal there is vertical, so both models agree.
  const Heightfield valley = sampled(33, [&](double x, double) { return g * std::abs(x); });
  EXPECT_NEAR(svfAtCentre(valley, M::Flat, az), std::cos(beta), 1e-4);
  EXPECT_NEAR(svfAtCentre(valley, M::SlopeAware, az), std::cos(beta), 1e-4);
  // The apex of a conical pit of slope beta: cos^2 beta for the cone itself. Its triangles lie above the
  // cone, most near the apex (scale-free: at the middle of a cell's diagonal, 1.414 tan beta), so the
  // triangulated pit lies between 1 / (1 + 2 tan^2 beta) and cos^2 beta; and it is, to rounding, the
  // integral of the exact horizon (the oracle's) over the same azimuths.
  const Heightfield pit = sampled(65, [&](double x, double y) { return g * std::hypot(x, y); });
  const double apex = svfAtCentre(pit, M::Flat, az);
  EXPECT_LE(apex, std::cos(beta) * std::cos(beta));
  EXPECT_GE(apex, 1 / (1 + 2 * g * g));
  double sum = 0;
  for (const double a : az) sum += std::pow(std::cos(std::max(0.0, std::atan(exactMaxTangent(pit, 32, 32, 0, a)))), 2);
  EXPECT_NEAR(apex, sum / az.size(), 1e-5);
  std::printf("[sky-view] pit apex %.4f (cone %.4f), V-valley bottom %.4f (cos beta %.4f)\n", apex,
              std::cos(beta) * std::cos(beta), svfAtCentre(valley, M::Flat, az), std::cos(beta));
}

// The sky-view factor is the integral of the horizon: from horizonAtSamples by the same rule.
TEST(SkyViewFactor, IsTheIntegralOfTheHorizon) {
  const Heightfield hf = fbmHeightfield(40, 30, 8, 200, 0.2f, Placement{0, 0, 25, 25});
  const std::vector<double> az = evenAzimuths(24, 0.1);
  const std::vector<float> h = analysis::horizonAtSamples(hf, az);
  const std::vector<float> svf = analysis::skyViewFactor(hf, az, analysis::SkyViewModel::Flat);
  for (size_t p = 0; p < svf.size(); ++p) {
    double sum = 0;
    for (size_t k = 0; k < az.size(); ++k) sum += std::pow(std::cos(std::max(0.0, double(h[p * az.size() + k]))), 2);
    ASSERT_NEAR(svf[p], sum / az.size(), 1e-5) << "sample " << p;
  }
}

// ---- sun shadows ----

TEST(SunShadow, IsWhereTheHorizonIsAboveTheSun) {
  const Heightfield hf = fbmHeightfield(50, 40, 4, 300, 0.1f, Placement{0, 0, 30, 30});
  util::SplitMix64 rng(31);
  std::vector<double> azimuth, elevation;
  for (int k = 0; k < 12; ++k) {
    azimuth.push_back(2 * M_PI * rng.uniform());
    elevation.push_back((k == 0 ? 90 : k == 1 ? -10 : 40 * rng.uniform()) * M_PI / 180);
  }
  const std::vector<uint8_t> shadow = analysis::sunShadow(hf, azimuth, elevation);
  const std::vector<float> h = analysis::horizonAtSamples(hf, azimuth);
  uint64_t shadowed = 0, lit = 0;
  for (size_t k = 0; k < azimuth.size(); ++k)
    for (size_t p = 0; p < hf.sampleCount(); ++p) {
      const double above = double(h[p * azimuth.size() + k]) - elevation[k];
      if (std::abs(above) < 1e-6) continue;  // within the horizon's float rounding of the sun
      ASSERT_EQ(shadow[k * hf.sampleCount() + p], above > 0 ? 1 : 0) << "sun " << k << " sample " << p;
      (above > 0 ? shadowed : lit) += 1;
    }
  EXPECT_GT(shadowed, hf.sampleCount());
  EXPECT_GT(lit, hf.sampleCount());
  // An accuracy does not loosen a shadow: the masks are exact whatever it is.
  EXPECT_EQ(analysis::sunShadow(hf, azimuth, elevation, {0, INFINITY, 0.1}), shadow);
}

// With an accuracy, each horizon is at most that far below the exact one, so the sky-view factor is at
// least the exact one's and above it by at most sqrt(5) times the accuracy: the integrands' slopes in the
// horizon angle are at most 1 (flat: sin 2h) and n_z sin 2Z + 2 (n . a) sin^2 Z <= n_z + 2 |n_h| <= sqrt(5)
// (slope-aware).
TEST(SkyViewFactor, WithAnAccuracyIsWithinItsBoundOfTheExactOne) {
  const Heightfield hf = fbmHeightfield(65, 49, 5, 300, 0.3f, Placement{0, 0, 30, 20});
  const std::vector<double> az = evenAzimuths(32);
  for (const analysis::SkyViewModel model : {analysis::SkyViewModel::Flat, analysis::SkyViewModel::SlopeAware}) {
    const std::vector<float> exact = analysis::skyViewFactor(hf, az, model);
    for (const double accuracy : {0.25 * M_PI / 180, 2 * M_PI / 180}) {
      const std::vector<float> loose = analysis::skyViewFactor(hf, az, model, {0, INFINITY, accuracy});
      double most = 0;
      for (size_t p = 0; p < exact.size(); ++p) {
        const double d = double(loose[p]) - exact[p];
        ASSERT_GE(d, -1e-6) << "sample " << p;
        ASSERT_LE(d, std::sqrt(5.0) * accuracy) << "sample " << p;
        most = std::max(most, d);
      }
      std::printf("[sky view] accuracy %.4f: at most %.3g above the exact factor\n", accuracy, most);
    }
  }
}

// ---- windows ----

// A window's results are the whole grid's at its samples, for all three analyses; edges of the window at
// the grid's edges and inside it. The same walks from the same samples, but at the window's edges each
// starts from other neighbours' maxima (TangentSearch::lookBeside): equal to double rounding, so the
// float angles to an ulp, and the masks but where the sun is within that of the horizon.
TEST(Analysis, AWindowGivesTheWholeGridsResultsAtItsSamples) {
  const Heightfield hf = cliffs(37, 5);
  const std::vector<double> az = evenAzimuths(7, 0.2);
  const std::vector<double> sunEl{0.1, 0.3, 0.05, 0.2, 0.15, 0.0, 0.25};
  const analysis::HorizonOptions o{1.5, 40.0};
  const std::vector<float> h = analysis::horizonAtSamples(hf, az, o);
  const std::vector<float> svf = analysis::skyViewFactor(hf, az, analysis::SkyViewModel::SlopeAware, o);
  const std::vector<uint8_t> sun = analysis::sunShadow(hf, az, sunEl, o);
  constexpr double kUlps = 1e-6;  // a few float ulps of an angle or a factor up to pi/2
  for (const analysis::SampleWindow w : {analysis::SampleWindow{0, 0, 37, 37}, analysis::SampleWindow{5, 9, 20, 11},
                                         analysis::SampleWindow{36, 0, 1, 37}, analysis::SampleWindow{0, 30, 37, 7}}) {
    const std::vector<float> hw = analysis::horizonAtSamples(hf, az, o, w);
    const std::vector<float> svfw = analysis::skyViewFactor(hf, az, analysis::SkyViewModel::SlopeAware, o, w);
    const std::vector<uint8_t> sunw = analysis::sunShadow(hf, az, sunEl, o, w);
    ASSERT_EQ(hw.size(), size_t(w.nx) * w.ny * az.size());
    ASSERT_EQ(svfw.size(), size_t(w.nx) * w.ny);
    ASSERT_EQ(sunw.size(), size_t(w.nx) * w.ny * az.size());
    for (uint32_t j = 0; j < w.ny; ++j)
      for (uint32_t i = 0; i < w.nx; ++i) {
        const size_t whole = size_t(w.j0 + j) * hf.nx() + (w.i0 + i), in = size_t(j) * w.nx + i;
        ASSERT_NEAR(svfw[in], svf[whole], kUlps) << i << ", " << j;
        for (size_t k = 0; k < az.size(); ++k) {
          const float angle = h[whole * az.size() + k];
          ASSERT_NEAR(hw[in * az.size() + k], angle, kUlps);
          if (std::abs(angle - sunEl[k]) > kUlps)
            ASSERT_EQ(sunw[k * w.nx * w.ny + in], sun[k * hf.sampleCount() + whole]);
        }
      }
  }
}

// ---- arguments ----

void expectError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one naming " << part;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Analysis, BadArgumentsAreErrorsNamingThem) {
  const Heightfield hf = fbmHeightfield(9, 9, 1, 1);
  const std::vector<double> az{0, 1};
  expectError([&] { analysis::horizonAtSamples(hf, {}); }, "azimuths must not be empty");
  expectError([&] { analysis::horizonAtSamples(hf, {0, NAN}); }, "azimuths[1] must be finite");
  expectError([&] { analysis::horizon(hf, az, {{0.5, 0.5}, {1.5, 0.5}}); }, "points[1] = (1.5, 0.5) is not inside");
  expectError([&] { analysis::horizon(hf, az, {{NAN, 0.5}}); }, "points[0]");
  expectError([&] { analysis::horizonAtSamples(hf, az, {INFINITY, 1}); }, "observerHeight must be finite");
  expectError(
      [&] {
        analysis::skyViewFactor(hf, az, analysis::SkyViewModel::Flat, {0, 0});
      },
      "maxDistance must be > 0");
  expectError([&] { analysis::sunShadow(hf, {0, 1}, {0.1}); }, "same length");
  for (const double accuracy : {-1e-3, 0.2, double(NAN)})
    expectError(
        [&] {
          analysis::horizonAtSamples(hf, az, {0, INFINITY, accuracy});
        },
        "horizonAtSamples: accuracy must be in [0, 0.1] radians, got ");
  expectError([&] { analysis::sunShadow(hf, {0}, {2}); }, "elevation[0] must be in [-pi/2, pi/2]");
  for (const analysis::SampleWindow w :
       {analysis::SampleWindow{1, 0, 9, 9}, analysis::SampleWindow{0, 0, 0, 3}, analysis::SampleWindow{0, 5, 4, 5},
        analysis::SampleWindow{8, 8, 0, 0}, analysis::SampleWindow{UINT32_MAX, 0, 2, 1}})
    expectError([&] { analysis::horizonAtSamples(hf, az, {}, w); }, "samples window of ");
  expectError(
      [&] {
        analysis::skyViewFactor(hf, az, analysis::SkyViewModel::Flat, {}, {0, 0, 10, 1});
      },
      "skyViewFactor: samples window of 10 x 1 from (0, 0) is not inside the 9 x 9 grid");
  expectError([&] { analysis::sunShadow(hf, {0}, {0}, {}, {0, 9, 1, 1}); }, "sunShadow: samples window");
}

}  // namespace
}  // namespace hfe::test
