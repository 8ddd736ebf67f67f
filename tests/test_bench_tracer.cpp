// hf_bench's tracer target (issue 18's target 5, issue 8's 4): viewer_offline's time line parsed strictly, one real round
// on landsea-big (its figures consistent with each other, never judged for speed), and the ways it is not
// measured or fails: no scene, no viewer, a child that exits non-zero, prints no time line or hangs.
#include <gtest/gtest.h>

#include <hfembree/hfembree.h>

#include "bench/tracer_target.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

const std::string kRealLine =
    "time     0.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s";

TEST(BenchTracer, TheTimeLineParsesToItsFigures) {
  const TracerPhases p = parseTracerTimeLine(kRealLine);
  EXPECT_DOUBLE_EQ(p.total, 0.810);
  EXPECT_DOUBLE_EQ(p.parse, 0.147);
  EXPECT_DOUBLE_EQ(p.heightfieldFiles, 0.000);
  EXPECT_DOUBLE_EQ(p.build, 0.166);
  EXPECT_DOUBLE_EQ(p.render, 0.440);
  EXPECT_DOUBLE_EQ(p.write, 0.057);
  const TracerPhases longer = parseTracerTimeLine(
      "time     12.500 s: parse 2.000 s (heightfield files 1.250 s), build 3.000 s, render 7.000 s, write 0.500 s");
  EXPECT_DOUBLE_EQ(longer.total, 12.5);
  EXPECT_DOUBLE_EQ(longer.heightfieldFiles, 1.25);
}

TEST(BenchTracer, MalformedTimeLinesThrowNamingTheLine) {
  const std::vector<std::string> bad{
      "",
      "time",
      "time 0.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s",
      "time     0.810 s: parse 0.147 s, build 0.166 s, render 0.440 s, write 0.057 s",
      "time     0.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s",
      kRealLine + " ",
      kRealLine + ", compare 0.100 s",
      "time     0.81 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s",
      "time     -0.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s",
      "time     x.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s",
      // The phases must add up to the total (within the 1 ms rounding of each).
      "time     0.900 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s",
  };
  for (const std::string& line : bad) {
    try {
      parseTracerTimeLine(line);
      ADD_FAILURE() << "parsed: '" << line << "'";
    } catch (const hfe::Error& e) {
      EXPECT_NE(std::string(e.what()).find("'" + line + "'"), std::string::npos) << e.what();
    }
  }
}

// landsea-big with the build's viewer_offline, one round: the figures hang together and the images exist.
TEST(BenchTracer, OneRealRoundOnLandseaBig) {
  HFE_REQUIRE_SHARED(scene, "scenes/cs348b/landsea-big.pbrt");
  TracerTargetConfig config;
  config.viewer = HFE_VIEWER_OFFLINE;
  config.shared = test::sharedDir();
  config.workDir = test::testTempDir("bench_tracer", true);
  config.rounds = 1;
  const TracerTargetResult r = measureTracerTarget(config);
  ASSERT_TRUE(r.measured()) << r.notMeasured;
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].accel, "dda");
  EXPECT_EQ(r.runs[1].accel, "bvh");
  for (const TracerRun& run : r.runs) {
    EXPECT_GT(run.phases.total, 0) << run.accel;
    EXPECT_GT(run.wall, run.phases.total) << run.accel;
    EXPECT_GT(run.phases.render, 0) << run.accel;
    const fs::path png = config.workDir / ("landsea-big-" + run.accel + ".png");
    EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 0) << png;
  }
  // One round: each median is that round's figure.
  EXPECT_DOUBLE_EQ(r.dda.render, r.runs[0].phases.render);
  EXPECT_DOUBLE_EQ(r.bvh.wall, r.runs[1].wall);
  EXPECT_DOUBLE_EQ(r.dda.startup, r.runs[0].wall - r.runs[0].phases.total);
  EXPECT_DOUBLE_EQ(r.renderRatio, r.runs[1].phases.render / r.runs[0].phases.render);
  EXPECT_GT(r.helpWall, 0);
  EXPECT_NE(r.command.find("--accel <accel> --threads 2 --quiet"), std::string::npos) << r.command;

  std::ostringstream table, md;
  writeTracerTargetTable(table, r);
  EXPECT_NE(table.str().find("Tracer target (landsea-big, 2 threads, 1 run each)"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("render bvh/dda "), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("dda wall "), std::string::npos) << table.str();
  writeTracerTargetMarkdown(md, r);
  EXPECT_EQ(md.str().rfind("### Tracer target", 0), 0u) << md.str();
  EXPECT_NE(md.str().find(r.command), std::string::npos) << md.str();
  const nlohmann::ordered_json j = tracerTargetJson(r);
  EXPECT_EQ(j.at("runs").size(), 2u);
  EXPECT_DOUBLE_EQ(j.at("render_ratio_bvh_to_dda").get<double>(), r.renderRatio);
  EXPECT_FALSE(j.contains("not_measured"));
  fs::remove_all(config.workDir);
}

TEST(BenchTracer, AMissingViewerIsNotMeasured) {
  TracerTargetConfig config;
  config.viewer = "/nonexistent/viewer_offline";
  config.shared = test::sharedDir();
  const TracerTargetResult r = measureTracerTarget(config);
  EXPECT_FALSE(r.measured());
  EXPECT_FALSE(r.ratioMet());
  EXPECT_FALSE(r.wallMet());
  EXPECT_TRUE(r.runs.empty());
  std::ostringstream table;
  writeTracerTargetTable(table, r);
  EXPECT_NE(table.str().find("not measured: "), std::string::npos) << table.str();
  EXPECT_TRUE(tracerTargetJson(r).contains("not_measured"));
  // Whichever is absent here, the scene or the viewer, it is named.
  if (fs::exists(test::sharedDir() / "scenes/cs348b/landsea-big.pbrt"))
    EXPECT_NE(r.notMeasured.find("/nonexistent/viewer_offline"), std::string::npos) << r.notMeasured;
}

TEST(BenchTracer, AMissingSceneIsNotMeasured) {
  TracerTargetConfig config;
  config.viewer = HFE_VIEWER_OFFLINE;
  config.shared = test::testTempDir("bench_tracer_noshared", true);
  const TracerTargetResult r = measureTracerTarget(config);
  EXPECT_FALSE(r.measured());
  EXPECT_NE(r.notMeasured.find("landsea-big"), std::string::npos) << r.notMeasured;
  fs::remove_all(config.shared);
}

// Stand-ins for viewer_offline, shell scripts: a scene file that is only looked for, and a sea-l.pbrt
// already there so that none is generated.
class BenchTracerChild : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::testTempDir("bench_tracer_child", true);
    fs::create_directories(dir_ / "shared/scenes/cs348b");
    std::ofstream(dir_ / "shared/scenes/cs348b/landsea-big.pbrt") << "# looked for only\n";
    fs::create_directories(dir_ / "work");
    std::ofstream(dir_ / "work/sea-l.pbrt") << "# not read\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The error measureTracerTarget throws with a viewer that runs this shell script.
  std::string errorWith(const std::string& script, double timeoutSeconds = 120) {
    const fs::path viewer = dir_ / "viewer";
    std::ofstream(viewer) << "#!/bin/sh\n" << script << "\n";
    fs::permissions(viewer, fs::perms::owner_all);
    TracerTargetConfig config;
    config.viewer = viewer;
    config.shared = dir_ / "shared";
    config.workDir = dir_ / "work";
    config.rounds = 1;
    config.timeoutSeconds = timeoutSeconds;
    try {
      measureTracerTarget(config);
    } catch (const hfe::Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error with: " << script;
    return "";
  }
  fs::path dir_;
};

TEST_F(BenchTracerChild, ANonZeroExitThrowsWithItsStatusAndOutput) {
  const std::string e = errorWith("echo 'viewer_offline: broken scene' >&2; exit 3");
  EXPECT_NE(e.find("exit status 3"), std::string::npos) << e;
  EXPECT_NE(e.find("broken scene"), std::string::npos) << e;
}

TEST_F(BenchTracerChild, NoTimeLineThrows) {
  const std::string e = errorWith("echo 'scene    somewhere'");
  EXPECT_NE(e.find("printed no time line"), std::string::npos) << e;
  EXPECT_NE(e.find("scene    somewhere"), std::string::npos) << e;
}

TEST_F(BenchTracerChild, AMalformedTimeLineThrowsNamingIt) {
  const std::string e = errorWith("echo 'time     soon'");
  EXPECT_NE(e.find("'time     soon'"), std::string::npos) << e;
}

TEST_F(BenchTracerChild, AKilledChildThrows) {
  const std::string e = errorWith("kill -9 $$");
  EXPECT_NE(e.find("killed by signal 9"), std::string::npos) << e;
}

TEST_F(BenchTracerChild, AHangingChildIsKilledAtTheTimeout) {
  const std::string e = errorWith("exec sleep 60", 0.5);
  EXPECT_NE(e.find("still running after"), std::string::npos) << e;
}

TEST_F(BenchTracerChild, AChildThatClosesItsOutputAndRunsOnIsKilledAtTheTimeout) {
  const std::string e = errorWith("exec >&- 2>&-; exec sleep 60", 0.5);
  EXPECT_NE(e.find("still running after"), std::string::npos) << e;
}

}  // namespace
}  // namespace hfe::bench
