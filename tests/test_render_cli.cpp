// viewer_offline as a user runs it: malformed scenes exit non-zero with file:line and write no image;
// good scenes write the image named by -o (or the Film filename inside a -o folder) and print the summary.
#include "render/film.h"

#include <hfembree/image_file.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/shared_data.h"
#include "support/temp_dir.h"
#include "util/child_process.h"

namespace fs = std::filesystem;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_render_cli"); }

fs::path writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// viewer_offline run in dir with args.
hfe::util::ChildResult viewer(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), HFE_VIEWER_OFFLINE);
  hfe::util::ChildOptions options;
  options.workDir = dir;
  return hfe::util::runChild(args, options);
}

const char* kSphereScene =
    "Film \"image\" \"string filename\" \"film.png\" \"integer xresolution\" [32] \"integer yresolution\" [24]\n"
    "Sampler \"stratified\" \"integer xsamples\" 1 \"integer ysamples\" 1\n"
    "LookAt 0 0 -5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\nWorldBegin\n"
    "LightSource \"point\" \"point from\" [0 0 -5] \"color I\" [30 30 30]\n"
    "Material \"plastic\" \"color Kd\" [.5 .3 .2] \"color Ks\" [.4 .4 .4] \"float roughness\" .05\n"
    "Shape \"sphere\"\nWorldEnd\n";

TEST(ViewerOffline, MalformedSceneExitsNonZeroWithFileLineAndWritesNothing) {
  const fs::path dir = tempDir();
  writeText(
      dir / "bad.pbrt",
      "Film \"image\"\nCamera \"perspective\"\nWorldBegin\nShape \"sphere\" \"float radius\" \"big\"\nWorldEnd\n");
  const hfe::util::ChildResult r = viewer(dir, {"bad.pbrt", "-o", "out.png", "--quiet"});
  EXPECT_NE(r.exitCode(), 0);
  EXPECT_NE(r.err.find("bad.pbrt:4: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Shape \"sphere\""), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_FALSE(fs::exists(dir / "pbrt.exr"));
}

TEST(ViewerOffline, UnsupportedOutputFormatWritesNothing) {
  const fs::path dir = tempDir();
  writeText(dir / "s.pbrt", kSphereScene);
  const hfe::util::ChildResult r = viewer(dir, {"s.pbrt", "-o", "out.jpg", "--quiet"});
  EXPECT_NE(r.exitCode(), 0);
  EXPECT_NE(r.err.find("out.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.jpg"));
}

// A texture in a format only OpenImageIO reads, with its plugin out of reach: an error at the Texture's
// file:line that names the format, and no image.
TEST(ViewerOffline, ATiffTextureWithoutTheOpenImageIoPluginIsAnErrorNamingTheFormat) {
  const fs::path dir = tempDir();
  hfe::io::ImageFile tiff;
  tiff.header = {2, 2, 1, hfe::io::PixelType::Float};
  tiff.pixels.resize(4 * sizeof(float));
  hfe::io::writeImageFile((dir / "t.tif").string(), tiff);  // this process finds the plugin
  std::string scene = kSphereScene;
  scene.insert(scene.find("Material"), "Texture \"t\" \"color\" \"imagemap\" \"string filename\" \"t.tif\"\n");
  writeText(dir / "s.pbrt", scene);
  hfe::util::ChildOptions options;
  options.workDir = dir;
  const hfe::util::ChildResult r =
      hfe::util::runChild({"/usr/bin/env", "HFEMBREE_OIIO_PLUGIN=" + (dir / "absent.so").string(), HFE_VIEWER_OFFLINE,
                           "s.pbrt", "-o", "out.png", "--quiet"},
                          options);
  EXPECT_NE(r.exitCode(), 0);
  EXPECT_NE(r.err.find("s.pbrt:7: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reading TIFF images needs OpenImageIO"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  // The control: with the plugin, the same scene renders.
  EXPECT_EQ(viewer(dir, {"s.pbrt", "-o", "out.png", "--quiet"}).exitCode(), 0);
  EXPECT_TRUE(fs::exists(dir / "out.png"));
}

TEST(ViewerOffline, BadOptionsAreRejected) {
  const fs::path dir = tempDir();
  writeText(dir / "s.pbrt", kSphereScene);
  EXPECT_NE(viewer(dir, {"s.pbrt", "--accel", "kdtree"}).exitCode(), 0);
  EXPECT_NE(viewer(dir, {"s.pbrt", "--spp", "0"}).exitCode(), 0);
  EXPECT_NE(viewer(dir, {"s.pbrt", "--shading", "phong"}).exitCode(), 0);
  EXPECT_NE(viewer(dir, {"nosuchscene.pbrt"}).exitCode(), 0);
  EXPECT_FALSE(fs::exists(dir / "film.png"));
}

TEST(ViewerOffline, WritesTheFilmFileIntoAnOutputFolderAndPrintsTheSummary) {
  const fs::path dir = tempDir();
  writeText(dir / "s.pbrt", kSphereScene);
  fs::create_directories(dir / "out");
  const hfe::util::ChildResult r = viewer(dir, {"s.pbrt", "-o", "out", "--quiet", "--threads", "1"});
  ASSERT_EQ(r.exitCode(), 0) << r.err;
  const hfe::render::Image img = hfe::render::readImage((dir / "out" / "film.png").string());
  EXPECT_EQ(img.width, 32);
  EXPECT_EQ(img.height, 24);
  // The sphere fills the centre and is lit; the corners are background.
  EXPECT_GT(img.at(16, 12).r, 0.1f);
  EXPECT_EQ(img.at(0, 0).r, 0.0f);
  for (const char* word : {"parse", "build", "render", "rays/s", "peak", "heightfields"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << " missing from:\n" << r.out;
  EXPECT_EQ(r.err, "");  // no progress bar when stderr is not a terminal
}

TEST(ViewerOffline, CompareAccelOnTheCourseTestScene) {
  HFE_REQUIRE_SHARED(scene, "scenes/cs348b/hftest.pbrt");
  const fs::path dir = tempDir();
  const hfe::util::ChildResult r = viewer(dir, {scene.string(), "-o", "hf.exr", "--compare-accel", "--quiet"});
  ASSERT_EQ(r.exitCode(), 0) << r.err;
  EXPECT_NE(r.out.find("dda vs bvh: 0 of 65536 pixels differ"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "hf.exr"));
}

// The README's first command, on the project's own demo scene and the terrain the build generated.
TEST(ViewerOffline, RendersTheDemoScene) {
  const fs::path data = fs::path(HFE_BINARY_DIR) / "data";
  if (!fs::exists(data / "demo-land.pbrt")) GTEST_SKIP() << "no generated demo terrain in " << data;
  const fs::path dir = tempDir();
  const fs::path scene = fs::path(HFE_SOURCE_DIR) / "data" / "demo.pbrt";
  const hfe::util::ChildResult r =
      viewer(dir, {scene.string(), "-I", data.string(), "-o", "demo.png", "--spp", "1", "--quiet"});
  ASSERT_EQ(r.exitCode(), 0) << r.err;
  const hfe::render::Image img = hfe::render::readImage((dir / "demo.png").string());
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 400);
  // Sky (bluish) at the top, lit land or water (not black) along the bottom row.
  const hfe::render::Rgb sky = img.at(320, 5);
  EXPECT_GT(sky.b, sky.r);
  EXPECT_GT(sky.b, 0.3f);
  int dark = 0;
  for (int x = 0; x < img.width; ++x) dark += img.at(x, img.height - 1).r + img.at(x, img.height - 1).b < 0.02f;
  EXPECT_LT(dark, img.width / 10);
}

}  // namespace
