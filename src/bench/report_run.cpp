// hf_bench --report, running: the main run, the size sweep and the render-error part.
#include "report_data.h"

#include <algorithm>
#include <chrono>
#include <set>

namespace hfe::bench {

namespace fs = std::filesystem;

const std::vector<uint32_t> kSweepSides{64, 128, 256, 512, 1000, 2048, 4096, 8192};
const std::vector<std::string> kSweepSets{"camera", "random"};
const std::vector<Method> kSweepMethods{Method::Dda, Method::Bvh, Method::BvhCompact, Method::Grid};

std::string fmt(const char* f, double v) {
  char s[64];
  std::snprintf(s, sizeof s, f, v);
  return s;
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

// Predicts whether a method fits at 8192^2 from its peak at 4096^2 (memory grows with the samples).
std::string predictFit(const std::vector<Record>& rs, Method m, uint32_t side, int64_t limit) {
  const Record* r = findRecord(rs, "fbm4096", "camera", methodName(m), 1);
  if (!r) return "";
  const double scale = double(side) * side / (4096.0 * 4096.0);
  const double need = double(r->embreePeakBytes + r->libraryBytes) * scale;
  if (limit > 0 && need > double(limit))
    return "did not fit: needs about " + fmt("%.1f", need / (1u << 30)) + " GiB at its build peak (scaled from 4096^2), limit " +
           fmt("%.1f", double(limit) / (1u << 30)) + " GiB";
  return "";
}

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

// One size of the sweep that the main run did not measure: the methods that fit, and a note for the others.
void runSweepSize(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor, uint32_t side,
                  ReportData* data) {
  RunConfig rc = config.run;
  rc.terrains = {fbmTerrain(side)};
  rc.raySets = kSweepSets;
  rc.threads = {1};
  rc.ddaStats = false;
  rc.methods.clear();
  for (Method m : kSweepMethods) {
    if (side > 4096 && m == Method::BvhCompact) {
      data->notFit.push_back("bvh-compact at " + std::to_string(side) + "²: not run, to keep the report under 30 minutes");
      continue;
    }
    const std::string why = side > 4096 ? predictFit(data->records, m, side, config.run.memoryLimit) : "";
    if (why.empty()) rc.methods.push_back(m);
    else data->notFit.push_back(methodName(m) + " at " + std::to_string(side) + "²: " + why);
  }
  if (std::find(rc.methods.begin(), rc.methods.end(), Method::Bvh) == rc.methods.end()) rc.reference = Method::Grid;
  if (std::find(rc.methods.begin(), rc.methods.end(), rc.reference) == rc.methods.end()) {
    data->notFit.push_back("the whole " + std::to_string(side) + "² size: neither bvh nor grid fits");
    return;
  }
  for (const Record& r : runBenchmark(rc, device, monitor)) {
    data->sweep.push_back(r);
    if (!r.error.empty() && r.raySet == kSweepSets[0])
      data->notFit.push_back(r.method + " at " + std::to_string(side) + "²: " + r.error);
  }
}

void runSweep(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor, ReportData* data) {
  config.run.log("== size sweep");
  std::set<std::string> mainTerrains;
  for (const Record& r : data->records) mainTerrains.insert(r.terrain);
  for (uint32_t side : kSweepSides) {
    if (side > config.sweepMax) continue;
    const std::string name = "fbm" + std::to_string(side);
    if (!mainTerrains.count(name)) {
      runSweepSize(config, device, monitor, side, data);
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
