#include "report.h"

#include "plots.h"
#include "record_output.h"
#include "render_error.h"
#include "targets.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

std::string fmt(const char* f, double v) {
  char s[64];
  std::snprintf(s, sizeof s, f, v);
  return s;
}

std::string mib(double bytes) { return fmt("%.1f", bytes / (1 << 20)); }


std::vector<std::string> uniqueTerrains(const std::vector<Record>& rs) {
  std::vector<std::string> out;
  for (const Record& r : rs)
    if (std::find(out.begin(), out.end(), r.terrain) == out.end()) out.push_back(r.terrain);
  return out;
}

// The size sweep: fBm fields from 64^2 to 8192^2 on the camera and random rays, one thread. The main
// run's fBm rows are reused for the sizes it has.
const std::vector<uint32_t> kSweepSides{64, 128, 256, 512, 1000, 2048, 4096, 8192};
const std::vector<std::string> kSweepSets{"camera", "random"};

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

void throughputTable(std::ostream& md, const std::vector<Record>& rs, const std::string& terrain,
                     const std::vector<std::string>& sets, const std::vector<std::string>& methods, int threads) {
  md << "| method |";
  for (const auto& s : sets) md << " " << s << " |";
  md << "\n|---|";
  for (size_t n = 0; n < sets.size(); ++n) md << "---|";
  md << "\n";
  for (const auto& m : methods) {
    md << "| " << m << " |";
    for (const auto& s : sets) {
      const Record* r = findRecord(rs, terrain, s, m, threads);
      if (!r) {
        md << " — |";
        continue;
      }
      md << " " << fmt("%.2f", r->mraysMedian) << " [" << fmt("%.2f", r->mraysMin) << ", " << fmt("%.2f", r->mraysMax)
         << "] ×" << fmt("%.2f", r->ratioToBvh) << " |";
    }
    md << "\n";
  }
}

std::vector<std::string> methodNames(const std::vector<Method>& ms) {
  std::vector<std::string> out;
  for (Method m : ms) out.push_back(methodName(m));
  return out;
}

}  // namespace

void writeReport(const ReportConfig& config, RTCDevice device, MemoryMonitor& monitor) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = config.dir;
  fs::create_directories(dir);
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // Generated inputs (the 1000^2 sea-l stand-in, 10 MB of text) stay out of the report's folder.
  const fs::path scratch = fs::temp_directory_path() / "hf_bench_report";
  // 1. The main run, with landsea-big's own camera rays over its 1000^2 sea (the original report's case).
  config.run.log("== main run");
  RunConfig mainRun = config.run;
  const fs::path landseaBig = config.shared / "scenes" / "cs348b" / "landsea-big.pbrt";
  std::string sceneNote;
  try {
    if (fs::exists(landseaBig))
      mainRun.terrains.push_back(sceneTerrain(landseaBig.string(), {ensureSeaStandIn(scratch, config.seaGenerator)}));
  } catch (const Error& e) {
    sceneNote = e.what();
  }
  if (!config.scene.empty())
    mainRun.terrains.push_back(sceneTerrain(config.scene, {fs::path(config.scene).parent_path(), scratch}));
  std::vector<std::string> descriptions;
  std::vector<Record> records = runBenchmark(mainRun, device, monitor, &descriptions);
  const double mainSeconds = elapsed();

  // 2. The size sweep.
  config.run.log("== size sweep");
  const std::vector<Method> sweepMethods{Method::Dda, Method::Bvh, Method::BvhCompact, Method::Grid};
  std::vector<Record> sweep;
  std::vector<std::string> notFit;
  std::set<std::string> mainTerrains;
  for (const Record& r : records) mainTerrains.insert(r.terrain);
  for (uint32_t side : kSweepSides) {
    if (side > config.sweepMax) continue;
    const std::string name = "fbm" + std::to_string(side);
    if (mainTerrains.count(name)) {
      for (const Record& r : records)
        if (r.terrain == name && r.threads == 1 &&
            std::find(kSweepSets.begin(), kSweepSets.end(), r.raySet) != kSweepSets.end())
          sweep.push_back(r);
      continue;
    }
    RunConfig rc = config.run;
    rc.terrains = {fbmTerrain(side)};
    rc.raySets = kSweepSets;
    rc.threads = {1};
    rc.ddaStats = false;
    rc.methods.clear();
    for (Method m : sweepMethods) {
      if (side > 4096 && m == Method::BvhCompact) {
        notFit.push_back("bvh-compact at " + std::to_string(side) + "²: not run, to keep the report under 30 minutes");
        continue;
      }
      const std::string why = side > 4096 ? predictFit(records, m, side, config.run.memoryLimit) : "";
      if (why.empty()) rc.methods.push_back(m);
      else notFit.push_back(methodName(m) + " at " + std::to_string(side) + "²: " + why);
    }
    if (std::find(rc.methods.begin(), rc.methods.end(), Method::Bvh) == rc.methods.end()) rc.reference = Method::Grid;
    if (std::find(rc.methods.begin(), rc.methods.end(), rc.reference) == rc.methods.end()) {
      notFit.push_back("the whole " + std::to_string(side) + "² size: neither bvh nor grid fits");
      continue;
    }
    for (const Record& r : runBenchmark(rc, device, monitor)) {
      sweep.push_back(r);
      if (!r.error.empty() && r.raySet == kSweepSets[0])
        notFit.push_back(r.method + " at " + std::to_string(side) + "²: " + r.error);
    }
  }
  const double sweepSeconds = elapsed() - mainSeconds;

  // 3. Render error against render time.
  config.run.log("== render error");
  RenderErrorConfig rec;
  rec.shared = config.shared;
  rec.extraScene = config.scene;
  rec.workDir = scratch;
  rec.seaGenerator = config.seaGenerator;
  rec.log = config.run.log;
  rec.referenceSpp = config.referenceSpp;
  rec.spp.clear();
  for (int spp = 1; spp <= config.maxSpp; spp *= 2) rec.spp.push_back(spp);
  const RenderErrorResult render = measureRenderError(rec);
  const double renderSeconds = elapsed() - mainSeconds - sweepSeconds;

  // The numbers, for programs.
  std::vector<Record> all = records;
  for (const Record& r : sweep)
    if (!mainTerrains.count(r.terrain)) all.push_back(r);
  const std::vector<TargetRow> targets = targetRows(records);
  writeJson((dir / "report.json").string(), config.machine, config.command, all, {{"targets", targetsJson(targets)}});
  writeCsv((dir / "report.csv").string(), all);

  // Plots.
  const std::vector<std::string> methods = methodNames(config.run.methods);
  const std::vector<std::string> terrains = uniqueTerrains(records);
  {
    std::vector<Plot> panels;
    for (const std::string& set : config.run.raySets) {
      Plot p;
      const bool shadow = set == "shadow";
      p.title = set + " rays, all terrains, 1 thread";
      p.xlabel = "ns per ray";
      p.ylabel = shadow ? "occluded/visible disagreements (fraction, floor 1e-7)" : "99.9th pct |dt|/t vs bvh (floor 1e-9)";
      p.lines = false;
      p.keyOutside = true;
      for (const auto& m : methods) {
        Series s{m, {}};
        for (const auto& t : terrains)
          if (const Record* r = findRecord(records, t, set, m, 1); r && r->tracesSurface) {
            const double frac = double(r->accuracy.hitMissDisagreements) / double(std::max<uint64_t>(1, r->rays));
            s.points.push_back({r->nsPerRay(), shadow ? std::max(frac, 1e-7) : std::max(r->accuracy.relDtP999, 1e-9)});
          }
        p.series.push_back(s);
      }
      panels.push_back(p);
    }
    renderPlots(dir, "geometric_error_vs_time", panels, 3, 1500, 900);
  }
  {
    std::vector<Plot> panels;
    for (const std::string& set : kSweepSets) {
      Plot p{set + " rays: ns per ray against size (1 thread)", "samples per side N", "ns per ray", true, true, true, false, {}};
      for (Method m : sweepMethods) {
        Series s{methodName(m), {}};
        for (const Record& r : sweep)
          if (r.raySet == set && r.method == methodName(m) && r.error.empty()) s.points.push_back({double(r.nx), r.nsPerRay()});
        p.series.push_back(s);
      }
      panels.push_back(p);
    }
    Plot mem{"memory per height sample", "samples per side N", "bytes per sample", true, true, true, false, {}};
    for (Method m : sweepMethods) {
      Series s{methodName(m), {}};
      for (const Record& r : sweep)
        if (r.raySet == kSweepSets[0] && r.method == methodName(m) && r.error.empty())
          s.points.push_back({double(r.nx), r.bytesPerSample()});
      mem.series.push_back(s);
    }
    panels.push_back(mem);
    renderPlots(dir, "cost_vs_size", panels, 3, 1500, 450);
  }
  if (!render.points.empty()) {
    std::vector<Plot> panels;
    for (const std::string& scene : render.scenes) {
      for (const bool rel : {false, true}) {
        Plot p{scene + (rel ? ": relMSE" : ": RMSE") + " against render time", "seconds, build + render",
               rel ? "relMSE vs reference" : "RMSE vs reference", true, true, true, false, {}};
        for (const std::string& accel : render.accels) {
          Series s{accel, {}};
          for (const RenderPoint& pt : render.points)
            if (pt.scene == scene && pt.accel == accel) s.points.push_back({pt.seconds(), rel ? pt.relMse : pt.rmse});
          p.series.push_back(s);
        }
        panels.push_back(p);
      }
    }
    renderPlots(dir, "render_error_vs_time", panels, 4, 1800, 380 * int((panels.size() + 3) / 4));
  }

  // report.md
  std::ofstream md(dir / "report.md");
  const Machine& mc = config.machine;
  md << "# hf_bench report\n\n"
     << "**Machine:** " << mc.cpuModel << ", " << mc.cores << " cores, " << mc.memory << ", " << mc.os << "; "
     << mc.compiler << "; Embree " << mc.embreeVersion << ". **Date:** " << mc.date << ". Load average "
     << "(1, 5, 15 min) at the start " << mc.loadAverage << ", at the end " << describeMachine(device).loadAverage
     << ": other work on the machine slows the figures down.\n\n"
     << "**Command:** `" << config.command << "` (regenerate everything, this file included, with "
     << "`scripts/bench-report.sh`). Wall time " << fmt("%.0f", elapsed()) << " s: main run " << fmt("%.0f", mainSeconds)
     << " s, size sweep " << fmt("%.0f", sweepSeconds) << " s, renders " << fmt("%.0f", renderSeconds) << " s.\n\n"
     << "Every method traces the same rays through Embree (`rtcIntersect1`, `rtcOccluded1` for shadow rays) on "
     << "the same threads; " << config.run.rays << " rays per set (shadow: one per camera hit), "
     << config.run.repeats << " timed repeats after one untimed pass, median [min, max] in Mrays/s, "
     << "×bvh = ratio to bvh's median in the same run. Embree builds on all cores.\n\n";

  md << "## Headline: dda against bvh and grid\n\n"
     << "dda/bvh and dda/grid are medians over the interleaved rounds of the ratio within a round. Bytes per "
        "height sample as held after the build.\n\n"
     << "| terrain | rays | thr | dda Mrays/s | bvh | grid | dda/bvh | dda/grid | B/sample dda | bvh | grid |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& t : {std::string("fbm1000"), std::string("fbm4096")})
    for (const std::string& s : {std::string("camera"), std::string("grazing"), std::string("random")})
      for (int th : config.run.threads) {
        const Record *d = findRecord(records, t, s, "dda", th), *b = findRecord(records, t, s, "bvh", th),
                     *g = findRecord(records, t, s, "grid", th);
        if (!d || !b || !g) continue;
        md << "| " << t << " | " << s << " | " << th << " | " << fmt("%.2f", d->mraysMedian) << " | "
           << fmt("%.2f", b->mraysMedian) << " | " << fmt("%.2f", g->mraysMedian) << " | "
           << fmt("%.2f", d->ratioToBvh) << " | " << fmt("%.2f", d->ratioToGrid)
           << " | " << fmt("%.1f", d->bytesPerSample()) << " | " << fmt("%.1f", b->bytesPerSample()) << " | "
           << fmt("%.1f", g->bytesPerSample()) << " |\n";
      }
  md << "\n### Where dda is slower than bvh or grid\n\n";
  int losses = 0;
  for (const Record& r : records)
    if (r.method == "dda" && r.error.empty()) {
      const Record *b = findRecord(records, r.terrain, r.raySet, "bvh", r.threads),
                   *g = findRecord(records, r.terrain, r.raySet, "grid", r.threads);
      std::string against;
      if (b && r.ratioToBvh < 1) against += "bvh ×" + fmt("%.2f", r.ratioToBvh);
      if (g && r.ratioToGrid < 1)
        against += std::string(against.empty() ? "" : ", ") + "grid ×" + fmt("%.2f", r.ratioToGrid);
      if (against.empty()) continue;
      md << "- " << r.terrain << ", " << r.raySet << " rays, " << r.threads << " thread(s): " << against << "\n";
      ++losses;
    }
  if (!losses) md << "- nowhere in this run.\n";
  md << "\n";
  writeTargetsMarkdown(md, targets);

  md << "\n## Geometric error against time per ray\n\n![geometric error against ns per ray](geometric_error_vs_time.png)\n\n"
     << "One point per terrain. bvh is the reference, so its error is 0 and sits on the floor, as does every "
        "method that agrees with it exactly.\n\n";
  md << "## Cost against terrain size\n\n![ns per ray and bytes per sample against N](cost_vs_size.png)\n\n"
     << "fBm terrains, 1 thread. ";
  if (notFit.empty()) md << "Every method fitted at every size.\n\n";
  else {
    md << "Did not fit, failed or not run:\n\n";
    for (const auto& n : notFit) md << "- " << n << "\n";
    md << "\n";
  }
  md << "| N | method | camera ns/ray | random ns/ray | build s | bytes/sample |\n|---|---|---|---|---|---|\n";
  for (uint32_t side : kSweepSides)
    for (Method m : sweepMethods) {
      const std::string t = "fbm" + std::to_string(side);
      const Record *c = findRecord(sweep, t, "camera", methodName(m), 1), *r = findRecord(sweep, t, "random", methodName(m), 1);
      if (!c || !r) continue;
      md << "| " << side << " | " << methodName(m) << " | " << fmt("%.1f", c->nsPerRay()) << " | "
         << fmt("%.1f", r->nsPerRay()) << " | " << fmt("%.2f", c->buildSeconds) << " | "
         << fmt("%.1f", c->bytesPerSample()) << " |\n";
    }

  md << "\n## Render error against render time\n\n";
  if (render.points.empty()) md << render.note << "\n\n";
  else {
    md << "![render error against render time](render_error_vs_time.png)\n\n" << render.note << "\n\n"
       << "| scene | accel | spp | build s | render s | RMSE | relMSE |\n|---|---|---|---|---|---|---|\n";
    for (const RenderPoint& p : render.points)
      md << "| " << p.scene << " | " << p.accel << " | " << p.spp << " | " << fmt("%.3f", p.buildSeconds) << " | "
         << fmt("%.3f", p.renderSeconds) << " | " << fmt("%.3e", p.rmse) << " | " << fmt("%.3e", p.relMse) << " |\n";
  }

  md << "\n## Throughput by terrain\n\nMrays/s, median [min, max] ×bvh.\n\n";
  for (const std::string& t : terrains) {
    const Record* any = nullptr;
    for (const Record& r : records)
      if (r.terrain == t) any = &r;
    md << "### " << t << " (" << any->nx << "×" << any->ny << ")\n\n";
    for (int th : config.run.threads) {
      md << th << " thread(s):\n\n";
      throughputTable(md, records, t, config.run.raySets, methods, th);
      md << "\n";
    }
  }

  md << "## Build time and memory\n\nEmbree bytes are what its device memory monitor counted as retained after "
        "the commit (the triangle and grid buffers are Embree's own), peak is the highest during the build; "
        "library bytes are hfe::heightfieldGeometryBytes (heights and cell ranges, held by the DDA geometry). "
        "bytes/sample = (Embree + library) / samples.\n\n"
     << "| terrain | method | build s | Embree MiB | peak MiB | library MiB | bytes/sample |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& t : terrains)
    for (const auto& m : methods) {
      const Record* r = findRecord(records, t, config.run.raySets[0], m, 1);
      if (!r) continue;
      md << "| " << t << " | " << m << " | " << fmt("%.3f", r->buildSeconds) << " | " << mib(double(r->embreeBytes))
         << " | " << mib(double(r->embreePeakBytes)) << " | " << mib(double(r->libraryBytes)) << " | "
         << fmt("%.1f", r->bytesPerSample()) << " |\n";
    }

  md << "\n## Accuracy against bvh\n\nhit/miss: one hits (or is occluded) and the other not, as a count and a "
        "fraction of the rays. primID: both hit but different triangles, not explained by a shared edge or "
        "vertex (the reference's hit point more than 1/1000 of a cell from the other triangle), count and "
        "fraction of the rays both hit; shared: those explained. |dt|/t over the rays both hit. floor is left "
        "out: it hits nothing by design.\n\n"
     << "| terrain | rays | method | hit/miss | primID | shared | max \\|dt\\|/t | 99.9% \\|dt\\|/t |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& t : terrains)
    for (const std::string& s : config.run.raySets)
      for (const auto& m : methods) {
        if (m == "bvh") continue;
        const Record* r = findRecord(records, t, s, m, 1);
        if (!r || !r->tracesSurface) continue;
        const Accuracy& a = r->accuracy;
        md << "| " << t << " | " << s << " | " << m << " | " << a.hitMissDisagreements << " ("
           << fmt("%.1e", double(a.hitMissDisagreements) / double(std::max<uint64_t>(1, a.rays))) << ") | "
           << a.primIDUnexplained << " (" << fmt("%.1e", double(a.primIDUnexplained) / double(std::max<uint64_t>(1, a.bothHit)))
           << ") | " << a.primIDExplained << " | " << fmt("%.1e", a.relDtMax) << " | " << fmt("%.1e", a.relDtP999) << " |\n";
      }

  md << "\n## DDA statistics per ray\n\nAveraged over the rays whose segment overlapped the field's box (box "
        "rays, as a fraction of the set). Triangle tests count each triangle, two per cell tested. The original "
        "report measured, on landsea-big, 9.75 cells visited and 1.01 entries into the two-triangle test per "
        "box-hitting ray, with a flat DDA (no blocks) and cell bounds: compare its cells with dda-flat's "
        "cells visited and its entries with cells passed, on the landsea-big scene rays (the scene's own "
        "camera over the 1000² sea stand-in; the original counted the 64² land's rays too). Blocks: those "
        "whose range the walk tested, per hierarchy level, finest first.\n\n"
     << "| terrain | rays | method | box rays | cells visited | cells passed | triangle tests | blocks |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& t : terrains)
    for (const std::string& s : config.run.raySets)
      for (const std::string m : {"dda", "dda-nocellbounds", "dda-flat"}) {
        const Record* r = findRecord(records, t, s, m, 1);
        if (!r || !r->hasStats) continue;
        md << "| " << t << " | " << s << " | " << m << " | " << fmt("%.3f", r->boxRays) << " | "
           << fmt("%.2f", r->cellsVisited) << " | " << fmt("%.2f", r->cellsPassed) << " | "
           << fmt("%.2f", r->triangleTests) << " | "
           << (r->blocksVisited.empty() ? "—" : blockVisits(r->blocksVisited)) << " |\n";
      }

  md << "\n## Terrains\n\n";
  if (!sceneNote.empty()) md << "landsea-big's camera rays were not measured: " << sceneNote << "\n\n";
  md << "Every terrain lies on the unit square (its longer side spans [0, 1]).\n\n";
  for (const std::string& d : descriptions) md << "- " << d << "\n";
  md << "- fbm64 … fbm512 and fbm8192 (size sweep only): fBm as above at those sizes.\n";
  md << "\nRay sets: camera = a 4:3 pinhole view, 50° wide, from just outside the south edge about 14° down; "
        "topdown = a 40° view straight down from 1.5 sides above; grazing = from just above the surface, "
        "1–3° above the horizon, random azimuth; random = origins above the surface, directions uniform on the "
        "sphere; shadow = from each camera hit (bvh's) toward a point light west of the field.\n";
  config.run.log("report written to " + (dir / "report.md").string() + " in " + fmt("%.0f", elapsed()) + " s");
}

}  // namespace hfe::bench
