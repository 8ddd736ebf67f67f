#include "bench/tracer_target.h"

#include <hfembree/hfembree.h>

#include "bench/render_error.h"
#include "util/child_process.h"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

// The last few lines of a child's output, enough to see its error.
std::string tail(const std::string& text, const char* name) {
  constexpr size_t kChars = 1500;
  if (text.empty()) return std::string("\n  (") + name + " empty)";
  const std::string t = text.size() > kChars ? "..." + text.substr(text.size() - kChars) : text;
  return std::string("\n  ") + name + ":\n" + t;
}

std::string outputTails(const util::ChildResult& c) { return tail(c.err, "stderr") + tail(c.out, "stdout"); }

const char* verdict(bool met) { return met ? "met" : "MISSED"; }

}  // namespace

bool isExecutable(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

util::ChildResult runMeasuredChild(const std::vector<std::string>& args, double timeoutSeconds,
                                   const fs::path& workDir) {
  util::ChildOptions options;
  options.timeoutSeconds = timeoutSeconds;
  options.workDir = workDir;
  util::ChildResult child = util::runChild(args, options);
  if (child.timedOut)
    throw Error(util::commandLine(args) + ": still running after " + fmt::format("{:g}", timeoutSeconds) +
                " s, killed" + outputTails(child));
  if (!child.succeeded()) throw Error(util::commandLine(args) + " failed: " + child.describe() + outputTails(child));
  return child;
}

TracerPhases tracerPhasesOf(const util::ChildResult& child, const std::vector<std::string>& args) {
  std::vector<std::string> lines;
  std::istringstream in(child.out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("time", 0) == 0) lines.push_back(line);
  if (lines.empty()) throw Error(util::commandLine(args) + " printed no time line" + outputTails(child));
  if (lines.size() > 1)
    throw Error(util::commandLine(args) + " printed " + std::to_string(lines.size()) + " time lines");
  return parseTracerTimeLine(lines.front());
}

TracerFigures tracerFiguresOf(const std::vector<TracerRun>& runs, const std::string& accel) {
  std::vector<double> wall, startup, parse, build, render, write, total;
  for (const TracerRun& r : runs) {
    if (r.accel != accel) continue;
    wall.push_back(r.wall), startup.push_back(r.startup()), parse.push_back(r.phases.parse);
    build.push_back(r.phases.build), render.push_back(r.phases.render), write.push_back(r.phases.write);
    total.push_back(r.phases.total);
  }
  TracerFigures f;
  f.wall = median(wall), f.startup = median(startup), f.parse = median(parse), f.build = median(build);
  f.render = median(render), f.write = median(write), f.total = median(total);
  return f;
}

TracerPhases parseTracerTimeLine(const std::string& line) {
  // viewer_offline's printf: "time     %.3f s: parse %.3f s (heightfield files %.3f s), build %.3f s, ..."
  static const std::regex kLine(R"(time {5}(\d+\.\d{3}) s: parse (\d+\.\d{3}) s \(heightfield files (\d+\.\d{3}) s\), )"
                                R"(build (\d+\.\d{3}) s, render (\d+\.\d{3}) s, write (\d+\.\d{3}) s)");
  std::smatch m;
  if (!std::regex_match(line, m, kLine)) throw Error("not viewer_offline's time line: '" + line + "'");
  TracerPhases p;
  double* fields[] = {&p.total, &p.parse, &p.heightfieldFiles, &p.build, &p.render, &p.write};
  for (size_t k = 0; k < 6; ++k) *fields[k] = std::stod(m[k + 1].str());
  // The total is the four phases' sum; each figure is rounded to 1 ms, so they may differ by 2.5 ms.
  if (std::abs(p.parse + p.build + p.render + p.write - p.total) > 0.003)
    throw Error("viewer_offline's time line: its phases do not add up to its total: '" + line + "'");
  return p;
}

namespace {

fs::path workDirOf(const TracerTargetConfig& config) {
  return config.workDir.empty() ? fs::temp_directory_path() / ("hf_bench-tracer-" + std::to_string(::getpid()))
                                : config.workDir;
}

fs::path sceneOf(const TracerTargetConfig& config) { return config.shared / "scenes" / "cs348b" / "landsea-big.pbrt"; }

std::vector<std::string> tracerArgs(const TracerTargetConfig& config, const std::string& accel) {
  const fs::path workDir = workDirOf(config);
  return {config.viewer.string(),
          sceneOf(config).string(),
          "-I",
          workDir.string(),
          "-o",
          (workDir / ("landsea-big-" + accel + ".png")).string(),
          "--accel",
          accel,
          "--threads",
          std::to_string(config.threads),
          "--quiet"};
}

}  // namespace

TracerTargetResult tracerTargetNotMeasured(const TracerTargetConfig& config, const std::string& why) {
  TracerTargetResult result;
  result.rounds = config.rounds, result.threads = config.threads;
  result.command = util::commandLine(tracerArgs(config, "<accel>"));
  result.notMeasured = why;
  return result;
}

TracerTargetResult measureTracerTarget(const TracerTargetConfig& config) {
  const fs::path scene = sceneOf(config), workDir = workDirOf(config);
  if (!fs::exists(scene))
    return tracerTargetNotMeasured(config, "landsea-big is not in shared (" + scene.string() + " is absent)");
  if (!isExecutable(config.viewer))
    return tracerTargetNotMeasured(config,
                                   "viewer_offline not found (no executable at '" + config.viewer.string() + "')");
  if (config.rounds < 1 || config.threads < 1) throw Error("the tracer target needs at least 1 round and 1 thread");
  TracerTargetResult result = tracerTargetNotMeasured(config, "");

  const RemovedAfterwards removed{config.workDir.empty() ? workDir : fs::path()};
  ensureSeaStandIn(workDir);
  std::vector<double> helpWalls, ratios;
  for (int round = 0; round < config.rounds; ++round) {
    config.log("  tracer round " + std::to_string(round + 1) + " of " + std::to_string(config.rounds));
    helpWalls.push_back(runMeasuredChild({config.viewer.string(), "--help"}, config.timeoutSeconds).wall);
    for (const std::string accel : {"dda", "bvh"}) {
      const std::vector<std::string> args = tracerArgs(config, accel);
      const util::ChildResult child = runMeasuredChild(args, config.timeoutSeconds);
      result.runs.push_back({accel, round, child.wall, tracerPhasesOf(child, args)});
    }
    const double ddaRender = result.runs.end()[-2].phases.render, bvhRender = result.runs.back().phases.render;
    if (ddaRender <= 0) throw Error("viewer_offline --accel dda printed a render phase of 0 s: no ratio to bvh");
    ratios.push_back(bvhRender / ddaRender);
  }
  result.dda = tracerFiguresOf(result.runs, "dda");
  result.bvh = tracerFiguresOf(result.runs, "bvh");
  result.helpWall = median(helpWalls);
  result.renderRatio = median(ratios);
  return result;
}

fs::path defaultViewerPath(const fs::path& compiledDefault) {
  std::error_code ec;
  if (!compiledDefault.empty() && fs::exists(compiledDefault, ec)) return compiledDefault;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? compiledDefault : self.parent_path() / "viewer_offline";
}

void writeTracerTargetTable(std::ostream& out, const TracerTargetResult& r) {
  out << "Tracer target (landsea-big, " << r.threads << " threads, " << r.rounds << (r.rounds == 1 ? " run" : " runs")
      << " each)\n";
  if (!r.measured()) {
    out << "not measured: " << r.notMeasured << "\n";
    return;
  }
  char line[200];
  std::snprintf(line, sizeof line, "%-6s %8s %8s %8s %8s %8s %8s\n", "accel", "wall", "start-up", "parse", "build",
                "render", "write");
  out << "medians in s; start-up: wall - the tracer's own timed phases\n" << line;
  for (const auto& [name, f] : {std::pair{"dda", r.dda}, std::pair{"bvh", r.bvh}}) {
    std::snprintf(line, sizeof line, "%-6s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", name, f.wall, f.startup, f.parse,
                  f.build, f.render, f.write);
    out << line;
  }
  std::snprintf(line, sizeof line, "%-6s %8.3f (viewer_offline --help: start-up alone)\n", "--help", r.helpWall);
  out << line << "render bvh/dda " << fmt::format("{:.2f}", r.renderRatio) << " (target ≥ "
      << fmt::format("{:.1f}", TracerTargetResult::kTargetRatio) << "): " << verdict(r.ratioMet()) << "\n"
      << "dda wall " << fmt::format("{:.2f}", r.dda.wall) << " s (target ≤ "
      << fmt::format("{:.2f}", TracerTargetResult::kTargetWall) << " s): " << verdict(r.wallMet()) << "\n";
}

void writeTracerTargetMarkdown(std::ostream& md, const TracerTargetResult& r) {
  md << "### Tracer target\n\n"
     << "Issue 18's target 5: landsea-big traced by viewer_offline on " << r.threads
     << " threads, its render phase with dda at least " << fmt::format("{:.1f}", TracerTargetResult::kTargetRatio)
     << "× faster than with bvh; and issue 8's, the whole dda command within "
     << fmt::format("{:.2f}", TracerTargetResult::kTargetWall) << " s of wall time. dda and bvh each run " << r.rounds
     << (r.rounds == 1 ? " time" : " times") << ", alternating, as `" << r.command
     << "`; medians in seconds, the ratio the median of the per-round ratios. Start-up is the wall time minus "
        "the tracer's own timed phases (parse, build, render, write).\n\n";
  if (!r.measured()) {
    md << "Not measured: " << r.notMeasured << "\n\n";
    return;
  }
  md << "| accel | wall | start-up | parse | build | render | write |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [name, f] : {std::pair{"dda", r.dda}, std::pair{"bvh", r.bvh}})
    md << "| " << name << " | " << fmt::format("{:.3f}", f.wall) << " | " << fmt::format("{:.3f}", f.startup) << " | "
       << fmt::format("{:.3f}", f.parse) << " | " << fmt::format("{:.3f}", f.build) << " | "
       << fmt::format("{:.3f}", f.render) << " | " << fmt::format("{:.3f}", f.write) << " |\n";
  const auto mdVerdict = [](bool met) { return met ? "met" : "**missed**"; };
  md << "\n`viewer_offline --help` (start-up alone): " << fmt::format("{:.3f}", r.helpWall) << " s. Render bvh/dda "
     << fmt::format("{:.2f}", r.renderRatio) << " (target ≥ " << fmt::format("{:.1f}", TracerTargetResult::kTargetRatio)
     << "): " << mdVerdict(r.ratioMet()) << "; dda wall " << fmt::format("{:.2f}", r.dda.wall) << " s (target ≤ "
     << fmt::format("{:.2f}", TracerTargetResult::kTargetWall) << " s): " << mdVerdict(r.wallMet()) << ".\n\n";
}

nlohmann::ordered_json tracerTargetJson(const TracerTargetResult& r) {
  nlohmann::ordered_json j;
  j["scene"] = "landsea-big";
  j["command"] = r.command;
  j["rounds"] = r.rounds;
  j["threads"] = r.threads;
  j["target_render_ratio_bvh_to_dda"] = TracerTargetResult::kTargetRatio;
  j["target_dda_wall_s"] = TracerTargetResult::kTargetWall;
  if (!r.measured()) {
    j["not_measured"] = r.notMeasured;
    return j;
  }
  const auto figures = [](const TracerFigures& f) {
    return nlohmann::ordered_json{{"wall", f.wall},     {"startup", f.startup}, {"parse", f.parse}, {"build", f.build},
                                  {"render", f.render}, {"write", f.write},     {"total", f.total}};
  };
  j["median_s"] = {{"dda", figures(r.dda)}, {"bvh", figures(r.bvh)}};
  j["help_wall_s"] = r.helpWall;
  j["render_ratio_bvh_to_dda"] = r.renderRatio;
  j["ratio_met"] = r.ratioMet();
  j["dda_wall_s"] = r.dda.wall;
  j["wall_met"] = r.wallMet();
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const TracerRun& run : r.runs)
    runs.push_back({{"accel", run.accel},
                    {"round", run.round},
                    {"wall_s", run.wall},
                    {"total_s", run.phases.total},
                    {"parse_s", run.phases.parse},
                    {"heightfield_files_s", run.phases.heightfieldFiles},
                    {"build_s", run.phases.build},
                    {"render_s", run.phases.render},
                    {"write_s", run.phases.write}});
  j["runs"] = runs;
  return j;
}

}  // namespace hfe::bench
