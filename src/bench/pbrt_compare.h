// hf_bench --pbrt, issue 19's side by side: pbrt-v2 (shared/pbrt-v2/bin/pbrt) against viewer_offline with
// dda and with bvh on the course scenes, as a user runs them: each a child process timed from spawn to exit,
// the scenes' own settings. Rounds alternate pbrt, dda, bvh scene by scene and thread count by thread count,
// so that other load on the machine falls on all three alike; the figures are medians. Each image's mean
// error against the pbrt-v2 reference render, and whether dda and bvh made the same pixels. Then the tools'
// start-up (--help, import hfembree) against the targets.
#pragma once
#include "bench/tracer_target.h"

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

// The course scenes, in shared/scenes/cs348b, each with a pbrt-v2 render in reference-renders/.
const std::vector<std::string>& courseScenes();

struct PbrtCompareConfig {
  std::filesystem::path shared;                  // scenes/cs348b and, unless pbrt is given, pbrt-v2/bin/pbrt
  std::filesystem::path pbrt;                    // empty: shared/pbrt-v2/bin/pbrt
  std::filesystem::path viewer;                  // viewer_offline
  std::filesystem::path terrainTool, benchTool;  // hf_terrain, hf_bench: their --help is timed
  std::filesystem::path python = "python3";      // the interpreter for import hfembree
  std::filesystem::path pythonDir;               // its PYTHONPATH (the build's python/ folder)
  std::vector<std::string> scenes = courseScenes();
  std::vector<int> threads{1, 2};
  int rounds = 5;
  int startupRuns = 11;  // runs of each start-up command, alternating
  // The scratch folder (a copy of the scenes with the sea-l stand-in, and the images). Empty: a temporary
  // one, removed afterwards, on failure too; given: kept.
  std::filesystem::path workDir;
  double timeoutSeconds = 600;  // per child
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

struct SceneComparison {
  std::string scene;
  int threads = 0;
  std::vector<double> pbrtWalls;  // by round
  std::vector<TracerRun> runs;    // dda, bvh, dda, bvh, ... by round
  double pbrtWall = 0;            // medians
  TracerFigures dda, bvh;
  // Mean absolute error against the reference render, of each one's last image.
  double pbrtError = 0, ddaError = 0, bvhError = 0;
  size_t ddaBvhDiffering = 0;  // pixels where the dda and the bvh image differ at all

  double ddaSpeedup() const { return pbrtWall / dda.wall; }
  double bvhSpeedup() const { return pbrtWall / bvh.wall; }
  // Issue 19: every course scene 2x faster than pbrt-v2, landsea-big 10x (wall clock).
  double targetSpeedup() const { return scene == "landsea-big" ? 10 : 2; }
  bool speedupMet() const { return ddaSpeedup() >= targetSpeedup(); }
};

struct StartupTime {
  std::string name;         // the command as the table shows it
  double target = 0;        // seconds; 0: none (a baseline)
  double wall = 0;          // median
  std::string notMeasured;  // why not (the tool or the module is absent)
  bool met() const { return notMeasured.empty() && target > 0 && wall <= target; }
};

struct PbrtCompareResult {
  // Issue 19: "images unchanged", landsea-0's tracer image within this mean error of the reference.
  static constexpr double kLandsea0MaxError = 0.0028;

  std::string notMeasured;  // why the comparison did not run (shared, a scene or pbrt-v2 absent)
  int rounds = 0, startupRuns = 0;
  std::string pbrtCommand, viewerCommand;  // as run, with <scene>, <N> and <accel>
  std::vector<SceneComparison> scenes;     // by thread count, then scene
  std::vector<StartupTime> startups;

  bool measured() const { return notMeasured.empty(); }
};

// Runs the comparison. Absent inputs give a result with notMeasured set; a render that fails (exits
// non-zero, is killed, times out, prints no time line or writes no image) throws hfe::Error with its
// command, status and output.
PbrtCompareResult comparePbrt(const PbrtCompareConfig& config);

// The markdown: a table a thread count, the start-up table, and the targets' verdicts.
void writePbrtCompareMarkdown(std::ostream& md, const PbrtCompareResult& result);

}  // namespace hfe::bench
