// hf_bench --report, running: the main run, the tracer target, the size sweep and the render-error part.
#include "bench/report_data.h"

#include <algorithm>
#include <chrono>
#include <set>

namespace hfe::bench {

namespace fs = std::filesystem;

const std::vector<SweepSize> kSweepSizes{{64, 64},     {128, 128},   {256, 256},   {512, 512},     {1000, 1000},
                                         {2048, 2048}, {4096, 4096}, {8192, 8192}, {16385, 16385}, {16385, 32769}};
const std::vector<std::string> kSweepSets{"camera", "random"};
const std::vector<Method> kSweepMethods{Method::dda(), Method::dda16(), Method::bvh(), Method::bvhCompact(),
                                        Method::grid()};

std::string SweepSize::label() const {
  return nx == ny ? std::to_string(nx) + "²" : std::to_string(nx) + "×" + std::to_string(ny);
}

std::vector<std::string> ReportData::terrains() const {
  std::vector<std::string> out;
  for (const Record& r : records)
    if (std::find(out.begin(), out.end(), r.terrain) == out.end()) out.push_back(r.terrain);
  return out;
}

std::vector<Record> ReportData::allRecords() const {
  std::set<std::string> mainTerrains;
  for (const Record& r : records) mainTerrains.insert(r.terrain);
  std::vector<Record> all = records;
  for (const Record& r : sweep)
    if (!mainTerrains.count(r.terrain)) all.push_back(r);
  return all;
}

namespace {

// Generated inputs (the 1000^2 sea-l stand-in, 10 MB of text) stay out of the report's folder.
fs::path scratchDir() { return fs::temp_directory_path() / "hf_bench_report"; }

// The main run, with landsea-big's own camera rays over its 1000^2 sea (the original report's case).
void runMain(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor, ReportData* data) {
  config.run.log("== main run");
  RunConfig mainRun = config.run;
  const fs::path landseaBig = config.shared / "scenes" / "cs348b" / "landsea-big.pbrt";
  try {
    if (fs::exists(landseaBig))
      mainRun.terrains.push_back(sceneTerrain(landseaBig.string(), {ensureSeaStandIn(scratchDir())}));
  } catch (const Error& e) {
    data->sceneNote = e.what();
  }
  if (!config.scene.empty())
    mainRun.terrains.push_back(sceneTerrain(config.scene, {fs::path(config.scene).parent_path(), scratchDir()}));
  data->records = runBenchmark(mainRun, device, monitor, &data->descriptions);
}

// viewer_offline on landsea-big, timed as hf_bench --targets times it. A failing run is reported in the
// report's section, not thrown: the rest of the report stands.
TracerTargetResult runTracerTarget(const ReportConfig& config) {
  config.run.log("== tracer target");
  TracerTargetConfig tc;
  tc.viewer = config.viewer;
  tc.shared = config.shared;
  tc.rounds = config.run.repeats;
  tc.log = config.run.log;
  try {
    return measureTracerTarget(tc);
  } catch (const Error& e) {
    config.run.log(std::string("  viewer_offline failed: ") + e.what());
    return tracerTargetNotMeasured(tc, std::string("viewer_offline failed: ") + e.what());
  }
}

// One size of the sweep that the main run did not measure. runBenchmark skips the methods that do not
// fit, with what they would need; the report lists them.
void runSweepSize(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor, const SweepSize& size,
                  ReportData* data) {
  RunConfig rc = config.run;
  rc.terrains = {fbmTerrain(size.nx, size.ny)};
  rc.raySets = kSweepSets;
  rc.threads = {1};
  rc.ddaStats = false;
  rc.methods.clear();
  for (Method m : kSweepMethods) {
    if (size.nx > 4096 && m == Method::bvhCompact()) {
      data->notFit.push_back("bvh-compact at " + size.label() + ": not run, to keep the report's run time down");
      continue;
    }
    rc.methods.push_back(m);
  }
  for (const Record& r : runBenchmark(rc, device, monitor)) {
    data->sweep.push_back(r);
    if (!r.error.empty() && r.raySet == kSweepSets[0])
      data->notFit.push_back(r.method + " at " + size.label() + ": " + r.error);
  }
}

void runSweep(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor, ReportData* data) {
  config.run.log("== size sweep");
  std::set<std::string> mainTerrains;
  for (const Record& r : data->records) mainTerrains.insert(r.terrain);
  data->sweepMax = config.sweepMax;
  for (const SweepSize& size : kSweepSizes) {
    if (std::max(size.nx, size.ny) > config.sweepMax) continue;
    const std::string name = size.name();
    if (!mainTerrains.count(name)) {
      runSweepSize(config, device, monitor, size, data);
      continue;
    }
    for (const Record& r : data->records)
      if (r.terrain == name && r.threads == 1 &&
          std::find(kSweepSets.begin(), kSweepSets.end(), r.raySet) != kSweepSets.end())
        data->sweep.push_back(r);
  }
}

// Render error against render time.
RenderErrorResult runRenderError(const ReportConfig& config) {
  config.run.log("== render error");
  RenderErrorConfig rec;
  rec.shared = config.shared;
  rec.extraScene = config.scene;
  rec.workDir = scratchDir();
  rec.log = config.run.log;
  rec.referenceSpp = config.referenceSpp;
  rec.spp.clear();
  for (int spp = 1; spp <= config.maxSpp; spp *= 2) rec.spp.push_back(spp);
  return measureRenderError(rec);
}

}  // namespace

ReportData runReport(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor) {
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  ReportData data;
  auto t = Clock::now();
  runMain(config, device, monitor, &data);
  data.tracer = runTracerTarget(config);
  data.mainSeconds = since(t);
  t = Clock::now();
  runSweep(config, device, monitor, &data);
  data.sweepSeconds = since(t);
  t = Clock::now();
  data.render = runRenderError(config);
  data.renderSeconds = since(t);
  return data;
}

}  // namespace hfe::bench
