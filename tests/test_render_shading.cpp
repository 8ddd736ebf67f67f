// The tracer's parts against formulas evaluated here independently: pbrt-v2's lights (1/r^2, the spot
// cone, distant), camera (fov on the shorter axis, raster y down), textures (t = 0 is the image's top
// row, bilinear between texel centres, repeat wrap; checkerboard) and materials (Lambert, two-sidedness,
// pbrt-v2's Blinn microfacet for plastic).
#include "render/camera.h"
#include "render/film.h"
#include "render/lights.h"
#include "render/materials.h"
#include "render/scene_parser.h"
#include "render/textures.h"
#include "support/temp_dir.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace hfe::render;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_render_shading"); }

SceneDesc parseWorld(const std::string& world, const std::string& options = "") {
  const fs::path p = tempDir() / "s.pbrt";
  std::ofstream(p) << options << "Camera \"perspective\"\nWorldBegin\n" << world << "WorldEnd\n";
  return parseScene(p);
}

constexpr float kPi = 3.14159265358979f;

TEST(Lights, PointFallsOffWithTheSquareOfTheDistance) {
  const SceneDesc s = parseWorld("Translate 1 2 3\nLightSource \"point\" \"color I\" [8 4 2]\n");
  const LightSample a = sampleLight(s.lights.at(0), {1, 2, 5});  // 2 above the light
  EXPECT_FLOAT_EQ(a.li.r, 8.0f / 4);
  EXPECT_FLOAT_EQ(a.li.b, 2.0f / 4);
  EXPECT_NEAR(a.wi.z, -1, 1e-6);
  // The shadow ray ends at the light (pbrt-v2's VisibilityTester: p + t (light - p), t < 1).
  EXPECT_FLOAT_EQ(a.tFar, 1);
  EXPECT_NEAR(a.shadowDir.z, -2, 1e-6);
}

TEST(Lights, SpotConeAndFalloff) {
  // The axis along (1, 2, 0), off the coordinate axes so that the light's frame is not its own inverse.
  const SceneDesc s = parseWorld(
      "LightSource \"spot\" \"point from\" [0 0 0] \"point to\" [1 2 0] \"float coneangle\" 30 "
      "\"float conedeltaangle\" 10 \"color I\" [1 1 1]\n");
  const LightDesc& l = s.lights.at(0);
  const float axis = std::atan2(2.0f, 1.0f);
  auto at = [&](float degreesOff) {
    const float a = axis + degreesOff * kPi / 180;
    return Vec3f{2 * std::cos(a), 2 * std::sin(a), 0};
  };
  EXPECT_NEAR(sampleLight(l, at(0)).li.r, 0.25f, 1e-6);   // on the axis: full intensity, 1/r^2
  EXPECT_NEAR(sampleLight(l, at(15)).li.r, 0.25f, 1e-6);  // inside the falloff start (20 degrees)
  EXPECT_EQ(sampleLight(l, at(90)).li.r, 0.0f);
  EXPECT_EQ(sampleLight(l, at(-35)).li.r, 0.0f);
  EXPECT_EQ(sampleLight(l, {0, 0, 2}).li.r, 0.0f);
  // 25 degrees off the axis: between the falloff start (20) and the edge (30), pbrt's delta^4.
  const float c25 = std::cos(25 * kPi / 180), c30 = std::cos(30 * kPi / 180), c20 = std::cos(20 * kPi / 180);
  const float delta = (c25 - c30) / (c20 - c30);
  EXPECT_NEAR(sampleLight(l, at(-25)).li.r, 0.25f * std::pow(delta, 4.0f), 1e-5);
}

TEST(Lights, DistantShinesFromFromTowardsTo) {
  const SceneDesc s = parseWorld(
      "Rotate 90 0 0 1\nLightSource \"distant\" \"point from\" [1 0 0] \"point to\" [0 0 0] \"color L\" [3 3 3]\n");
  const LightSample ls = sampleLight(s.lights.at(0), {5, 5, 5});
  EXPECT_NEAR(ls.wi.x, 0, 1e-6);  // +x rotated by 90 degrees about z
  EXPECT_NEAR(ls.wi.y, 1, 1e-6);
  EXPECT_FLOAT_EQ(ls.li.g, 3);
  EXPECT_TRUE(std::isinf(ls.tFar));
}

TEST(Camera, FovSpansTheShorterAxisAndRasterYPointsDown) {
  CameraDesc desc;  // identity: camera space is world space
  desc.fov = 60;
  const Camera wide(desc, 200, 100);
  Vec3f o, d;
  // Top edge centre of a 200x100 image: 30 degrees above the axis (y is the shorter axis).
  wide.generateRay(100, 0, &o, &d);
  EXPECT_NEAR(std::atan2(d.y, d.z) * 180 / kPi, 30, 1e-4);
  // Right edge centre: tan = 2 tan(30 degrees) (aspect 2); +x to the right.
  wide.generateRay(200, 50, &o, &d);
  EXPECT_NEAR(d.x / d.z, 2 * std::tan(30 * kPi / 180), 1e-5);
  const Camera tall(desc, 100, 200);
  tall.generateRay(100, 100, &o, &d);  // right edge of a tall image: the shorter axis
  EXPECT_NEAR(std::atan2(d.x, d.z) * 180 / kPi, 30, 1e-4);
  EXPECT_NEAR(length(d), 1, 1e-6);
}

TEST(Textures, ImagemapTopRowIsTZeroBilinearAndRepeat) {
  const fs::path dir = tempDir();
  // A 2x2 image: top row (0.1, 0.2), bottom row (0.3, 0.4) in red.
  Image img{2, 2, {Rgb(0.1f, 0, 0), Rgb(0.2f, 0, 0), Rgb(0.3f, 0, 0), Rgb(0.4f, 0, 0)}};
  writeImage((dir / "t.exr").string(), img);
  std::ofstream(dir / "s.pbrt") << "Camera \"perspective\"\nWorldBegin\n"
                                   "Texture \"t\" \"color\" \"imagemap\" \"string filename\" \"t.exr\"\nWorldEnd\n";
  const SceneDesc s = parseScene(dir / "s.pbrt");
  const TextureSet set(s.textures);
  const TextureRef t{0, {}};
  // Texel centres sit at (i + 0.5) / 2.
  EXPECT_NEAR(set.evaluate(t, 0.25f, 0.25f).r, 0.1f, 1e-6);  // s = u, t = v: top-left
  EXPECT_NEAR(set.evaluate(t, 0.75f, 0.25f).r, 0.2f, 1e-6);
  EXPECT_NEAR(set.evaluate(t, 0.25f, 0.75f).r, 0.3f, 1e-6);   // larger t: lower row
  EXPECT_NEAR(set.evaluate(t, 0.5f, 0.5f).r, 0.25f, 1e-6);    // bilinear: the mean of the four
  EXPECT_NEAR(set.evaluate(t, 1.25f, -0.75f).r, 0.1f, 1e-6);  // repeat
  // At u = 0 the lookup blends column 0 with column 1 wrapped around from the left edge.
  EXPECT_NEAR(set.evaluate(t, 0.0f, 0.25f).r, 0.15f, 1e-6);
}

TEST(Textures, OneChannelImageAsFloatAndColorTextures) {
  const fs::path dir = tempDir();
  const float grey[4] = {0.1f, 0.2f, 0.3f, 0.4f};
  auto out = OIIO::ImageOutput::create((dir / "g.exr").string());
  ASSERT_TRUE(out && out->open((dir / "g.exr").string(), OIIO::ImageSpec(2, 2, 1, OIIO::TypeDesc::FLOAT)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, grey) && out->close());
  std::ofstream(dir / "s.pbrt")
      << "Camera \"perspective\"\nWorldBegin\n"
         "Texture \"f\" \"float\" \"imagemap\" \"string filename\" \"g.exr\" \"float scale\" 2\n"
         "Texture \"c\" \"color\" \"imagemap\" \"string filename\" \"g.exr\" \"bool gamma\" \"true\"\n"
         "WorldEnd\n";
  const SceneDesc s = parseScene(dir / "s.pbrt");
  const TextureSet set(s.textures);
  EXPECT_NEAR(set.evaluate({0, {}}, 0.75f, 0.75f).r, 2 * 0.4f, 1e-6);  // scale
  const Rgb c = set.evaluate({1, {}}, 0.75f, 0.25f);                   // grey replicated, gamma 2.2
  EXPECT_NEAR(c.r, std::pow(0.2f, 2.2f), 1e-6);
  EXPECT_EQ(c.r, c.g);
  EXPECT_EQ(c.g, c.b);
}

TEST(Textures, CheckerboardAlternatesOnTheScaledGrid) {
  const SceneDesc s = parseWorld(
      "Texture \"c\" \"color\" \"checkerboard\" \"float uscale\" 4 \"float vscale\" 4 \"color tex1\" [1 0 0] "
      "\"color tex2\" [0 0 1]\n");
  const TextureSet set(s.textures);
  const TextureRef c{0, {}};
  EXPECT_EQ(set.evaluate(c, 0.1f, 0.1f).r, 1);  // cell (0, 0)
  EXPECT_EQ(set.evaluate(c, 0.3f, 0.1f).b, 1);  // cell (1, 0)
  EXPECT_EQ(set.evaluate(c, 0.3f, 0.3f).r, 1);  // cell (1, 1)
}

TEST(Materials, MatteIsLambertianAndOneSidedPerGeometricNormal) {
  const SceneDesc s = parseWorld("Material \"matte\" \"color Kd\" [.5 .25 1]\n");
  const TextureSet set(s.textures);
  ShadingPoint sp;
  sp.ng = sp.ns = {0, 0, 1};
  const Bsdf bsdf(s.materials.back(), set, sp);
  const Vec3f wo = normalize(Vec3f{1, 0, 1}), wi = normalize(Vec3f{-1, 2, 3});
  EXPECT_NEAR(bsdf.f(wo, wi).r, 0.5f / kPi, 1e-7);
  EXPECT_NEAR(bsdf.f(wo, wi).b, 1.0f / kPi, 1e-7);
  EXPECT_TRUE(bsdf.f(wo, {wi.x, wi.y, -wi.z}).isBlack());                    // light behind the surface
  EXPECT_FALSE(bsdf.f({wo.x, wo.y, -wo.z}, {wi.x, wi.y, -wi.z}).isBlack());  // seen and lit from below
}

TEST(Materials, PlasticIsLambertPlusPbrtV2Blinn) {
  const SceneDesc s =
      parseWorld("Material \"plastic\" \"color Kd\" [.2 .2 .2] \"color Ks\" [.5 .5 .5] \"float roughness\" .25\n");
  const TextureSet set(s.textures);
  ShadingPoint sp;
  sp.ng = sp.ns = {0, 0, 1};
  const Bsdf bsdf(s.materials.back(), set, sp);
  const Vec3f wo = normalize(Vec3f{0.3f, 0, 1}), wi = normalize(Vec3f{-0.2f, 0.1f, 1});
  // pbrt-v2: D = (e+2)/(2 pi) cos^e(h), G = min(1, 2 nh no / (wo.h), 2 nh ni / (wo.h)), F = dielectric
  // Fresnel with eta_i 1.5, eta_t 1 at wi.h, f = Ks D G F / (4 ni no); e = 1 / roughness.
  const Vec3f h = normalize(wi + wo);
  const double e = 4, nh = h.z, no = wo.z, ni = wi.z, oh = dot(wo, h);
  const double d = (e + 2) / (2 * kPi) * std::pow(nh, e);
  const double g = std::min({1.0, 2 * nh * no / oh, 2 * nh * ni / oh});
  const double ci = dot(wi, h), st = 1.5 * std::sqrt(1 - ci * ci), ct = std::sqrt(1 - st * st);
  const double rpar = (1 * ci - 1.5 * ct) / (1 * ci + 1.5 * ct), rper = (1.5 * ci - 1 * ct) / (1.5 * ci + 1 * ct);
  const double fr = (rpar * rpar + rper * rper) / 2;
  const double expected = 0.2 / kPi + 0.5 * d * g * fr / (4 * ni * no);
  EXPECT_NEAR(bsdf.f(wo, wi).r, expected, 1e-5 * expected);
}

}  // namespace
