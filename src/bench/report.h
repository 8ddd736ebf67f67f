// hf_bench --report DIR: the error-against-run-time report, DIR/report.md with PNG plots (gnuplot).
#pragma once
#include "bench/benchmark_run.h"
#include "bench/machine.h"
#include "util/memory_monitor.h"

#include <hfembree/embree.h>

#include <filesystem>
#include <string>

namespace hfe::bench {

struct ReportConfig {
  std::filesystem::path dir;
  std::filesystem::path shared;
  std::string scene;    // --scene: one more pbrt scene for the render-error part (empty: none)
  std::string command;  // as typed, written into the report
  Machine machine;
  RunConfig run;                        // the main run (terrains, ray sets, methods, threads, repeats)
  std::filesystem::path viewer;         // the viewer_offline of the tracer target
  uint32_t sweepMax = 8192;             // largest fBm side of the size sweep
  int referenceSpp = 256, maxSpp = 64;  // render-error part: reference and largest measured spp
};

// Runs the main benchmark, the size sweep and the render-error part, then writes DIR/report.md,
// DIR/report.json, DIR/report.csv, DIR/data/ (the plotted numbers) and DIR/*.png.
void writeReport(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor);

}  // namespace hfe::bench
