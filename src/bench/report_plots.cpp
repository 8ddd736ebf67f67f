// hf_bench --report, plotting: error against time per ray, cost against size, render error against time.
#include "bench/plots.h"
#include "bench/report_data.h"

#include <algorithm>

namespace hfe::bench {

namespace {

// One panel per ray set, one point per terrain: the error against bvh over the time per ray.
void plotGeometricError(const ReportConfig& config, const ReportData& data) {
  std::vector<Plot> panels;
  for (const std::string& set : config.run.raySets) {
    Plot p;
    const bool shadow = set == "shadow";
    p.title = set + " rays, all terrains, 1 thread";
    p.xlabel = "ns per ray";
    p.ylabel =
        shadow ? "occluded/visible disagreements (fraction, floor 1e-7)" : "99.9th pct |dt|/t vs bvh (floor 1e-9)";
    p.lines = false;
    p.keyOutside = true;
    for (const auto& m : methodNames(config.run.methods)) {
      Series s{m, {}};
      for (const auto& t : data.terrains())
        if (const Record* r = findRecord(data.records, t, set, m, 1); r && r->tracesSurface) {
          const double frac = double(r->accuracy.hitMissDisagreements) / double(std::max<uint64_t>(1, r->rays));
          s.points.push_back({r->nsPerRay(), shadow ? std::max(frac, 1e-7) : std::max(r->accuracy.relDtP999, 1e-9)});
        }
      p.series.push_back(s);
    }
    panels.push_back(p);
  }
  renderPlots(config.dir, "geometric_error_vs_time", panels, 3, 1500, 900);
}

// The size sweep: ns per ray for each sweep set, and bytes per sample, against the samples.
void plotCostVsSize(const ReportConfig& config, const ReportData& data) {
  // value(r): the figure plotted for a sweep record of the given set.
  const auto panel = [&](Plot p, const std::string& set, double (Record::*value)() const) {
    for (Method m : kSweepMethods) {
      Series s{methodName(m), {}};
      for (const Record& r : data.sweep)
        if (r.raySet == set && r.method == methodName(m) && r.error.empty())
          s.points.push_back({double(r.samples()), (r.*value)()});
      p.series.push_back(s);
    }
    return p;
  };
  std::vector<Plot> panels;
  for (const std::string& set : kSweepSets)
    panels.push_back(panel({set + " rays: ns per ray against size (1 thread)",
                            "height samples (nx*ny)",
                            "ns per ray",
                            true,
                            true,
                            true,
                            false,
                            {}},
                           set, &Record::nsPerRay));
  panels.push_back(
      panel({"memory per height sample", "height samples (nx*ny)", "bytes per sample", true, true, true, false, {}},
            kSweepSets[0], &Record::bytesPerSample));
  renderPlots(config.dir, "cost_vs_size", panels, 3, 1500, 450);
}

// RMSE and relMSE against render time, two panels per scene.
void plotRenderError(const ReportConfig& config, const RenderErrorResult& render) {
  std::vector<Plot> panels;
  for (const std::string& scene : render.scenes) {
    for (const bool rel : {false, true}) {
      Plot p{scene + (rel ? ": relMSE" : ": RMSE") + " against render time",
             "seconds, build + render",
             rel ? "relMSE vs reference" : "RMSE vs reference",
             true,
             true,
             true,
             false,
             {}};
      for (const std::string& accel : render.accels) {
        Series s{accel, {}};
        for (const RenderPoint& pt : render.points)
          if (pt.scene == scene && pt.accel == accel) s.points.push_back({pt.seconds(), rel ? pt.relMse : pt.rmse});
        p.series.push_back(s);
      }
      panels.push_back(p);
    }
  }
  renderPlots(config.dir, "render_error_vs_time", panels, 4, 1800, 380 * int((panels.size() + 3) / 4));
}

}  // namespace

void plotReport(const ReportConfig& config, const ReportData& data) {
  plotGeometricError(config, data);
  plotCostVsSize(config, data);
  if (!data.render.points.empty()) plotRenderError(config, data.render);
}

}  // namespace hfe::bench
