// hf_bench --targets, issue 18's target 5 (issue 8's target 4): the tracer itself. viewer_offline is run as a child process on
// landsea-big with dda and bvh, so that start-up (shared libraries), parsing 1M heights from text, the
// build and the image write all count, as they do for a user.
#pragma once
#include <nlohmann/json.hpp>

#include "util/child_process.h"

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

// viewer_offline's own phases, in seconds, as its "time" line prints them.
struct TracerPhases {
  double total = 0, parse = 0, heightfieldFiles = 0, build = 0, render = 0, write = 0;
};

// Removes a scratch folder it was given when it goes (empty: nothing), on the way out of a failed run too.
struct RemovedAfterwards {
  std::filesystem::path dir;
  ~RemovedAfterwards() {
    std::error_code ignored;
    if (!dir.empty()) std::filesystem::remove_all(dir, ignored);
  }
};

// A regular file this process may execute.
bool isExecutable(const std::filesystem::path& p);

// The median (of an even count, the mean of the middle two; of none, 0).
double median(std::vector<double> v);

// util::runChild as a measurement needs it: stdin from /dev/null, stdout and stderr captured, the wall
// clock from just before the spawn to the exit, started in workDir (empty: this process's). A child that
// fails, or is still running after timeoutSeconds and killed, throws hfe::Error with its exit status and
// the tail of its output.
util::ChildResult runMeasuredChild(const std::vector<std::string>& args, double timeoutSeconds,
                                   const std::filesystem::path& workDir = {});

// One "time" line of viewer_offline's stdout, exactly as it prints it:
//   time     0.810 s: parse 0.147 s (heightfield files 0.000 s), build 0.166 s, render 0.440 s, write 0.057 s
// Throws hfe::Error naming the line when it is not one.
TracerPhases parseTracerTimeLine(const std::string& line);

struct TracerRun {
  std::string accel;  // dda, bvh
  int round = 0;
  double wall = 0;  // spawn to exit, timed by hf_bench
  TracerPhases phases;
  double startup() const { return wall - phases.total; }
};

// Per accel: medians over its runs, in seconds (startup: of the per-run wall - total).
struct TracerFigures {
  double wall = 0, startup = 0, parse = 0, build = 0, render = 0, write = 0, total = 0;
};

// The phases of the one time line a viewer_offline run (args) printed; none, or more than one, throws.
TracerPhases tracerPhasesOf(const util::ChildResult& child, const std::vector<std::string>& args);

// Medians of the runs with that accel.
TracerFigures tracerFiguresOf(const std::vector<TracerRun>& runs, const std::string& accel);

struct TracerTargetConfig {
  std::filesystem::path viewer;  // the viewer_offline executable
  std::filesystem::path shared;  // for scenes/cs348b/landsea-big.pbrt
  // Where the sea-l include and the images go. Empty: a temporary folder, removed afterwards; given: kept.
  std::filesystem::path workDir;
  int rounds = 5;  // each one dda run and one bvh run, and one run of viewer_offline --help
  int threads = 2;
  double timeoutSeconds = 120;  // per child: past it the child is killed and the measurement throws
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

struct TracerTargetResult {
  static constexpr double kTargetRatio = 1.5, kTargetWall = 0.75;

  std::string notMeasured;  // why, when the scene or viewer_offline is absent or a run failed
  std::string command;      // the command run, with <accel> for dda and bvh
  int rounds = 0, threads = 0;
  std::vector<TracerRun> runs;  // in the order run: dda, bvh, dda, bvh, ...
  TracerFigures dda, bvh;
  double helpWall = 0;     // median wall of viewer_offline --help: start-up alone
  double renderRatio = 0;  // bvh render / dda render: median of the per-round ratios

  bool measured() const { return notMeasured.empty(); }
  bool ratioMet() const { return measured() && renderRatio >= kTargetRatio; }
  bool wallMet() const { return measured() && dda.wall <= kTargetWall; }
};

// Runs config.rounds rounds of dda then bvh, and as many viewer_offline --help. A missing scene or
// executable gives a result with notMeasured set; a child that fails (exits non-zero, is killed, times out
// or prints no time line) throws hfe::Error with its exit status and the tail of its output.
TracerTargetResult measureTracerTarget(const TracerTargetConfig& config);

// The result of a measurement that did not happen (why: absent inputs, or the error a run threw), with
// the command it would have run.
TracerTargetResult tracerTargetNotMeasured(const TracerTargetConfig& config, const std::string& why);

// The viewer_offline hf_bench runs when --viewer is not given: compiledDefault (the build's) where it
// exists, else viewer_offline beside the running executable.
std::filesystem::path defaultViewerPath(const std::filesystem::path& compiledDefault);

// For people: a small fixed-width section.
void writeTracerTargetTable(std::ostream& out, const TracerTargetResult& result);
// The report's "### Tracer target" subsection.
void writeTracerTargetMarkdown(std::ostream& md, const TracerTargetResult& result);
// For programs.
nlohmann::ordered_json tracerTargetJson(const TracerTargetResult& result);

}  // namespace hfe::bench
