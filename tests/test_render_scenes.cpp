// The CS348B scenes, rendered unchanged with the heightfields as DDA and as BVH, against the stock pbrt-v2
// reference renders (the independent oracle): PSNR and the fraction of pixels off by more than 0.05, over
// RGB clamped to [0, 1], with per-scene thresholds set from measurement with a margin. The DDA and BVH
// images must be identical except for a few pixels where the two geometries disagree on a hit.
//
// Under the sanitizers (HFE_RENDER_REDUCED) the scenes render at 1 sample per pixel to keep the suite's
// time; the references are 4 spp, so those runs check against their own, lower, thresholds.
#include "render/film.h"
#include "render/image_metrics.h"
#include "render/render_scene.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"
#include "render/camera.h"
#include "render/sampler.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "shared_data.h"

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

// Thresholds from the measured values (Release, 4 spp: hftest 51.9 dB / 0.19 %, landsea-0 36.5 / 1.04,
// landsea-1 47.1 / 0.27, landsea-2 51.0 / 0.14, texture 41.6 / 0.95; dda and bvh alike) less about 3 dB,
// and about twice the fraction off. The remaining differences are sampling noise at edges (pbrt's
// bestcandidate pattern versus our jitter) and pbrt's EWA texture filtering versus bilinear lookups.
INSTANTIATE_TEST_SUITE_P(Cs348b, CourseScene,
                         ::testing::Values(SceneCase{"hftest", {48, 0.005}, {40, 0.02}, 2},
                                           SceneCase{"landsea-0", {33.5, 0.02}, {28, 0.05}, 10},
                                           SceneCase{"landsea-1", {44, 0.006}, {36, 0.03}, 10},
                                           SceneCase{"landsea-2", {48, 0.004}, {40, 0.02}, 10},
                                           SceneCase{"texture", {38.5, 0.02}, {32, 0.05}, 10}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

TEST(CourseScenes, SameImageForOneAndTwoThreads) {
  HFE_REQUIRE_SHARED(file, "scenes/cs348b/landsea-0.pbrt");
  const SceneDesc scene = parseScene(file);
  const Image one = render(scene, Accel::Dda, ShadingMode::Auto, 1);
  const Image two = render(scene, Accel::Dda, ShadingMode::Auto, 2);
  EXPECT_EQ(countDifferingPixels(one, two), 0u);
}

}  // namespace
