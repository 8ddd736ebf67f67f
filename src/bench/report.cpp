#include "bench/report.h"

#include "bench/record_output.h"
#include "bench/report_data.h"
#include "bench/targets.h"

#include <fmt/format.h>

#include <chrono>
#include <fstream>

namespace hfe::bench {

void writeReport(const ReportConfig& config, RTCDevice device, util::MemoryMonitor& monitor) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::filesystem::create_directories(config.dir);
  const ReportData data = runReport(config, device, monitor);

  // The numbers, for programs.
  const std::vector<Record> all = data.allRecords();
  writeJson((config.dir / "report.json").string(), config.machine, config.command, all,
            {{"targets", targetsJson(evaluateTargets(all))}, {"tracer_target", tracerTargetJson(data.tracer)}});
  writeCsv((config.dir / "report.csv").string(), all);

  plotReport(config, data);
  std::ofstream md(config.dir / "report.md");
  writeReportMarkdown(md, config, data, describeMachine(device).loadAverage, elapsed());
  config.run.log("report written to " + (config.dir / "report.md").string() + " in " +
                 fmt::format("{:.0f}", elapsed()) + " s");
}

}  // namespace hfe::bench
