// hf_bench --pbrt (issue 19's side by side with pbrt-v2): the mean error it reports, one real comparison on
// hftest (the rounds alternate and the medians are the runs', pbrt-v2's own image is the reference's, the
// start-ups are all measured or say why not), and the ways it is skipped or fails. Never judged for speed.
#include <gtest/gtest.h>

#include <hfembree/hfembree.h>

#include "bench/pbrt_compare.h"
#include "render/film.h"
#include "render/image_metrics.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

TEST(BenchPbrt, TheMeanErrorIsTheMeanAbsoluteDifferenceOverPixelsAndChannels) {
  render::Image a, b;
  a.width = b.width = 2, a.height = b.height = 1;
  a.pixels = {{0, 0, 0}, {1, 1, 1}};
  b.pixels = {{0.5f, 0, 0}, {1, 1, 4}};  // unclamped: the 3 counts whole
  EXPECT_DOUBLE_EQ(render::imageError(a, b).meanAbs, 3.5 / 6);
  EXPECT_DOUBLE_EQ(render::imageError(b, a).meanAbs, 3.5 / 6);
  EXPECT_DOUBLE_EQ(render::imageError(a, a).meanAbs, 0);
}

PbrtCompareConfig realConfig() {
  PbrtCompareConfig config;
  config.shared = test::sharedDir();
  config.viewer = HFE_VIEWER_OFFLINE;
  config.terrainTool = HFE_HF_TERRAIN;
  config.benchTool = HFE_HF_BENCH;
  config.pythonDir = "/nonexistent/python";  // the import is not measured, and says so
  config.scenes = {"hftest"};
  config.threads = {1};
  config.rounds = 2;
  config.startupRuns = 1;
  return config;
}

TEST(BenchPbrt, OneRealComparisonOnHftest) {
  HFE_REQUIRE_SHARED(pbrt, "pbrt-v2/bin/pbrt");
  HFE_REQUIRE_SHARED(reference, "scenes/cs348b/reference-renders/hftest.exr");
  PbrtCompareConfig config = realConfig();
  config.workDir = test::testTempDir("bench_pbrt", true);
  const PbrtCompareResult r = comparePbrt(config);
  ASSERT_TRUE(r.measured()) << r.notMeasured;
  ASSERT_EQ(r.scenes.size(), 1u);
  const SceneComparison& c = r.scenes[0];
  EXPECT_EQ(c.scene, "hftest");
  EXPECT_EQ(c.threads, 1);
  ASSERT_EQ(c.pbrtWalls.size(), 2u);
  ASSERT_EQ(c.runs.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(c.runs[k].accel, k % 2 ? "bvh" : "dda");
    EXPECT_EQ(c.runs[k].round, int(k / 2));
    EXPECT_GT(c.runs[k].wall, c.runs[k].phases.total);
  }
  // Two rounds: each median is the mean of the two.
  EXPECT_DOUBLE_EQ(c.pbrtWall, (c.pbrtWalls[0] + c.pbrtWalls[1]) / 2);
  EXPECT_DOUBLE_EQ(c.dda.wall, (c.runs[0].wall + c.runs[2].wall) / 2);
  EXPECT_DOUBLE_EQ(c.bvh.render, (c.runs[1].phases.render + c.runs[3].phases.render) / 2);
  EXPECT_DOUBLE_EQ(c.ddaSpeedup(), c.pbrtWall / c.dda.wall);
  EXPECT_EQ(c.targetSpeedup(), 2);
  // pbrt-v2 made the reference, deterministically; the tracer's 4 spp differ from it by sampling noise.
  EXPECT_LT(c.pbrtError, 1e-3);
  EXPECT_GT(c.ddaError, 0);
  EXPECT_LT(c.ddaError, 0.01);
  EXPECT_LT(c.bvhError, 0.01);
  // The images of the last round are kept in a given workDir, one in each run's folder.
  for (const char* who : {"pbrt", "dda", "bvh"})
    EXPECT_TRUE(fs::exists(config.workDir / "images" / (std::string("hftest-1t-") + who) / "hftest.exr")) << who;
  EXPECT_FALSE(fs::exists(config.workDir / "scenes" / "sea-l.pbrt")) << "made only for landsea-big";

  ASSERT_EQ(r.startups.size(), 5u);
  for (const StartupTime& s : r.startups) {
    if (s.name.find("import hfembree") != std::string::npos) {
      EXPECT_NE(s.notMeasured.find("/nonexistent/python"), std::string::npos) << s.notMeasured;
      EXPECT_FALSE(s.met());
    } else {
      EXPECT_TRUE(s.notMeasured.empty()) << s.name << ": " << s.notMeasured;
      EXPECT_GT(s.wall, 0) << s.name;
    }
  }
  EXPECT_EQ(r.startups[0].name, "viewer_offline --help");
  EXPECT_DOUBLE_EQ(r.startups[0].target, 0.05);

  std::ostringstream md;
  writePbrtCompareMarkdown(md, r);
  EXPECT_NE(md.str().find("**1 thread**"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| hftest | "), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| `hf_terrain --help` | "), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("not measured: no hfembree package in /nonexistent/python"), std::string::npos) << md.str();
  fs::remove_all(config.workDir);
}

TEST(BenchPbrt, AbsentSharedOrPbrtIsNotMeasuredNamingIt) {
  PbrtCompareConfig config = realConfig();
  config.shared = test::testTempDir("bench_pbrt_noshared", true);
  PbrtCompareResult r = comparePbrt(config);
  EXPECT_FALSE(r.measured());
  EXPECT_NE(r.notMeasured.find("scenes/cs348b"), std::string::npos) << r.notMeasured;
  std::ostringstream md;
  writePbrtCompareMarkdown(md, r);
  EXPECT_EQ(md.str().rfind("Not measured: ", 0), 0u) << md.str();
  fs::remove_all(config.shared);

  HFE_REQUIRE_SHARED(scene, "scenes/cs348b/hftest.pbrt");
  config = realConfig();
  config.pbrt = "/nonexistent/pbrt";
  r = comparePbrt(config);
  EXPECT_FALSE(r.measured());
  EXPECT_NE(r.notMeasured.find("pbrt-v2 is absent (no executable at /nonexistent/pbrt)"), std::string::npos)
      << r.notMeasured;
}

// A stand-in for pbrt-v2, a shell script, in a shared folder whose scene and reference are only looked for.
class BenchPbrtChild : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::testTempDir("bench_pbrt_child", true);
    fs::create_directories(dir_ / "shared/scenes/cs348b/reference-renders");
    std::ofstream(dir_ / "shared/scenes/cs348b/hftest.pbrt") << "# looked for only\n";
    std::ofstream(dir_ / "shared/scenes/cs348b/reference-renders/hftest.exr") << "looked for only\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The error comparePbrt throws with a pbrt that runs this script.
  std::string errorWith(const std::string& script) {
    const fs::path pbrt = dir_ / "pbrt";
    std::ofstream(pbrt) << "#!/bin/sh\n" << script << "\n";
    fs::permissions(pbrt, fs::perms::owner_all);
    PbrtCompareConfig config = realConfig();
    config.shared = dir_ / "shared";
    config.pbrt = pbrt;
    config.rounds = 1;
    try {
      comparePbrt(config);
    } catch (const hfe::Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error with: " << script;
    return "";
  }
  fs::path dir_;
};

TEST_F(BenchPbrtChild, AFailedRenderThrowsWithItsStatusAndOutputAndTheScratchFolderGoes) {
  const std::string e = errorWith("echo 'Error: broken scene' >&2; exit 3");
  EXPECT_NE(e.find("exit status 3"), std::string::npos) << e;
  EXPECT_NE(e.find("broken scene"), std::string::npos) << e;
  EXPECT_NE(e.find("--ncores 1 --quiet"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / ("hf_bench-pbrt-" + std::to_string(::getpid()))));
}

TEST_F(BenchPbrtChild, ARenderThatWritesNoImageThrows) {
  const std::string e = errorWith("exit 0");
  EXPECT_NE(e.find("wrote 0 files into"), std::string::npos) << e;
}

}  // namespace
}  // namespace hfe::bench
