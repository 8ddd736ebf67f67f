// Heightfield validation, bounds, texture coordinates, shading normals and the memory the geometries hold,
// each checked against an independent computation (double precision, analytic normals, Embree's hits).
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>

#include "core/embree_api.h"
#include "support/brute_force.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "core/wide_tree.h"
#include "support/agreement.h"
#include "support/brute_force.h"
#include "support/error_message.h"
#include "support/terrains.h"

namespace hfe::test {
namespace {

// Random points on a field's triangles: a primID, and barycentrics (u, v) inside the triangle.
class RandomPoints {
 public:
  RandomPoints(const Heightfield& hf, unsigned seed) : hf_(hf), rng_(seed) {}
  unsigned prim() { return rng_() % hf_.triangleCount(); }
  void uv(float* u, float* v) {
    *u = unit_(rng_);
    *v = unit_(rng_);
    if (*u + *v > 1) *u = 1 - *u, *v = 1 - *v;
  }

 private:
  const Heightfield& hf_;
  std::mt19937 rng_;
  std::uniform_real_distribution<float> unit_{0, 1};
};

std::vector<float> ramp(uint32_t nx, uint32_t ny, float scale = 1) {
  std::vector<float> h(size_t(nx) * ny);
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) h[size_t(j) * nx + i] = scale * (std::sin(0.3f * i) + 0.1f * j);
  return h;
}

TEST(HeightfieldValidation, TooFewSamplesNamesTheSide) {
  const std::vector<float> h(16, 0.0f);
  std::string m = errorOf([&] { Heightfield(1, 8, h.data()); });
  EXPECT_NE(m.find("nx"), std::string::npos) << m;
  EXPECT_NE(m.find('1'), std::string::npos) << m;
  m = errorOf([&] { Heightfield(8, 1, h.data()); });
  EXPECT_NE(m.find("ny"), std::string::npos) << m;
  m = errorOf([&] { Heightfield(0, 0, h.data()); });
  EXPECT_NE(m.find("nx"), std::string::npos) << m;
}

TEST(HeightfieldValidation, NullHeights) {
  const std::string m = errorOf([] { Heightfield(4, 4, nullptr); });
  EXPECT_FALSE(m.empty());
  errorOf([] { Heightfield(4, 4, nullptr, Placement{}); });
}

TEST(HeightfieldValidation, NonFiniteHeightNamesTheSample) {
  const uint32_t nx = 13, ny = 17;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    auto h = ramp(nx, ny);
    h[size_t(11) * nx + 7] = bad;  // sample (i, j) = (7, 11)
    const std::string m = errorOf([&] { Heightfield(nx, ny, h.data()); });
    EXPECT_TRUE(std::regex_search(m, std::regex(R"(\(\s*7\s*,\s*11\s*\))"))) << "message: " << m;
  }
}

TEST(HeightfieldValidation, SpacingMustBeFiniteAndPositive) {
  const auto h = ramp(5, 5);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float bad : {0.0f, -0.0f, -1.0f, nan, inf, -inf}) {
    std::string m = errorOf([&] { Heightfield(5, 5, h.data(), Placement{0, 0, bad, 1}); });
    EXPECT_NE(m.find("dx"), std::string::npos) << m;
    m = errorOf([&] { Heightfield(5, 5, h.data(), Placement{0, 0, 1, bad}); });
    EXPECT_NE(m.find("dy"), std::string::npos) << m;
  }
}

TEST(HeightfieldValidation, NonFinitePlacement) {
  const auto h = ramp(5, 5);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  std::string m = errorOf([&] { Heightfield(5, 5, h.data(), Placement{nan, 0, 1, 1}); });
  EXPECT_NE(m.find("x0"), std::string::npos) << m;
  m = errorOf([&] { Heightfield(5, 5, h.data(), Placement{0, inf, 1, 1}); });
  EXPECT_NE(m.find("y0"), std::string::npos) << m;
  // Finite parameters whose far corner overflows: vertices at infinity would break both geometries.
  errorOf([&] { Heightfield(5, 5, h.data(), Placement{0, 0, 1e38f, 1}); });
  errorOf([&] { Heightfield(5, 5, h.data(), Placement{3e38f, 0, 1e38f, 1}); });
}

// Past hfe::kMaxCoordinate the triangle test overflows float and Embree's builders may drop the geometry
// (found by fuzz_geometry: a heightfield with a height of 3e38 traced nothing, one at a scale of 1e16
// missed): such placements and heights are errors naming the value; inside, both geometries hit.
TEST(HeightfieldValidation, CoordinatesPastTheLimitAreRefused) {
  auto h = ramp(5, 5);
  h[7] = 2e12f;
  std::string m = errorOf([&] { Heightfield(5, 5, h.data()); });
  EXPECT_NE(m.find("sample (2, 1)"), std::string::npos) << m;
  EXPECT_NE(m.find("kMaxCoordinate"), std::string::npos) << m;
  h[7] = -3e38f;
  EXPECT_NE(errorOf([&] { Heightfield(5, 5, h.data()); }).find("sample (2, 1)"), std::string::npos);
  h[7] = 0;
  m = errorOf([&] { Heightfield(5, 5, h.data(), Placement{-1e13f, 0, 1, 1}); });
  EXPECT_NE(m.find("placement reaches"), std::string::npos) << m;
  errorOf([&] { Heightfield(5, 5, h.data(), Placement{0, 9e11f, 1, 1e11f}); });  // the far corner, 1.3e12
  const std::vector<uint16_t> q(25, 65535);
  m = errorOf([&] { Heightfield(5, 5, q.data(), Quantization{0, 2e8f}); });  // 65535 * 2e8 = 1.3e13
  EXPECT_NE(m.find("16-bit heights reach"), std::string::npos) << m;

  // Inside, both geometries agree with the double-precision brute force straight down onto the spike's
  // flank from 1.5x its height, up to 9e11.
  RTCDevice device = rtcNewDevice(nullptr);
  for (const float spike : {1e6f, 9e11f}) {
    h[7] = spike;
    const Heightfield hf(5, 5, h.data());
    const Vec3 org{0.48f, 0.235f, 1.5f * spike}, dir{0, 0, -1};
    float t[2];
    unsigned prim[2];
    for (int k = 0; k < 2; ++k) {
      RTCGeometry g = k == 0 ? newHeightfieldGeometry(device, hf) : newTriangleGeometry(device, hf);
      RTCScene scene = rtcNewScene(device);
      rtcAttachGeometry(scene, g);
      rtcCommitScene(scene);
      RTCRayHit rh{};
      rh.ray = {org.x, org.y, org.z, 0, dir.x, dir.y, dir.z, 0, INFINITY, ~0u, 0, 0};
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtc::Query().intersect(scene, rh);
      t[k] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1 : rh.ray.tfar;
      prim[k] = rh.hit.primID;
      rtcReleaseScene(scene);
      if (k == 0)
        releaseHeightfieldGeometry(g);
      else
        rtcReleaseGeometry(g);
    }
    const BruteHit bf = bruteForceNearest(hf, {toDouble(org), toDouble(dir)});
    ASSERT_TRUE(bf.hit) << spike;
    EXPECT_NEAR(t[0], bf.t, 1e-6 * bf.t) << "dda, spike " << spike;
    EXPECT_EQ(prim[0], bf.primID) << spike;
    EXPECT_NEAR(t[1], bf.t, 1e-6 * bf.t) << "bvh, spike " << spike;
    EXPECT_EQ(prim[1], bf.primID) << spike;
  }
  rtcReleaseDevice(device);
}

// Absurd sizes must be refused before the heights are read: the buffer here holds 16 samples only, so
// reading it as the claimed size would be caught by AddressSanitizer.
TEST(HeightfieldValidation, AbsurdSizesAreRefusedBeforeReading) {
  const std::vector<float> h(16, 0.0f);
  const uint32_t big = kMaxSide + 1;
  std::string m = errorOf([&] { Heightfield(big, 2, h.data()); });
  EXPECT_NE(m.find("nx"), std::string::npos) << m;
  m = errorOf([&] { Heightfield(2, big, h.data()); });
  EXPECT_NE(m.find("ny"), std::string::npos) << m;
  errorOf([&] { Heightfield(UINT32_MAX, UINT32_MAX, h.data()); });
  // 2^16 x 2^16 wraps to 0 in 32 bits; 2^15 x (2^15 + 1) is just over kMaxSamples.
  errorOf([&] { Heightfield(1u << 16, 1u << 16, h.data()); });
  errorOf([&] { Heightfield(1u << 15, (1u << 15) + 1, h.data()); });
  errorOf([&] { Heightfield(kMaxSide, kMaxSide, h.data()); });
  static_assert(uint64_t(kMaxSide) * kMaxSide > kMaxSamples);
}

TEST(Heightfield, CopiesTheSamples) {
  auto h = ramp(6, 4);
  const Heightfield hf(6, 4, h.data());
  const float before = hf.height(2, 3);
  h[3 * 6 + 2] = 1e9f;
  EXPECT_EQ(hf.height(2, 3), before);
  EXPECT_NE(hf.heights(), h.data());
  EXPECT_EQ(hf.sampleCount(), 24u);
  EXPECT_EQ(hf.cellCount(), 15u);
  EXPECT_EQ(hf.triangleCount(), 30u);
}

TEST(Heightfield, DefaultPlacementIsTheUnitSquare) {
  const auto h = ramp(9, 5);
  const Heightfield hf(9, 5, h.data());
  EXPECT_EQ(hf.placement().x0, 0.0f);
  EXPECT_EQ(hf.placement().y0, 0.0f);
  EXPECT_NEAR(hf.placement().dx, 1.0 / 8, 1e-7);
  EXPECT_NEAR(hf.placement().dy, 1.0 / 4, 1e-7);
  EXPECT_NEAR(hf.vertex(8, 4).x, 1.0, 1e-6);
  EXPECT_NEAR(hf.vertex(8, 4).y, 1.0, 1e-6);
}

TEST(Heightfield, VertexIsTheDocumentedFloatExpression) {
  const auto h = ramp(40, 30);
  const Placement p{1e6f, -3.7e5f, 0.37f, 1.9f};
  const Heightfield hf(40, 30, h.data(), p);
  for (uint32_t j = 0; j < 30; ++j)
    for (uint32_t i = 0; i < 40; ++i) {
      const Vec3 v = hf.vertex(i, j);
      volatile float xi = float(i) * p.dx, yj = float(j) * p.dy;  // no contraction into an FMA
      EXPECT_EQ(v.x, p.x0 + xi);
      EXPECT_EQ(v.y, p.y0 + yj);
      EXPECT_EQ(v.z, h[size_t(j) * 40 + i]);
    }
}

TEST(Heightfield, BoundsAreTheExactBoxOfTheVertices) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> z(-50, 80);
  for (const Placement& p :
       {Placement{}, Placement{1e6f, 1e6f, 1, 1}, Placement{-3, 2, 1e-4f, 2e-4f}, Placement{5e5f, -1e5f, 1e4f, 3e4f}}) {
    const uint32_t nx = 37, ny = 23;
    std::vector<float> h(nx * ny);
    for (float& v : h) v = z(rng);
    const Heightfield hf(nx, ny, h.data(), p);
    Bounds ref{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (uint32_t j = 0; j < ny; ++j)
      for (uint32_t i = 0; i < nx; ++i) {
        const Vec3 v = hf.vertex(i, j);
        ref.lower = {std::min(ref.lower.x, v.x), std::min(ref.lower.y, v.y), std::min(ref.lower.z, v.z)};
        ref.upper = {std::max(ref.upper.x, v.x), std::max(ref.upper.y, v.y), std::max(ref.upper.z, v.z)};
      }
    const Bounds b = hf.bounds();
    EXPECT_EQ(b.lower.x, ref.lower.x);
    EXPECT_EQ(b.lower.y, ref.lower.y);
    EXPECT_EQ(b.lower.z, ref.lower.z);
    EXPECT_EQ(b.upper.x, ref.upper.x);
    EXPECT_EQ(b.upper.y, ref.upper.y);
    EXPECT_EQ(b.upper.z, ref.upper.z);
    EXPECT_EQ(hf.minHeight(), ref.lower.z);
    EXPECT_EQ(hf.maxHeight(), ref.upper.z);
  }
}

// pbrt's texture coordinates: (i/(nx-1), j/(ny-1)) at the vertices, interpolated with the hit's
// barycentrics.
void expectTextureCoords(const Heightfield& hf, unsigned primID, float u, float v) {
  const auto g = gridCorners(hf, primID);
  const double w0 = 1.0 - double(u) - v;
  const double es = (w0 * g[0][0] + double(u) * g[1][0] + double(v) * g[2][0]) / (hf.nx() - 1);
  const double et = (w0 * g[0][1] + double(u) * g[1][1] + double(v) * g[2][1]) / (hf.ny() - 1);
  float s = -1, t = -1;
  hf.textureCoords(primID, u, v, &s, &t);
  EXPECT_NEAR(s, es, 4e-7 * (1 + std::abs(es))) << "primID " << primID << " u " << u << " v " << v;
  EXPECT_NEAR(t, et, 4e-7 * (1 + std::abs(et))) << "primID " << primID << " u " << u << " v " << v;
}

TEST(Heightfield, TextureCoordsInterpolateTheGrid) {
  const uint32_t nx = 57, ny = 31;
  const auto h = ramp(nx, ny);
  const Heightfield hf(nx, ny, h.data(), Placement{3, -2, 0.5f, 0.25f});
  RandomPoints points(hf, 9);
  for (int k = 0; k < 20000; ++k) {
    const unsigned prim = points.prim();
    float u, v;
    points.uv(&u, &v);
    expectTextureCoords(hf, prim, u, v);
  }
  // The corners of the field.
  expectTextureCoords(hf, 0, 0, 0);
  expectTextureCoords(hf, hf.triangleCount() - 2, 0, 1);
}

// On real hits of the triangle mesh, (s, t) must also equal the hit point's grid position.
TEST(Heightfield, TextureCoordsOfHitsAreTheGridPosition) {
  const uint32_t nx = 65, ny = 65;
  const auto h = ramp(nx, ny, 0.05f);
  const Heightfield hf(nx, ny, h.data());
  Device device;
  SceneSetup setup;
  setup.heightfields = {&hf};
  const ScenePair scenes(device.get(), setup);
  const auto rays = topDownRays(hf, 5000, 3);
  const auto hits = trace(scenes.bvh(), rays, Path::Intersect1);
  int n = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    if (!hits[k].hit) continue;
    ++n;
    float s, t;
    hf.textureCoords(hits[k].primID, hits[k].u, hits[k].v, &s, &t);
    const double x = rays[k].org.x + double(hits[k].t) * rays[k].dir.x;
    const double y = rays[k].org.y + double(hits[k].t) * rays[k].dir.y;
    EXPECT_NEAR(s, x, 1e-5);  // unit square: grid position / (n-1) = x
    EXPECT_NEAR(t, y, 1e-5);
  }
  EXPECT_GT(n, 1000);
  EXPECT_TRUE(device.errors().empty());
}

Vec3 normalized(double x, double y, double z) {
  const double l = std::sqrt(x * x + y * y + z * z);
  return {float(x / l), float(y / l), float(z / l)};
}
double angleBetween(const Vec3& a, const Vec3& b) {
  const double d = double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
  const double la = std::sqrt(double(a.x) * a.x + double(a.y) * a.y + double(a.z) * a.z);
  const double lb = std::sqrt(double(b.x) * b.x + double(b.y) * b.y + double(b.z) * b.z);
  return std::acos(std::clamp(d / (la * lb), -1.0, 1.0));
}

TEST(ShadingNormals, PlanarTerrainGivesThePlaneNormal) {
  const uint32_t nx = 21, ny = 14;
  const double a = 0.37, b = -1.25, c = 4;
  const Placement p{-2, 5, 0.3f, 0.7f};
  std::vector<float> h(nx * ny);
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i)
      h[j * nx + i] = float(a * (p.x0 + double(i) * p.dx) + b * (p.y0 + double(j) * p.dy) + c);
  const Heightfield hf(nx, ny, h.data(), p);
  const ShadingNormals normals(hf);
  const Vec3 expected = normalized(-a, -b, 1);  // the upward normal of z = a x + b y + c
  RandomPoints points(hf, 2);
  for (int k = 0; k < 5000; ++k) {
    const unsigned prim = points.prim();
    float u, v;
    points.uv(&u, &v);
    const Vec3 n = normals.interpolate(prim, u, v);
    EXPECT_NEAR(std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z), 1.0, 1e-6);
    EXPECT_LT(angleBetween(n, expected), 2e-6) << "primID " << prim << " (" << n.x << ", " << n.y << ", " << n.z << ")";
  }
}

// The largest angle between the interpolated normal and the analytic normal of z = f(x, y) over [-1, 1]^2,
// sampled at random points of interior cells (boundary samples have one-sided averages by design).
template <class F, class G>
double normalError(uint32_t n, F f, G gradient) {
  const Placement p{-1, -1, float(2.0 / (n - 1)), float(2.0 / (n - 1))};
  std::vector<float> h(size_t(n) * n);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) h[size_t(j) * n + i] = float(f(p.x0 + double(i) * p.dx, p.y0 + double(j) * p.dy));
  const Heightfield hf(n, n, h.data(), p);
  const ShadingNormals normals(hf);
  RandomPoints points(hf, 4);
  double worst = 0;
  for (int k = 0; k < 4000; ++k) {
    const unsigned prim = points.prim();
    const CellTriangle ct = cellOfPrimitive(hf, prim);
    if (ct.i == 0 || ct.j == 0 || ct.i + 2 == n || ct.j + 2 == n) continue;
    float u, v;
    points.uv(&u, &v);
    const auto tri = triangleVertices(hf, prim);
    const double w0 = 1.0 - double(u) - v;
    const double x = w0 * tri[0].x + u * tri[1].x + v * tri[2].x;
    const double y = w0 * tri[0].y + u * tri[1].y + v * tri[2].y;
    double gx, gy;
    gradient(x, y, &gx, &gy);
    worst = std::max(worst, angleBetween(normals.interpolate(prim, u, v), normalized(-gx, -gy, 1)));
  }
  return worst;
}

// On z = c (x^2 + y^2) the averaged vertex slopes are central differences, exact for a quadratic, and the
// slopes are linear: the interpolated normal is the analytic one up to float rounding.
TEST(ShadingNormals, ParaboloidMatchesTheAnalyticNormal) {
  const double c = 0.8;
  const double err = normalError(
      65, [&](double x, double y) { return c * (x * x + y * y); },
      [&](double x, double y, double* gx, double* gy) { *gx = 2 * c * x, *gy = 2 * c * y; });
  std::cout << "[normals] paraboloid 65^2: max angle error " << err << " rad\n";
  ::testing::Test::RecordProperty("paraboloid65", std::to_string(err));
  EXPECT_LT(err, 2e-6);
}

// On a smooth non-polynomial surface the error is the discretisation's and shrinks with the cell size.
TEST(ShadingNormals, SmoothSurfaceConverges) {
  auto f = [](double x, double y) { return 0.4 * std::sin(3 * x) * std::cos(2 * y); };
  auto g = [](double x, double y, double* gx, double* gy) {
    *gx = 1.2 * std::cos(3 * x) * std::cos(2 * y);
    *gy = -0.8 * std::sin(3 * x) * std::sin(2 * y);
  };
  const double coarse = normalError(17, f, g), fine = normalError(129, f, g);
  std::cout << "[normals] sin*cos max angle error: 17^2 " << coarse << " rad, 129^2 " << fine << " rad\n";
  ::testing::Test::RecordProperty("sincos17", std::to_string(coarse));
  ::testing::Test::RecordProperty("sincos129", std::to_string(fine));
  EXPECT_LT(coarse, 0.1);
  EXPECT_LT(fine, coarse / 16);  // second order in the cell size: 8x finer grid, measured 61x smaller
}

TEST(ShadingNormals, GeometryLookupMatchesAndIsOptional) {
  const uint32_t nx = 48, ny = 40;
  const auto h = ramp(nx, ny);
  const Heightfield hf(nx, ny, h.data(), Placement{0, 0, 0.5f, 0.5f});
  Device device;
  GeometryOptions with;
  with.shadingNormals = true;
  RTCGeometry gWith = newHeightfieldGeometry(device.get(), hf, with);
  RTCGeometry gWithout = newHeightfieldGeometry(device.get(), hf, {});
  const ShadingNormals normals(hf);
  RandomPoints points(hf, 6);
  for (int k = 0; k < 2000; ++k) {
    const unsigned prim = points.prim();
    float u, v;
    points.uv(&u, &v);
    const Vec3 a = shadingNormal(gWith, prim, u, v), b = normals.interpolate(prim, u, v);
    EXPECT_NEAR(a.x, b.x, 1e-6);
    EXPECT_NEAR(a.y, b.y, 1e-6);
    EXPECT_NEAR(a.z, b.z, 1e-6);
  }
  EXPECT_THROW(shadingNormal(gWithout, 0, 0.25f, 0.25f), Error);
  // Normals cost memory only when asked for; the heights are always held.
  const size_t bytesWith = heightfieldGeometryBytes(gWith), bytesWithout = heightfieldGeometryBytes(gWithout);
  std::cout << "[memory] " << nx << "x" << ny << ": " << bytesWithout << " B without normals, " << bytesWith
            << " B with (ShadingNormals::memoryBytes " << normals.memoryBytes() << ")\n";
  EXPECT_GT(bytesWith, bytesWithout);
  EXPECT_GE(bytesWith - bytesWithout, normals.memoryBytes());
  EXPECT_GE(bytesWithout, hf.sampleCount() * sizeof(float));
  releaseHeightfieldGeometry(gWith);
  releaseHeightfieldGeometry(gWithout);
  EXPECT_TRUE(device.errors().empty());
}

// The geometry keeps its own reference to the heights: it still traces after the Heightfield is gone.
TEST(HeightfieldGeometry, OutlivesItsHeightfield) {
  const uint32_t n = 64;
  const auto h = ramp(n, n, 0.05f);
  Device device;
  auto hf = std::make_unique<Heightfield>(n, n, h.data());
  const Heightfield copy = *hf;
  const auto rays = cameraRays(copy, 4000, 8);
  RTCScene scene = rtcNewScene(device.get());
  RTCGeometry g = newHeightfieldGeometry(device.get(), *hf, {});
  rtcAttachGeometry(scene, g);
  rtcCommitScene(scene);
  hf.reset();
  RTCScene ref = rtcNewScene(device.get());
  RTCGeometry t = newTriangleGeometry(device.get(), copy);
  rtcAttachGeometry(ref, t);
  rtcCommitScene(ref);
  const auto a = trace(scene, rays, Path::Intersect1), b = trace(ref, rays, Path::Intersect1);
  int hits = 0;
  for (size_t k = 0; k < rays.size(); ++k) {
    EXPECT_EQ(a[k].hit, b[k].hit);
    hits += b[k].hit;
    if (a[k].hit && b[k].hit) EXPECT_NEAR(a[k].t, b[k].t, 1e-4 * b[k].t);
  }
  EXPECT_GT(hits, 1000);
  rtcReleaseScene(scene);
  rtcReleaseScene(ref);
  releaseHeightfieldGeometry(g);
  rtcReleaseGeometry(t);
  EXPECT_TRUE(device.errors().empty());
}

// The wide tree's 16-bit child ranges, node by node from the root as the walk decodes them, against the true
// range of each child's samples (brute force): each decoded range must bound its child's, and each code be
// the largest that does (the tightest culling). Heights far from 0 against their relief make long runs of
// codes decode to one float; a flat field and 16-bit samples too. Each node's flat mask too: a child is
// marked flat exactly when its samples are all one height.
TEST(WideTree, ChildCodesAreTheTightestThatBoundAndFlatMasksAreExact) {
  const auto relief = fbmHeights(301, 190, 41, 0.02f, 0.3f);
  std::vector<float> lifted(relief.size());
  for (size_t k = 0; k < relief.size(); ++k) lifted[k] = 1000.0f + relief[k];
  const std::vector<float> flat(97 * 97, 3.25f);
  std::vector<uint16_t> q(170 * 211);
  for (size_t k = 0; k < q.size(); ++k) q[k] = uint16_t((k * 2654435761u) >> 20);
  const Heightfield fields[] = {fbmHeightfield(301, 190, 41, 1.0f, 0.3f), Heightfield(301, 190, lifted.data()),
                                Heightfield(97, 97, flat.data()), Heightfield(170, 211, q.data(), {-40.0f, 0.01f})};
  for (const Heightfield& hf : fields) {
    const detail::WideTree tree = detail::buildWideTree(hf, true);
    const uint32_t cx = hf.nx() - 1, cy = hf.ny() - 1;
    ASSERT_GE(tree.levels, 2);
    // The true [min, max] of block (bi, bj) of level b (4^b cells a side), corners included.
    auto truth = [&](int b, uint32_t bi, uint32_t bj) {
      const uint32_t side = 1u << (2 * b);
      float lo = INFINITY, hi = -INFINITY;
      for (uint32_t j = bj * side; j <= std::min((bj + 1) * side, cy); ++j)
        for (uint32_t i = bi * side; i <= std::min((bi + 1) * side, cx); ++i)
          lo = std::min(lo, hf.height(i, j)), hi = std::max(hi, hf.height(i, j));
      return std::pair{lo, hi};
    };
    size_t checked = 0;
    // Each node with its decoded range, from the root down.
    struct Node {
      int level;
      uint32_t i, j;
      float lo, hi;
    };
    std::vector<Node> todo{{tree.levels, 0, 0, hf.minHeight(), hf.maxHeight()}};
    while (!todo.empty()) {
      const Node n = todo.back();
      todo.pop_back();
      const detail::WideNode& w = tree.node(n.level, n.i, n.j);
      const float step = detail::quantStep(n.lo, n.hi);
      for (unsigned s = 0; s < 16; ++s) {
        const uint32_t ci = 4 * n.i + (s & 3), cj = 4 * n.j + (s >> 2);
        if (ci >= tree.nodesX[n.level - 1] || cj >= tree.nodesY[n.level - 1]) continue;
        const auto [lo, hi] = truth(n.level - 1, ci, cj);
        float dlo = n.lo, dhi = n.hi;
        detail::decodeChild(w, s, dlo, dhi);
        ASSERT_LE(dlo, lo) << "level " << n.level << " node " << n.i << "," << n.j << " child " << s;
        ASSERT_GE(dhi, hi) << "level " << n.level << " node " << n.i << "," << n.j << " child " << s;
        if (step > 0.0f) {
          EXPECT_TRUE(w.lo[s] == detail::kQuantMax || detail::decodeMin(n.lo, w.lo[s] + 1u, step) > lo);
          EXPECT_TRUE(w.hi[s] == detail::kQuantMax || detail::decodeMax(n.hi, w.hi[s] + 1u, step) < hi);
        }
        EXPECT_EQ((tree.flatChildren(n.level, n.i, n.j) >> s) & 1u, lo == hi ? 1u : 0u)
            << "level " << n.level << " node " << n.i << "," << n.j << " child " << s;
        ++checked;
        if (n.level - 1 >= 2) todo.push_back({n.level - 1, ci, cj, dlo, dhi});
      }
    }
    EXPECT_GT(checked, 16u);
  }
}

}  // namespace
}  // namespace hfe::test
