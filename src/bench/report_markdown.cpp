// hf_bench --report, writing: report.md, one function per section.
#include "bench/record_output.h"
#include "bench/report_data.h"
#include "bench/targets.h"

#include <fmt/format.h>

#include <algorithm>

namespace hfe::bench {

namespace {

std::string mib(double bytes) { return fmt::format("{:.1f}", bytes / (1 << 20)); }

// f(record) for each single-thread record of the main run, terrain by terrain, set by set and method by
// method in the order given: the rows of the per-ray tables.
template <class F>
void forEachRow(const ReportConfig& config, const ReportData& data, const std::vector<std::string>& methods, F f) {
  for (const std::string& t : data.terrains())
    for (const std::string& s : config.run.raySets)
      for (const std::string& m : methods)
        if (const Record* r = findRecord(data.records, t, s, m, 1)) f(*r);
}

void writeIntro(std::ostream& md, const ReportConfig& config, const ReportData& data, const std::string& endLoad,
                double wallSeconds) {
  const Machine& mc = config.machine;
  md << "# hf_bench report\n\n"
     << "**Machine:** " << mc.cpuModel << ", " << mc.cores << " cores, " << mc.memory << ", " << mc.os << "; "
     << mc.compiler << "; Embree " << mc.embreeVersion << ". **Date:** " << mc.date << ". Load average "
     << "(1, 5, 15 min) at the start " << mc.loadAverage << ", at the end " << endLoad
     << ": other work on the machine slows the figures down.\n\n"
     << "**Command:** `" << config.command << "` (regenerate everything, this file included, with "
     << "`scripts/bench-report.sh`). Wall time " << fmt::format("{:.0f}", wallSeconds)
     << " s: main run and tracer target " << fmt::format("{:.0f}", data.mainSeconds) << " s, size sweep "
     << fmt::format("{:.0f}", data.sweepSeconds) << " s, renders " << fmt::format("{:.0f}", data.renderSeconds)
     << " s.\n\n"
     << "Every method traces the same rays through Embree (`rtcIntersect1`, `rtcOccluded1` for shadow rays) on "
     << "the same threads; " << config.run.rays << " rays per set (shadow: one per camera hit), " << config.run.repeats
     << " timed repeats, each right after an untimed pass of the same method (the method before it in the round "
        "has evicted its data; a renderer runs warm), median [min, max] in Mrays/s, "
     << "×bvh = ratio to bvh's median in the same run. Embree builds on all cores.\n\n";
}

void writeHeadline(std::ostream& md, const ReportConfig& config, const std::vector<Record>& records) {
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
        md << "| " << t << " | " << s << " | " << th << " | " << fmt::format("{:.2f}", d->mraysMedian) << " | "
           << fmt::format("{:.2f}", b->mraysMedian) << " | " << fmt::format("{:.2f}", g->mraysMedian) << " | "
           << fmt::format("{:.2f}", d->ratioToBvh) << " | " << fmt::format("{:.2f}", d->ratioToGrid) << " | "
           << fmt::format("{:.1f}", d->bytesPerSample()) << " | " << fmt::format("{:.1f}", b->bytesPerSample()) << " | "
           << fmt::format("{:.1f}", g->bytesPerSample()) << " |\n";
      }
  md << "\n### Where dda is slower than bvh or grid\n\n";
  int losses = 0;
  for (const Record& r : records)
    if (r.method == "dda" && r.error.empty()) {
      const Record *b = findRecord(records, r.terrain, r.raySet, "bvh", r.threads),
                   *g = findRecord(records, r.terrain, r.raySet, "grid", r.threads);
      std::string against;
      if (b && r.ratioToBvh < 1) against += "bvh ×" + fmt::format("{:.2f}", r.ratioToBvh);
      if (g && r.ratioToGrid < 1)
        against += std::string(against.empty() ? "" : ", ") + "grid ×" + fmt::format("{:.2f}", r.ratioToGrid);
      if (against.empty()) continue;
      md << "- " << r.terrain << ", " << r.raySet << " rays, " << r.threads << " thread(s): " << against << "\n";
      ++losses;
    }
  if (!losses) md << "- nowhere in this run.\n";
  md << "\n";
}

// dda16 beside dda on the main run's terrains: memory, build, height error, speed and hits.
void writeSixteenBit(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  md << "## 16-bit heights: dda16 against dda\n\n"
     << "dda16 is dda over the same terrain stored as 16-bit heights: exact where the source's samples are "
        "integers (puget1k and kauai-srtm, 16-bit PNG and SRTM: their own samples with the scaled quantization, "
        "so the surface is the float one bit for bit), otherwise quantized on purpose with "
        "`hfe::quantizeHeightsLossy` (offset = lowest height, step = relief / 65535, nearest step). Max height "
        "error: the largest |16-bit − float| height over all samples. The accuracy of dda16 is, like every "
        "method's, against bvh over the *float* terrain (grid or dda where bvh does not fit, see the reference "
        "column of the size sweep), so it shows what the quantization changes in the hits. dda16/dda: median of "
        "the per-round ratios of Mrays/s, [min, max] over the rounds.\n\n"
     << "| terrain | heights | max height error | step | B/sample dda | dda16 | build s dda | dda16 | quantize s |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  const std::string firstSet = config.run.raySets.empty() ? "camera" : config.run.raySets[0];
  std::vector<double> ratios;
  for (const std::string& t : data.terrains()) {
    const Record *d = findRecord(data.records, t, firstSet, "dda", 1),
                 *q = findRecord(data.records, t, firstSet, "dda16", 1);
    if (!d || !q) continue;
    md << "| " << t << " | " << (q->exactHeights ? "exact" : "lossy") << " | "
       << fmt::format("{:.2e}", q->maxHeightError) << " | " << fmt::format("{:.2e}", q->heightStep) << " | "
       << fmt::format("{:.2f}", d->bytesPerSample()) << " | " << fmt::format("{:.2f}", q->bytesPerSample()) << " | "
       << fmt::format("{:.3f}", d->buildSeconds) << " | " << fmt::format("{:.3f}", q->buildSeconds) << " | "
       << fmt::format("{:.3f}", q->quantizeSeconds) << " |\n";
  }
  md << "\n| terrain | rays | thr | dda Mrays/s | dda16 | dda16/dda [min, max] | dda16 hit/miss | dda hit/miss | "
        "dda16 max \\|Δt\\|/t |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& t : data.terrains())
    for (const std::string& s : config.run.raySets)
      for (int th : config.run.threads) {
        const Record *d = findRecord(data.records, t, s, "dda", th), *q = findRecord(data.records, t, s, "dda16", th);
        if (!d || !q) continue;
        ratios.push_back(q->ratioToDda);
        md << "| " << t << " | " << s << " | " << th << " | " << fmt::format("{:.2f}", d->mraysMedian) << " | "
           << fmt::format("{:.2f}", q->mraysMedian) << " | " << fmt::format("{:.3f}", q->ratioToDda) << " ["
           << fmt::format("{:.3f}", q->ratioToDdaMin) << ", " << fmt::format("{:.3f}", q->ratioToDdaMax) << "] | "
           << q->accuracy.hitMissDisagreements << " | " << d->accuracy.hitMissDisagreements << " | "
           << fmt::format("{:.1e}", q->accuracy.relDtMax) << " |\n";
      }
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    md << "\ndda16/dda over these " << ratios.size() << " rows: lowest " << fmt::format("{:.3f}", ratios.front())
       << ", median " << fmt::format("{:.3f}", ratios[ratios.size() / 2]) << ", highest "
       << fmt::format("{:.3f}", ratios.back()) << ".\n";
  }
  md << "\n";
}

std::string gibText(double bytes) { return fmt::format("{:.2f}", bytes / double(int64_t(1) << 30)); }

// Camera-ray throughput at 16385^2 against 1000^2, one thread: the issue asks for at most 1.5x.
void writeLargeThroughputCheck(std::ostream& md, const ReportData& data) {
  for (const char* m : {"dda", "dda16"}) {
    const Record *small = findRecord(data.sweep, "fbm1000", "camera", m, 1),
                 *large = findRecord(data.sweep, "fbm16385", "camera", m, 1);
    md << "- " << m << ": ";
    if (!small || !large) {
      md << "not measured at both 1000² and 16385² (--sweep-max " << data.sweepMax << ").\n";
      continue;
    }
    const double ratio = small->mraysMedian / large->mraysMedian;
    md << fmt::format("{:.2f}", small->mraysMedian) << " [" << fmt::format("{:.2f}", small->mraysMin) << ", "
       << fmt::format("{:.2f}", small->mraysMax) << "] Mrays/s at 1000², " << fmt::format("{:.2f}", large->mraysMedian)
       << " [" << fmt::format("{:.2f}", large->mraysMin) << ", " << fmt::format("{:.2f}", large->mraysMax)
       << "] at 16385²: 1000² is " << fmt::format("{:.2f}", ratio) << "× as fast (from "
       << fmt::format("{:.2f}", small->mraysMin / large->mraysMax) << " to "
       << fmt::format("{:.2f}", small->mraysMax / large->mraysMin) << "× over the repeats' ranges); target at most "
       << fmt::format("{:.1f}", LargeTargetRow::kTargetRatio)
       << "×: " << (ratio <= LargeTargetRow::kTargetRatio ? "met" : "**missed**") << ".\n";
  }
}

void writeCostVsSize(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  std::vector<SweepSize> sizes;
  for (const SweepSize& s : kSweepSizes)
    if (std::max(s.nx, s.ny) <= data.sweepMax) sizes.push_back(s);
  md << "## Cost against terrain size\n\n![ns per ray and bytes per sample against the samples](cost_vs_size.png)\n\n"
     << "fBm terrains from " << sizes.front().label() << " to " << sizes.back().label() << " (--sweep-max "
     << data.sweepMax << "), 1 thread, camera and random rays, " << config.run.rays << " each, " << config.run.repeats
     << " repeats. A method that does not fit is not attempted: its need (the bytes a sample it took at its build "
        "peak on fBm 4096², times the samples) beside what the process held would pass the memory limit ("
     << gibText(double(config.run.memoryLimit))
     << " GiB, hf_bench --memory-limit; default 70% of physical memory), "
        "or what the machine had available. ";
  if (data.notFit.empty())
    md << "Every method fitted at every size.\n\n";
  else {
    md << "Skipped, failed or not run:\n\n";
    for (const auto& n : data.notFit) md << "- " << n << "\n";
    md << "\n";
  }
  md << "Per size: terrain s = generating the fBm and making its float heightfield; quantize s = making dda16's "
        "16-bit heights from it (quantizeHeightsLossy), with their largest height error against the float heights "
        "and the quantization step (the terrains span about ±0.05 in height, 1 in x); peak = the process's resident "
        "memory over the whole size (VmHWM, reset at its start; terrain, rays and every method built); accuracy "
        "reference = the method the others' hits are compared with (bvh where it fits, else grid, else dda).\n\n"
     << "| size | samples | terrain s | quantize s | dda16 max height error (step) | peak GiB | reference |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const SweepSize& size : sizes) {
    const Record* any = nullptr;
    for (const Record& r : data.sweep)
      if (r.terrain == size.name()) {
        any = &r;
        break;
      }
    if (!any) continue;
    const Record* d16 = findRecord(data.sweep, size.name(), "camera", "dda16", 1);
    md << "| " << size.label() << " | " << fmt::format("{:.0f}", double(any->samples())) << " | "
       << fmt::format("{:.2f}", any->terrainSeconds) << " | "
       << (d16 ? fmt::format("{:.2f}", d16->quantizeSeconds) : "—") << " | "
       << (d16 ? fmt::format("{:.2e}", d16->maxHeightError) + " (" + fmt::format("{:.2e}", d16->heightStep) + ")" : "—")
       << " | " << gibText(double(any->peakProcessBytes)) << " | " << (any->reference.empty() ? "—" : any->reference)
       << " |\n";
  }
  md << "\n| size | method | camera Mrays/s [min, max] | camera ns/ray | random ns/ray | build s | bytes/sample |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const SweepSize& size : sizes)
    for (Method m : kSweepMethods) {
      const std::string t = size.name(), name = methodName(m);
      const Record *c = findRecord(data.sweep, t, "camera", name, 1), *r = findRecord(data.sweep, t, "random", name, 1);
      if (!c || !r) {
        for (const Record& x : data.sweep)
          if (x.terrain == t && x.method == name && x.raySet == "camera" && x.skipped) {
            md << "| " << size.label() << " | " << name << " | skipped: needs about " << gibText(x.neededBytes)
               << " GiB at its build peak (" << gibText(x.neededHeldBytes) << " held) | | | | |\n";
            break;
          }
        continue;
      }
      md << "| " << size.label() << " | " << name << " | " << fmt::format("{:.2f}", c->mraysMedian) << " ["
         << fmt::format("{:.2f}", c->mraysMin) << ", " << fmt::format("{:.2f}", c->mraysMax) << "] | "
         << fmt::format("{:.1f}", c->nsPerRay()) << " | " << fmt::format("{:.1f}", r->nsPerRay()) << " | "
         << fmt::format("{:.2f}", c->buildSeconds) << " | " << fmt::format("{:.2f}", c->bytesPerSample()) << " |\n";
    }
  md << "\nCamera rays at 16385² against 1000² (1 thread; 1000² from the main run):\n\n";
  writeLargeThroughputCheck(md, data);
  md << "\n";
}

void writeRenderError(std::ostream& md, const RenderErrorResult& render) {
  md << "\n## Render error against render time\n\n";
  if (render.points.empty()) {
    md << render.note << "\n\n";
    return;
  }
  md << "![render error against render time](render_error_vs_time.png)\n\n"
     << render.note << "\n\n"
     << "| scene | accel | spp | build s | render s | RMSE | relMSE |\n|---|---|---|---|---|---|---|\n";
  for (const RenderPoint& p : render.points)
    md << "| " << p.scene << " | " << p.accel << " | " << p.spp << " | " << fmt::format("{:.3f}", p.buildSeconds)
       << " | " << fmt::format("{:.3f}", p.renderSeconds) << " | " << fmt::format("{:.3e}", p.rmse) << " | "
       << fmt::format("{:.3e}", p.relMse) << " |\n";
  if (render.sixteenBit.empty()) return;
  md << "\n### Image error of 16-bit heights against float\n\n"
     << "dda16 here renders the scene with every heightfield quantized on purpose (`hfe::quantizeHeightsLossy`), "
        "and is compared with dda's render of the float scene at the same spp. The renderer's samples depend only "
        "on the pixel, so the whole difference is the quantization's. Max height error and relief in the "
        "heightfields' object space (before the scene's transforms).\n\n"
     << "| scene | spp | max height error | relief | RMSE vs float | relMSE vs float | pixels differing |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const SixteenBitImageError& e : render.sixteenBit)
    md << "| " << e.scene << " | " << e.spp << " | " << fmt::format("{:.2e}", e.maxHeightError) << " | "
       << fmt::format("{:.3g}", e.relief) << " | " << fmt::format("{:.3e}", e.rmse) << " | "
       << fmt::format("{:.3e}", e.relMse) << " | " << e.differingPixels << " of " << e.pixels << " |\n";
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
      md << " " << fmt::format("{:.2f}", r->mraysMedian) << " [" << fmt::format("{:.2f}", r->mraysMin) << ", "
         << fmt::format("{:.2f}", r->mraysMax) << "] ×" << fmt::format("{:.2f}", r->ratioToBvh) << " |";
    }
    md << "\n";
  }
}

void writeThroughput(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  md << "\n## Throughput by terrain\n\nMrays/s, median [min, max] ×bvh.\n\n";
  for (const std::string& t : data.terrains()) {
    const Record* any = nullptr;
    for (const Record& r : data.records)
      if (r.terrain == t) any = &r;
    md << "### " << t << " (" << any->nx << "×" << any->ny << ")\n\n";
    for (int th : config.run.threads) {
      md << th << " thread(s):\n\n";
      throughputTable(md, data.records, t, config.run.raySets, methodNames(config.run.methods), th);
      md << "\n";
    }
  }
}

void writeBuildAndMemory(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  md << "## Build time and memory\n\nEmbree bytes are what its device memory monitor counted as retained after "
        "the commit (the triangle and grid buffers are Embree's own), peak is the highest during the build; "
        "library bytes are hfe::heightfieldGeometryBytes (heights and cell ranges, held by the DDA geometry). "
        "bytes/sample = (Embree + library) / samples.\n\n"
     << "| terrain | method | build s | Embree MiB | peak MiB | library MiB | bytes/sample "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const std::string& t : data.terrains())
    for (const auto& m : methodNames(config.run.methods)) {
      const Record* r = findRecord(data.records, t, config.run.raySets[0], m, 1);
      if (!r) continue;
      md << "| " << t << " | " << m << " | " << fmt::format("{:.3f}", r->buildSeconds) << " | "
         << mib(double(r->embreeBytes)) << " | " << mib(double(r->embreePeakBytes)) << " | "
         << mib(double(r->libraryBytes)) << " | " << fmt::format("{:.2f}", r->bytesPerSample()) << " |\n";
    }
  md << "\nPer terrain, generating or loading it (its float heightfield made) and the process's peak resident "
        "memory while it was measured (VmHWM, reset at its start; every method built side by side):\n\n";
  for (const std::string& t : data.terrains())
    for (const Record& r : data.records)
      if (r.terrain == t) {
        md << "- " << t << ": " << fmt::format("{:.2f}", r.terrainSeconds) << " s, peak "
           << mib(double(r.peakProcessBytes)) << " MiB\n";
        break;
      }
}

void writeAccuracy(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  md << "\n## Accuracy against bvh\n\nhit/miss: one hits (or is occluded) and the other not, as a count and a "
        "fraction of the rays. primID: both hit but different triangles, not explained by a shared edge or "
        "vertex (the reference's hit point more than 1/1000 of a cell from the other triangle), count and "
        "fraction of the rays both hit; shared: those explained. |dt|/t over the rays both hit. floor is left "
        "out: it hits nothing by design.\n\n"
     << "| terrain | rays | method | hit/miss | primID | shared | max \\|dt\\|/t | 99.9% \\|dt\\|/t |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  forEachRow(config, data, methodNames(config.run.methods), [&](const Record& r) {
    if (r.method == "bvh" || !r.tracesSurface) return;
    const Accuracy& a = r.accuracy;
    md << "| " << r.terrain << " | " << r.raySet << " | " << r.method << " | " << a.hitMissDisagreements << " ("
       << fmt::format("{:.1e}", double(a.hitMissDisagreements) / double(std::max<uint64_t>(1, a.rays))) << ") | "
       << a.primIDUnexplained << " ("
       << fmt::format("{:.1e}", double(a.primIDUnexplained) / double(std::max<uint64_t>(1, a.bothHit))) << ") | "
       << a.primIDExplained << " | " << fmt::format("{:.1e}", a.relDtMax) << " | " << fmt::format("{:.1e}", a.relDtP999)
       << " |\n";
  });
}

void writeDdaStatistics(std::ostream& md, const ReportConfig& config, const ReportData& data) {
  md << "\n## DDA statistics per ray\n\nAveraged over the rays whose segment overlapped the field's box (box "
        "rays, as a fraction of the set). Triangle tests count each triangle, two per cell tested. The original "
        "report measured, on landsea-big, 9.75 cells visited and 1.01 entries into the two-triangle test per "
        "box-hitting ray, with a flat DDA (no blocks) and cell bounds: compare its cells with dda-scalar-flat's "
        "cells visited and its entries with cells passed, on the landsea-big scene rays (the scene's own "
        "camera over the 1000² sea stand-in; the original counted the 64² land's rays too). Blocks: those "
        "whose range the walk tested, per hierarchy level, finest first.\n\n"
     << "| terrain | rays | method | box rays | cells visited | cells passed | triangle tests | blocks |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  forEachRow(config, data, {"dda", "dda-scalar-nocellbounds", "dda-scalar-flat"}, [&](const Record& r) {
    if (!r.hasStats) return;
    md << "| " << r.terrain << " | " << r.raySet << " | " << r.method << " | " << fmt::format("{:.3f}", r.boxRays)
       << " | " << fmt::format("{:.2f}", r.cellsVisited) << " | " << fmt::format("{:.2f}", r.cellsPassed) << " | "
       << fmt::format("{:.2f}", r.triangleTests) << " | "
       << (r.blocksVisited.empty() ? "—" : blockVisits(r.blocksVisited)) << " |\n";
  });
}

void writeTerrains(std::ostream& md, const ReportData& data) {
  md << "\n## Terrains\n\n";
  if (!data.sceneNote.empty()) md << "landsea-big's camera rays were not measured: " << data.sceneNote << "\n\n";
  md << "Every terrain lies on the unit square (its longer side spans [0, 1]).\n\n";
  for (const std::string& d : data.descriptions) md << "- " << d << "\n";
  md << "- fbm64 … fbm512, fbm8192, fbm16385 and fbm16385x32769 (size sweep only, up to --sweep-max): fBm as "
        "above at those sizes, the longer side on [0, 1].\n";
  md << "\nRay sets: camera = a 4:3 pinhole view, 50° wide, from just outside the south edge about 14° down; "
        "topdown = a 40° view straight down from 1.5 sides above; grazing = from just above the surface, "
        "1–3° above the horizon, random azimuth; random = origins above the surface, directions uniform on the "
        "sphere; shadow = from each camera hit (bvh's) toward a point light west of the field.\n";
}

}  // namespace

void writeReportMarkdown(std::ostream& md, const ReportConfig& config, const ReportData& data,
                         const std::string& endLoadAverage, double wallSeconds) {
  writeIntro(md, config, data, endLoadAverage, wallSeconds);
  writeHeadline(md, config, data.records);
  writeTargetsMarkdown(md, evaluateTargets(data.allRecords()));
  writeTracerTargetMarkdown(md, data.tracer);
  writeSixteenBit(md, config, data);
  md << "\n## Geometric error against time per ray\n\n![geometric error against ns per "
        "ray](geometric_error_vs_time.png)\n\n"
     << "One point per terrain. bvh is the reference, so its error is 0 and sits on the floor, as does every "
        "method that agrees with it exactly.\n\n";
  writeCostVsSize(md, config, data);
  writeRenderError(md, data.render);
  writeThroughput(md, config, data);
  writeBuildAndMemory(md, config, data);
  writeAccuracy(md, config, data);
  writeDdaStatistics(md, config, data);
  writeTerrains(md, data);
}

}  // namespace hfe::bench
