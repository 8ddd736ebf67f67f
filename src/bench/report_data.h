// The parts of hf_bench --report (report.cpp puts them together): running the measurements
// (report_run.cpp), plotting them (report_plots.cpp) and writing report.md (report_markdown.cpp).
#pragma once
#include "bench/record.h"
#include "bench/render_error.h"
#include "bench/report.h"
#include "bench/tracer_target.h"

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace hfe::bench {

// The size sweep: fBm fields from 64^2 to 16385 x 32769 on the camera and random rays, one thread, with
// these methods (those that do not fit skipped, with what they would need). The main run's fBm rows are
// reused for the sizes it has.
struct SweepSize {
  uint32_t nx, ny;
  std::string name() const { return fbmTerrain(nx, ny).name; }
  std::string label() const;  // "4096²", "16385×32769"
};
extern const std::vector<SweepSize> kSweepSizes;
extern const std::vector<std::string> kSweepSets;
extern const std::vector<Method> kSweepMethods;

// Everything the report shows, as measured.
struct ReportData {
  std::vector<Record> records;            // the main run
  std::vector<std::string> descriptions;  // its terrains, one line each
  std::string sceneNote;                  // why landsea-big's camera rays were not measured, if they were not
  std::vector<Record> sweep;              // the size sweep, reused main-run rows included
  std::vector<std::string> notFit;        // sweep sizes and methods that did not fit, failed or were not run
  uint32_t sweepMax = 0;                  // the sweep's largest side, as asked
  TracerTargetResult tracer;              // issue 18's target 5, beside the traversal targets
  RenderErrorResult render;
  double mainSeconds = 0, sweepSeconds = 0, renderSeconds = 0;

  std::vector<std::string> terrains() const;  // the main run's, in order
  std::vector<Record> allRecords() const;     // main run and sweep, each record once
};

// Runs the main benchmark, the tracer target, the size sweep and the render-error part.
ReportData runReport(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor);

// DIR/geometric_error_vs_time.png, cost_vs_size.png and render_error_vs_time.png, with their data in DIR/data/.
void plotReport(const ReportConfig& config, const ReportData& data);

// report.md. endLoadAverage: the machine's load when the measurements ended; wallSeconds: the whole run.
void writeReportMarkdown(std::ostream& md, const ReportConfig& config, const ReportData& data,
                         const std::string& endLoadAverage, double wallSeconds);

}  // namespace hfe::bench
