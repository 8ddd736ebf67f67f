// The CS348B scenes, rendered unchanged with the heightfields as DDA and as BVH, against the stock pbrt-v2
// reference renders (the independent oracle): PSNR and the fraction of pixels off by more than 0.05, over
// RGB clamped to [0, 1], with per-scene thresholds set from measurement with a margin. The DDA and BVH
// images must be identical except for a few pixels where the two geometries disagree on a hit.
//
// Under the sanitizers (HFE_RENDER_REDUCED) the scenes render at 1 sample per pixel to keep the suite's
// time; the references are 4 spp, so those runs check against their own, lower, thresholds.
#include "render/camera.h"
#include "render/film.h"
#include "render/image_metrics.h"
#include "render/render_scene.h"
#include "render/sampler.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "support/shared_data.h"
#include "support/temp_dir.h"
#include "util/child_process.h"

namespace fs = std::filesystem;
using namespace hfe::render;

namespace {

#ifdef HFE_RENDER_REDUCED
constexpr int kSpp = 1;
constexpr bool kReduced = true;
#else
constexpr int kSpp = 0;  // the scene's: 4, as the references
constexpr bool kReduced = false;
#endif

Image render(const SceneDesc& scene, Accel accel, ShadingMode shading = ShadingMode::Auto, int threads = 2) {
  BuildOptions options;
  options.accel = accel;
  options.shading = shading;
  RenderSettings settings;
  settings.samplesPerPixel = kSpp;
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    const RenderScene rs(scene, options);
    return renderImage(rs, settings).image;
  });
}

// Where the test leaves its images for people to look at, if HFE_RENDER_OUT is set.
void keep(const Image& image, const std::string& name) {
  if (const char* dir = std::getenv("HFE_RENDER_OUT"); dir && *dir) writeImage((fs::path(dir) / name).string(), image);
}

struct Thresholds {
  double minPsnr, maxOff;
};

struct SceneCase {
  const char* name;
  Thresholds full, reduced;  // at the reference's 4 spp; at 1 spp (sanitizer builds)
  size_t maxAccelDiff;       // pixels where dda and bvh may differ
};

void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

void expectClose(const Image& image, const Image& reference, const Thresholds& t, const std::string& what,
                 const std::vector<uint8_t>& mask = {}) {
  const ImageDifference d = compareImages(image, reference, 0.05f, mask);
  std::cout << "[ metric ] " << what << ": PSNR " << d.psnr << " dB, off>0.05 " << 100 * d.fractionOff << " % of "
            << d.pixels << " pixels\n";
  EXPECT_GE(d.psnr, t.minPsnr) << what;
  EXPECT_LE(d.fractionOff, t.maxOff) << what;
}

class CourseScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(CourseScene, DdaAndBvhMatchTheReference) {
  const SceneCase& c = GetParam();
  HFE_REQUIRE_SHARED(file, std::string("scenes/cs348b/") + c.name + ".pbrt");
  HFE_REQUIRE_SHARED(refFile, std::string("scenes/cs348b/reference-renders/") + c.name + ".exr");
  const SceneDesc scene = parseScene(file);
  const Image reference = readImage(refFile.string());
  ASSERT_EQ(reference.width, scene.film.xResolution);
  ASSERT_EQ(reference.height, scene.film.yResolution);
  const Thresholds& t = kReduced ? c.reduced : c.full;

  const Image dda = render(scene, Accel::Dda);
  const Image bvh = render(scene, Accel::Bvh);
  keep(dda, std::string(c.name) + "-dda.exr");
  keep(bvh, std::string(c.name) + "-bvh.exr");
  expectClose(dda, reference, t, std::string(c.name) + " dda");
  expectClose(bvh, reference, t, std::string(c.name) + " bvh");
  const size_t differing = countDifferingPixels(dda, bvh);
  std::cout << "[ metric ] " << c.name << ": dda vs bvh " << differing << " differing pixels\n";
  EXPECT_LE(differing, c.maxAccelDiff);
}

// Thresholds from the measured values less about 3 dB and about twice the fraction off. Release, 4 spp:
// hftest 51.9 dB / 0.19 %, landsea-0 36.5 / 1.04, landsea-1 47.1 / 0.27, landsea-2 51.0 / 0.14, texture
// 41.6 / 0.95 (dda and bvh alike). Sanitizer build, 1 spp: hftest 45.6 / 0.49, landsea-0 31.0 / 2.61,
// landsea-1 40.4 / 1.04, landsea-2 44.5 / 0.38, texture 34.7 / 4.98. What remains is sampling noise at
// edges (pbrt's bestcandidate pattern versus our jitter) and pbrt's EWA texture filtering versus
// bilinear lookups (the grid lines of texture.pbrt, the sun of the sky map).
INSTANTIATE_TEST_SUITE_P(Cs348b, CourseScene,
                         ::testing::Values(SceneCase{"hftest", {48, 0.005}, {42, 0.01}, 2},
                                           SceneCase{"landsea-0", {33.5, 0.02}, {28, 0.05}, 10},
                                           SceneCase{"landsea-1", {44, 0.006}, {37, 0.02}, 10},
                                           SceneCase{"landsea-2", {48, 0.004}, {41, 0.008}, 10},
                                           SceneCase{"texture", {38.5, 0.02}, {31.5, 0.09}, 10}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// landsea-big includes sea-l.pbrt, which no public copy has: hf_terrain --preset sea-l makes a stand-in
// of the same role, so only the land can be compared. The mask keeps the pixels whose every sample's
// camera ray first hits land.pbrt at a point more than 1.25 sea units (Scale .04: 0.05 scene units)
// off the sea's z = 0 plane on the camera's side (the course's camera is on the sea frame's -z side),
// 2.5 times the +-0.5 amplitude sea-l has: no sea of that amplitude can cover
// such a point, nor shadow it (the light sits at the camera, so the shadow ray retraces the camera ray),
// and land is matte, so the sea's own shape is not seen in it.
TEST(CourseScenes, LandseaBigLandMatchesTheReference) {
#ifndef HFE_HF_TERRAIN
  GTEST_SKIP() << "hf_terrain is not built";
#else
  HFE_REQUIRE_SHARED(file, "scenes/cs348b/landsea-big.pbrt");
  HFE_REQUIRE_SHARED(refFile, "scenes/cs348b/reference-renders/landsea-big.exr");
  const fs::path dir = hfe::test::testTempDir("test_render_scenes", true);
  const std::vector<std::string> seaL = {HFE_HF_TERRAIN, "--preset", "sea-l", "-o", (dir / "sea-l.pbrt").string()};
  const hfe::util::ChildResult made = hfe::util::runChild(seaL);
  ASSERT_TRUE(made.succeeded()) << hfe::util::commandLine(seaL) << ": " << made.describe() << "\n" << made.err;
  const SceneDesc scene = parseScene(file, {dir});
  ASSERT_EQ(scene.shapes.size(), 3u);
  const int land = 1, sea = 2;
  ASSERT_NE(scene.shapes[land].location.file.find("land.pbrt"), std::string::npos);
  ASSERT_EQ(scene.shapes[sea].heightfield->nx(), 1000u);
  const Image reference = readImage(refFile.string());

  // The mask, from the same camera samples as the render.
  const int w = scene.film.xResolution, h = scene.film.yResolution;
  std::vector<uint8_t> mask(size_t(w) * size_t(h), 0);
  {
    const RenderScene rs(scene, {});
    const Camera camera(scene.camera, w, h);
    const Transform worldToSea = scene.shapes[sea].objectToWorld.inverse();
    const float cameraSide = worldToSea.point(scene.camera.cameraToWorld.point({0, 0, 0})).z > 0 ? 1.0f : -1.0f;
    int sx = scene.sampler.xSamples, sy = scene.sampler.ySamples;
    if (kSpp > 0) stratify(kSpp, &sx, &sy);
    const PixelSampler sampler(sx, sy, true);
    std::vector<PixelSample> samples;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        sampler.pixelSamples(uint64_t(y) * uint64_t(w) + uint64_t(x), &samples);
        bool all = true;
        for (const PixelSample& s : samples) {
          Ray ray;
          camera.generateRay(float(x) + s.x, float(y) + s.y, &ray.org, &ray.dir);
          ray.tFar = std::numeric_limits<float>::infinity();
          SurfaceHit hit;
          all =
              all && rs.intersect(ray, &hit) && hit.shape == land && cameraSide * worldToSea.point(hit.sp.p).z > 1.25f;
        }
        mask[size_t(y) * size_t(w) + size_t(x)] = all;
      }
  }
  const size_t landPixels = size_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
  std::cout << "[ metric ] landsea-big: " << landPixels << " land pixels in the mask\n";
  ASSERT_GT(landPixels, mask.size() / 10);  // a real comparison, not an empty one
  Image maskImage{w, h, std::vector<Rgb>(mask.size())};
  for (size_t i = 0; i < mask.size(); ++i) maskImage.pixels[i] = Rgb(mask[i] ? 1.0f : 0.0f);
  keep(maskImage, "landsea-big-mask.png");

  const Image dda = render(scene, Accel::Dda);
  const Image bvh = render(scene, Accel::Bvh);
  keep(dda, "landsea-big-dda.exr");
  keep(bvh, "landsea-big-bvh.exr");
  // Measured over the mask: 44.6 dB, 0.45 % off at 4 spp; 37.1 dB, 2.4 % at 1 spp (sanitizer build); dda
  // and bvh alike. The whole image (27.3 dB, 3.9 % off at 4 spp) is printed for information only.
  const Thresholds t = kReduced ? Thresholds{34, 0.045} : Thresholds{42, 0.01};
  expectClose(dda, reference, t, "landsea-big dda, land", mask);
  expectClose(bvh, reference, t, "landsea-big bvh, land", mask);
  const ImageDifference whole = compareImages(dda, reference);
  std::cout << "[ metric ] landsea-big dda, whole image (sea differs): PSNR " << whole.psnr << " dB, off>0.05 "
            << 100 * whole.fractionOff << " %\n";
  const size_t differing = countDifferingPixels(dda, bvh);
  std::cout << "[ metric ] landsea-big: dda vs bvh " << differing << " differing pixels\n";
  EXPECT_LE(differing, 30u);
  fs::remove_all(dir);
#endif
}

// heightfield2 is the smooth-shaded heightfield: with --shading flat it must render exactly as the
// faceted "heightfield" scene; with auto (smooth) it differs on the heightfield only, the same for dda
// and bvh.
TEST(CourseScenes, Heightfield2IsTheSmoothHeightfield) {
  HFE_REQUIRE_SHARED(file, "scenes/cs348b/hftest.pbrt");
  HFE_REQUIRE_SHARED(file2, "scenes/cs348b/heightfields2_input/hftest.pbrt");
  const SceneDesc faceted = parseScene(file);
  const SceneDesc smooth = parseScene(file2);
  ASSERT_TRUE(smooth.shapes.at(0).smoothByDefault);
  const Image flatRef = render(faceted, Accel::Dda);
  EXPECT_EQ(countDifferingPixels(render(smooth, Accel::Dda, ShadingMode::Flat), flatRef), 0u);
  EXPECT_EQ(countDifferingPixels(render(faceted, Accel::Dda, ShadingMode::Flat), flatRef), 0u);
  const Image smoothDda = render(smooth, Accel::Dda);
  const Image smoothBvh = render(smooth, Accel::Bvh);
  keep(smoothDda, "hftest_2-dda.exr");
  EXPECT_LE(countDifferingPixels(smoothDda, smoothBvh), 2u);
  EXPECT_EQ(countDifferingPixels(render(faceted, Accel::Dda, ShadingMode::Smooth), smoothDda), 0u);
  // Smooth normals change the shading over the heightfield (about a third of this view) and nothing else.
  size_t changed = 0, changedOffSurface = 0;
  for (size_t i = 0; i < flatRef.pixels.size(); ++i) {
    const bool differs = std::fabs(flatRef.pixels[i].r - smoothDda.pixels[i].r) > 1e-3f;
    changed += differs;
    changedOffSurface += differs && flatRef.pixels[i].r == 0;
  }
  EXPECT_GT(changed, flatRef.pixels.size() / 5);
  EXPECT_EQ(changedOffSurface, 0u);
}

// The trianglemesh path (world-space Embree mesh, barycentric uv) against the heightfield path: texture.pbrt
// with land.pbrt written out as the same triangles (pbrt's split and uv) must render the same image up to
// rounding at silhouettes.
TEST(CourseScenes, TriangleMeshOfTheLandRendersAsTheHeightfield) {
  HFE_REQUIRE_SHARED(file, "scenes/cs348b/texture.pbrt");
  const SceneDesc scene = parseScene(file);
  const hfe::Heightfield& hf = *scene.shapes.at(0).heightfield;
  std::ostringstream mesh;
  mesh << "Shape \"trianglemesh\" \"integer indices\" [";
  for (uint32_t j = 0; j + 1 < hf.ny(); ++j)
    for (uint32_t i = 0; i + 1 < hf.nx(); ++i) {
      const uint32_t v = j * hf.nx() + i;
      mesh << v << ' ' << v + 1 << ' ' << v + 1 + hf.nx() << ' ' << v << ' ' << v + 1 + hf.nx() << ' ' << v + hf.nx()
           << '\n';
    }
  mesh << "] \"point P\" [";
  mesh.precision(9);
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i) {
      const hfe::Vec3 p = hf.vertex(i, j);
      mesh << p.x << ' ' << p.y << ' ' << p.z << '\n';
    }
  mesh << "] \"float uv\" [";
  for (uint32_t j = 0; j < hf.ny(); ++j)
    for (uint32_t i = 0; i < hf.nx(); ++i)
      mesh << float(i) / float(hf.nx() - 1) << ' ' << float(j) / float(hf.ny() - 1) << '\n';
  mesh << "]\n";
  const fs::path dir = hfe::test::testTempDir("test_render_scenes", true);
  std::ofstream(dir / "land.pbrt") << mesh.str();
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  std::ofstream(dir / "texture.pbrt") << text.str();
  const SceneDesc meshScene = parseScene(dir / "texture.pbrt", {file.parent_path()});
  ASSERT_EQ(meshScene.shapes.at(0).kind, ShapeKind::TriangleMesh);
  const Image a = render(scene, Accel::Dda), b = render(meshScene, Accel::Dda);
  const ImageDifference d = compareImages(a, b);
  std::cout << "[ metric ] texture, heightfield vs trianglemesh: PSNR " << d.psnr << " dB, off>0.05 "
            << 100 * d.fractionOff << " %\n";
  EXPECT_GT(d.psnr, 70);  // measured 78.7 dB, 1 pixel off
  EXPECT_LT(d.fractionOff, 1e-4);
  fs::remove_all(dir);
}

TEST(CourseScenes, SameImageForOneAndTwoThreads) {
  HFE_REQUIRE_SHARED(file, "scenes/cs348b/landsea-0.pbrt");
  const SceneDesc scene = parseScene(file);
  const Image one = render(scene, Accel::Dda, ShadingMode::Auto, 1);
  const Image two = render(scene, Accel::Dda, ShadingMode::Auto, 2);
  EXPECT_EQ(countDifferingPixels(one, two), 0u);
}

}  // namespace
