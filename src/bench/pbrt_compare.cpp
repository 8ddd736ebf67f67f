#include "bench/pbrt_compare.h"

#include <hfembree/hfembree.h>

#include "bench/render_error.h"
#include "render/film.h"
#include "render/image_metrics.h"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <optional>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

// PYTHONPATH set while it lives, the earlier value back afterwards: util::runChild passes this process's
// environment on, and a wrapper such as env(1) would add its own exec to the time measured.
class PythonPathSet {
 public:
  explicit PythonPathSet(const fs::path& dir) {
    if (const char* v = std::getenv("PYTHONPATH")) old_ = v;
    ::setenv("PYTHONPATH", dir.c_str(), 1);
  }
  ~PythonPathSet() {
    if (old_)
      ::setenv("PYTHONPATH", old_->c_str(), 1);
    else
      ::unsetenv("PYTHONPATH");
  }
  PythonPathSet(const PythonPathSet&) = delete;
  PythonPathSet& operator=(const PythonPathSet&) = delete;

 private:
  std::optional<std::string> old_;
};

fs::path pbrtOf(const PbrtCompareConfig& c) { return c.pbrt.empty() ? c.shared / "pbrt-v2" / "bin" / "pbrt" : c.pbrt; }
fs::path courseDir(const PbrtCompareConfig& c) { return c.shared / "scenes" / "cs348b"; }
fs::path referenceOf(const PbrtCompareConfig& c, const std::string& scene) {
  return courseDir(c) / "reference-renders" / (scene + ".exr");
}

// A fresh folder for one run's image: whatever the renderer writes there is that run's.
fs::path freshDir(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The one file a run wrote into its folder (pbrt-v2 names it after the scene's Film, as viewer_offline does).
fs::path imageIn(const fs::path& dir, const std::string& who) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  if (files.size() != 1)
    throw Error(who + " wrote " + std::to_string(files.size()) + " files into " + dir.string() + ", not one image");
  return files.front();
}

std::vector<std::string> pbrtArgs(const fs::path& pbrt, const std::string& scene, const std::string& threads) {
  return {pbrt.string(), "--ncores", threads, "--quiet", scene};
}

std::vector<std::string> viewerArgs(const fs::path& viewer, const std::string& scene, const std::string& out,
                                    const std::string& accel, const std::string& threads) {
  return {viewer.string(), scene, "-o", out, "--accel", accel, "--threads", threads, "--quiet"};
}

// The scenes folder copied (its files, not the reference renders or heightfields2_input), with the sea-l
// stand-in beside landsea-big: pbrt-v2 looks for includes only beside the scene. Both renderers read
// this copy, so they parse the same files from the same disk.
fs::path copyScenes(const PbrtCompareConfig& config, const fs::path& workDir) {
  const fs::path dir = workDir / "scenes";
  fs::create_directories(dir);
  for (const fs::directory_entry& e : fs::directory_iterator(courseDir(config)))
    if (e.is_regular_file()) fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  if (std::find(config.scenes.begin(), config.scenes.end(), "landsea-big") != config.scenes.end())
    ensureSeaStandIn(dir);
  return dir;
}

double errorAgainst(const fs::path& image, const render::Image& reference) {
  return render::imageError(render::readImage(image.string()), reference).meanAbs;
}

std::vector<StartupTime> measureStartups(const PbrtCompareConfig& config) {
  const std::string python = config.python.string();
  struct Command {
    StartupTime time;
    std::vector<std::string> args;
    std::vector<double> walls;
  };
  std::vector<Command> commands;
  const auto tool = [&](const fs::path& exe, const char* name) {
    Command c{{std::string(name) + " --help", 0.05, 0, ""}, {exe.string(), "--help"}, {}};
    if (!isExecutable(exe)) c.time.notMeasured = "no executable at " + exe.string();
    commands.push_back(c);
  };
  tool(config.viewer, "viewer_offline");
  tool(config.terrainTool, "hf_terrain");
  tool(config.benchTool, "hf_bench");
  Command import{{python + " -c \"import hfembree\"", 0.15, 0, ""}, {python, "-c", "import hfembree"}, {}};
  if (!fs::exists(config.pythonDir / "hfembree" / "__init__.py"))
    import.time.notMeasured = "no hfembree package in " + config.pythonDir.string();
  commands.push_back(import);
  // The interpreter's own start, which the import's figure includes.
  commands.push_back({{python + " -c pass", 0, 0, ""}, {python, "-c", "pass"}, {}});

  const PythonPathSet pythonPath(config.pythonDir);
  for (int run = 0; run < config.startupRuns; ++run)
    for (Command& c : commands)
      if (c.time.notMeasured.empty()) c.walls.push_back(runMeasuredChild(c.args, config.timeoutSeconds).wall);
  std::vector<StartupTime> out;
  for (Command& c : commands) {
    c.time.wall = median(c.walls);
    out.push_back(c.time);
  }
  return out;
}

PbrtCompareResult notMeasured(const PbrtCompareConfig& config, const std::string& why) {
  PbrtCompareResult r;
  r.rounds = config.rounds, r.startupRuns = config.startupRuns;
  r.pbrtCommand = util::commandLine(pbrtArgs(pbrtOf(config), "<scene>.pbrt", "<N>"));
  r.viewerCommand = util::commandLine(viewerArgs(config.viewer, "<scene>.pbrt", "<folder>/", "<accel>", "<N>"));
  r.notMeasured = why;
  return r;
}

}  // namespace

const std::vector<std::string>& courseScenes() {
  static const std::vector<std::string> scenes{"hftest",    "texture",   "landsea-0",
                                               "landsea-1", "landsea-2", "landsea-big"};
  return scenes;
}

PbrtCompareResult comparePbrt(const PbrtCompareConfig& config) {
  if (config.rounds < 1 || config.startupRuns < 1 || config.threads.empty() || config.scenes.empty())
    throw Error("the pbrt-v2 comparison needs at least 1 round, 1 start-up run, 1 thread count and 1 scene");
  if (!fs::is_directory(courseDir(config)))
    return notMeasured(config, "the course scenes are absent (no folder " + courseDir(config).string() + ")");
  for (const std::string& s : config.scenes) {
    if (!fs::exists(courseDir(config) / (s + ".pbrt")))
      return notMeasured(config, "scene " + s + " is absent from " + courseDir(config).string());
    if (!fs::exists(referenceOf(config, s)))
      return notMeasured(config, "the reference render " + referenceOf(config, s).string() + " is absent");
  }
  if (!isExecutable(pbrtOf(config)))
    return notMeasured(config, "pbrt-v2 is absent (no executable at " + pbrtOf(config).string() + ")");
  if (!isExecutable(config.viewer))
    return notMeasured(config, "viewer_offline is absent (no executable at " + config.viewer.string() + ")");

  PbrtCompareResult result = notMeasured(config, "");
  const fs::path workDir = config.workDir.empty()
                               ? fs::temp_directory_path() / ("hf_bench-pbrt-" + std::to_string(::getpid()))
                               : config.workDir;
  const RemovedAfterwards removed{config.workDir.empty() ? workDir : fs::path()};
  const fs::path scenes = copyScenes(config, workDir), images = workDir / "images";

  for (int threads : config.threads)
    for (const std::string& s : config.scenes) {
      SceneComparison c;
      c.scene = s, c.threads = threads;
      result.scenes.push_back(c);
    }
  const auto folderOf = [&](const SceneComparison& c, const std::string& who) {
    return images / fmt::format("{}-{}t-{}", c.scene, c.threads, who);
  };
  for (int round = 0; round < config.rounds; ++round)
    for (SceneComparison& c : result.scenes) {
      config.log(fmt::format("  round {} of {}: {}, {} thread{}", round + 1, config.rounds, c.scene, c.threads,
                             c.threads == 1 ? "" : "s"));
      const std::string scene = (scenes / (c.scene + ".pbrt")).string(), threads = std::to_string(c.threads);
      // pbrt-v2 writes its image into the folder it starts in.
      const fs::path pbrtDir = freshDir(folderOf(c, "pbrt"));
      const std::vector<std::string> pa = pbrtArgs(pbrtOf(config), scene, threads);
      c.pbrtWalls.push_back(runMeasuredChild(pa, config.timeoutSeconds, pbrtDir).wall);
      imageIn(pbrtDir, util::commandLine(pa));
      for (const std::string accel : {"dda", "bvh"}) {
        const fs::path dir = freshDir(folderOf(c, accel));
        const std::vector<std::string> va = viewerArgs(config.viewer, scene, dir.string() + "/", accel, threads);
        const util::ChildResult child = runMeasuredChild(va, config.timeoutSeconds);
        c.runs.push_back({accel, round, child.wall, tracerPhasesOf(child, va)});
        imageIn(dir, util::commandLine(va));
      }
    }

  config.log("  image errors against the pbrt-v2 references");
  for (SceneComparison& c : result.scenes) {
    c.pbrtWall = median(c.pbrtWalls);
    c.dda = tracerFiguresOf(c.runs, "dda");
    c.bvh = tracerFiguresOf(c.runs, "bvh");
    const render::Image reference = render::readImage(referenceOf(config, c.scene).string());
    const fs::path pbrtImage = imageIn(folderOf(c, "pbrt"), "pbrt-v2");
    const fs::path ddaImage = imageIn(folderOf(c, "dda"), "viewer_offline");
    const fs::path bvhImage = imageIn(folderOf(c, "bvh"), "viewer_offline");
    c.pbrtError = errorAgainst(pbrtImage, reference);
    c.ddaError = errorAgainst(ddaImage, reference);
    c.bvhError = errorAgainst(bvhImage, reference);
    c.ddaBvhDiffering =
        render::countDifferingPixels(render::readImage(ddaImage.string()), render::readImage(bvhImage.string()));
  }

  config.log("  start-up, " + std::to_string(config.startupRuns) + " runs each");
  result.startups = measureStartups(config);
  return result;
}

namespace {

std::string seconds(double s) { return s >= 10 ? fmt::format("{:.1f}", s) : fmt::format("{:.3f}", s); }
std::string mdVerdict(bool met) { return met ? "met" : "**missed**"; }

}  // namespace

void writePbrtCompareMarkdown(std::ostream& md, const PbrtCompareResult& r) {
  if (!r.measured()) {
    md << "Not measured: " << r.notMeasured << "\n";
    return;
  }
  md << "Wall clock from spawn to exit, medians of " << r.rounds << (r.rounds == 1 ? " round" : " rounds")
     << "; a round runs pbrt-v2, dda, bvh on each scene in turn, at each thread count. pbrt-v2: `" << r.pbrtCommand
     << "` (in a scratch folder, beside the sea-l stand-in); viewer_offline: `" << r.viewerCommand
     << "`. Speed-up: pbrt-v2's wall over the tracer's; the target (2×, landsea-big 10×) is judged on dda, the "
        "default. Phases: viewer_offline's own (parse / build / render / write), medians. Error: mean absolute "
        "difference over pixels and channels against `reference-renders/`, of the last round's images; "
        "landsea-big's reference was rendered with the original sea-l, not the stand-in, so its figures carry "
        "the difference of the two seas (pbrt-v2's own column shows how much).\n";
  int threads = -1;
  for (const SceneComparison& c : r.scenes) {
    if (c.threads != threads) {
      threads = c.threads;
      md << "\n**" << threads << (threads == 1 ? " thread" : " threads") << "**\n\n"
         << "| scene | pbrt-v2 wall | dda wall | bvh wall | speed-up dda, bvh | target | dda phases (parse / build / "
            "render / write) | mean error pbrt-v2, dda, bvh | dda = bvh |\n"
         << "|---|---|---|---|---|---|---|---|---|\n";
    }
    const TracerFigures& d = c.dda;
    md << "| " << c.scene << " | " << seconds(c.pbrtWall) << " | " << seconds(d.wall) << " | " << seconds(c.bvh.wall)
       << " | " << fmt::format("{:.2f}×, {:.2f}×", c.ddaSpeedup(), c.bvhSpeedup()) << " | "
       << fmt::format("{:g}× ", c.targetSpeedup()) << mdVerdict(c.speedupMet()) << " | "
       << fmt::format("{:.3f} / {:.3f} / {:.3f} / {:.3f}", d.parse, d.build, d.render, d.write) << " | "
       << fmt::format("{:.5f}, {:.5f}, {:.5f}", c.pbrtError, c.ddaError, c.bvhError) << " | "
       << (c.ddaBvhDiffering == 0 ? std::string("yes") : fmt::format("no, {} px differ", c.ddaBvhDiffering)) << " |\n";
  }

  md << "\n**Start-up**, median of " << r.startupRuns << " runs each, alternating\n\n"
     << "| command | wall | target |\n|---|---|---|\n";
  for (const StartupTime& s : r.startups) {
    md << "| `" << s.name << "` | ";
    if (!s.notMeasured.empty())
      md << "not measured: " << s.notMeasured << " | ";
    else
      md << seconds(s.wall) << " | ";
    md << (s.target > 0 ? "≤ " + seconds(s.target) + " s " + mdVerdict(s.met())
                        : std::string("(the interpreter alone)"))
       << " |\n";
  }

  size_t speedMet = 0, same = 0;
  for (const SceneComparison& c : r.scenes) speedMet += c.speedupMet(), same += c.ddaBvhDiffering == 0;
  md << "\nTargets: speed-up met on " << speedMet << " of " << r.scenes.size() << " scene runs; dda = bvh on " << same
     << " of " << r.scenes.size();
  for (const SceneComparison& c : r.scenes)
    if (c.scene == "landsea-0")
      md << "; landsea-0 dda mean error " << fmt::format("{:.5f}", c.ddaError) << " at " << c.threads
         << (c.threads == 1 ? " thread" : " threads") << " (target ≤ "
         << fmt::format("{:.4f}", PbrtCompareResult::kLandsea0MaxError)
         << "): " << mdVerdict(c.ddaError <= PbrtCompareResult::kLandsea0MaxError);
  md << ".\n";
}

}  // namespace hfe::bench
