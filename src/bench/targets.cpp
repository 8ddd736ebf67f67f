#include "bench/targets.h"

#include "bench/report_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

namespace hfe::bench {
namespace {

const std::vector<std::string> kTerrains{"fbm1000", "fbm4096", "puget1k", "land64", "kauai-srtm"};
const std::vector<std::string> kSets{"camera", "topdown", "grazing", "random", "shadow"};
const std::string kScalar = "dda-scalar";
// The sweep stops at 4096^2, the largest size bvh is measured at in the main run.
constexpr uint32_t kSweepLargestSide = 4096;
constexpr uint32_t kLargeSide = 16385;
const std::string kLargeSet = "camera";
// Target 8's limits, bytes a sample: float heights (dda), 16-bit heights (dda16).
const std::vector<std::pair<std::string, double>> kMemoryLimits{{"dda", 4.5}, {"dda16", 2.5}};

const std::string& largeTerrain() {
  static const std::string name = fbmTerrain(kLargeSide).name;
  return name;
}

// A Mrays/s figure, or a dash where the method has none.
std::string speed(double mrays) { return mrays > 0 ? fmt::format("{:.2f}", mrays) : "-"; }

// Met and rows of one table.
struct Tally {
  int rows = 0, met = 0;
};
template <class Row, class Met>
Tally tally(const std::vector<Row>& rows, Met met) {
  Tally t;
  for (const Row& r : rows) ++t.rows, t.met += met(r);
  return t;
}
std::string of(Tally t) { return std::to_string(t.met) + " of " + std::to_string(t.rows); }

// The thread counts of the records, in the order first seen.
std::vector<int> threadCounts(const std::vector<Record>& records) {
  std::vector<int> threads;
  for (const Record& r : records)
    if (std::find(threads.begin(), threads.end(), r.threads) == threads.end()) threads.push_back(r.threads);
  return threads;
}

bool hasAny(const std::vector<Record>& records, const std::string& terrain, const std::string& set, int threads) {
  return std::any_of(records.begin(), records.end(),
                     [&](const Record& r) { return r.terrain == terrain && r.raySet == set && r.threads == threads; });
}

// The error of a terrain, set, method and thread count's record without figures, or that it is absent.
std::string whyNoFigures(const std::vector<Record>& records, const std::string& terrain, const std::string& set,
                         const std::string& method, int threads) {
  for (const Record& r : records)
    if (r.terrain == terrain && r.raySet == set && r.method == method && r.threads == threads && !r.error.empty())
      return method + ": " + r.error;
  return method + " has no figures (not run)";
}

std::vector<uint32_t> sweepSides() {
  std::vector<uint32_t> sides;
  for (const SweepSize& s : kSweepSizes)
    if (s.nx == s.ny && s.nx <= kSweepLargestSide) sides.push_back(s.nx);
  return sides;
}

std::vector<SweepTargetRow> sweepRows(const std::vector<Record>& records) {
  std::vector<SweepTargetRow> rows;
  const std::vector<int> threads = threadCounts(records);
  for (uint32_t side : sweepSides())
    for (const std::string& set : kSweepSets)
      for (int th : threads) {
        const std::string terrain = fbmTerrain(side).name;
        if (!hasAny(records, terrain, set, th)) continue;
        SweepTargetRow row;
        row.terrain = terrain, row.raySet = set, row.side = side, row.threads = th;
        const Record* d = findRecord(records, terrain, set, "dda", th);
        const Record* b = findRecord(records, terrain, set, "bvh", th);
        if (!d || !b)
          row.missing = whyNoFigures(records, terrain, set, d ? "bvh" : "dda", th);
        else
          row.ddaNs = d->nsPerRay(), row.bvhNs = b->nsPerRay(), row.ratioToBvh = d->ratioToBvh;
        rows.push_back(row);
      }
  return rows;
}

// One row per terrain and DDA method of target 8, in the order the records have them.
std::vector<MemoryTargetRow> memoryRows(const std::vector<Record>& records) {
  std::vector<MemoryTargetRow> rows;
  for (const Record& r : records)
    for (const auto& [method, limit] : kMemoryLimits) {
      if (r.method != method) continue;
      // A structured binding is not capturable before C++20 (clang 14 refuses it): captured by name.
      auto it = std::find_if(rows.begin(), rows.end(), [&r, &name = method](const MemoryTargetRow& m) {
        return m.terrain == r.terrain && m.method == name;
      });
      if (it == rows.end()) {
        MemoryTargetRow row;
        row.terrain = r.terrain, row.method = method, row.nx = r.nx, row.ny = r.ny, row.limit = limit;
        rows.push_back(row);
        it = rows.end() - 1;
      }
      // Every record of a build holds the same bytes; one with figures settles it.
      if (r.error.empty())
        it->bytesPerSample = r.bytesPerSample(), it->missing.clear();
      else if (it->bytesPerSample == 0)
        it->missing = r.error;
    }
  return rows;
}

std::vector<LargeTargetRow> largeRows(const std::vector<Record>& records) {
  std::vector<LargeTargetRow> rows;
  for (int th : threadCounts(records)) {
    if (!hasAny(records, largeTerrain(), kLargeSet, th)) continue;
    LargeTargetRow row;
    row.threads = th;
    const Record* small = findRecord(records, "fbm1000", kLargeSet, "dda", th);
    const Record* large = findRecord(records, largeTerrain(), kLargeSet, "dda", th);
    if (!small || !large)
      row.missing = whyNoFigures(records, small ? largeTerrain() : "fbm1000", kLargeSet, "dda", th);
    else
      row.small = small->mraysMedian, row.large = large->mraysMedian, row.ratio = row.small / row.large;
    rows.push_back(row);
  }
  if (rows.empty()) {
    LargeTargetRow row;
    row.missing = largeTerrain() + " not measured in this run (hf_bench --targets --big, or --report --sweep-max " +
                  std::to_string(kLargeSide) + ")";
    rows.push_back(row);
  }
  return rows;
}

const char* verdict(bool met) { return met ? "met" : "MISSED"; }
const char* mdVerdict(bool met) { return met ? "met" : "**missed**"; }

}  // namespace

RunConfig targetRun(const RunConfig& base, const std::filesystem::path& shared, std::vector<std::string>* missing) {
  RunConfig run = base;
  run.terrains.clear();
  const std::vector<TerrainSpec> available = defaultTerrains(shared);
  for (const std::string& name : kTerrains) {
    const auto it =
        std::find_if(available.begin(), available.end(), [&](const TerrainSpec& s) { return s.name == name; });
    if (it != available.end()) run.terrains.push_back(*it);
  }
  // defaultTerrains leaves out the files it does not find.
  for (const std::string& name : kTerrains)
    if (std::none_of(run.terrains.begin(), run.terrains.end(), [&](const TerrainSpec& s) { return s.name == name; }))
      missing->push_back(name + ": its file is not in " + shared.string());
  run.raySets = kSets;
  // dda16 for target 8's 16-bit bytes a sample; dda-scalar to show what the wide tree earned.
  run.methods = {Method::dda(), Method::dda16(), parseMethod(kScalar), Method::bvh(), Method::grid(), Method::floor()};
  return run;
}

RunConfig targetSweepRun(const RunConfig& main) {
  RunConfig run = main;
  run.terrains.clear();
  for (uint32_t side : sweepSides()) {
    const TerrainSpec spec = fbmTerrain(side);
    if (std::none_of(main.terrains.begin(), main.terrains.end(),
                     [&](const TerrainSpec& s) { return s.name == spec.name; }))
      run.terrains.push_back(spec);
  }
  run.raySets = kSweepSets;
  run.methods = {Method::dda(), Method::bvh()};
  run.ddaStats = false;
  return run;
}

RunConfig targetLargeRun(const RunConfig& main) {
  RunConfig run = main;
  run.terrains = {fbmTerrain(kLargeSide)};
  run.raySets = {kLargeSet};
  run.methods = {Method::dda()};
  run.reference = Method::dda();
  run.ddaStats = false;
  return run;
}

std::vector<Record> runTargets(const RunConfig& main, bool large, RTCDevice device, util::MemoryMonitor& monitor) {
  main.log("== main run");
  std::vector<Record> records = runBenchmark(main, device, monitor);
  main.log("== size sweep");
  for (Record& r : runBenchmark(targetSweepRun(main), device, monitor)) records.push_back(std::move(r));
  if (large) {
    main.log("== " + largeTerrain());
    for (Record& r : runBenchmark(targetLargeRun(main), device, monitor)) records.push_back(std::move(r));
  }
  return records;
}

double targetRatio(const std::string& terrain, const std::string& raySet) {
  if (terrain == "land64" || terrain == "kauai-srtm") return 1;
  return raySet == "grazing" ? 1.5 : 2;
}

std::vector<TargetRow> targetRows(const std::vector<Record>& records) {
  const std::vector<int> threads = threadCounts(records);
  std::vector<TargetRow> rows;
  for (const std::string& terrain : kTerrains)
    for (const std::string& set : kSets)
      for (int th : threads) {
        if (!hasAny(records, terrain, set, th)) continue;
        TargetRow row;
        row.terrain = terrain, row.raySet = set, row.threads = th;
        row.target = targetRatio(terrain, set);
        const Record* d = findRecord(records, terrain, set, "dda", th);
        const Record* b = findRecord(records, terrain, set, "bvh", th);
        const Record* g = findRecord(records, terrain, set, "grid", th);
        const Record* f = findRecord(records, terrain, set, "floor", th);
        const Record* s = findRecord(records, terrain, set, kScalar, th);
        if (b) row.bvh = b->mraysMedian;
        if (g) row.grid = g->mraysMedian;
        if (f) row.floor = f->mraysMedian;
        if (s) row.ddaScalar = s->mraysMedian, row.scalarToBvh = b ? s->ratioToBvh : 0;
        if (!d || !b) {
          row.missing = std::string(d ? "bvh" : "dda") + " has no figures (not run, or it failed to build)";
          rows.push_back(row);
          continue;
        }
        row.dda = d->mraysMedian;
        row.ratioToBvh = d->ratioToBvh;
        row.ratioToGrid = g ? d->ratioToGrid : 0;
        row.hasFloor = f && d->hasFloor;
        row.nsAboveFloor = d->nsAboveFloor;
        row.accuracy = d->accuracy;
        rows.push_back(row);
      }
  return rows;
}

Targets evaluateTargets(const std::vector<Record>& records) {
  return {targetRows(records), sweepRows(records), memoryRows(records), largeRows(records)};
}

void writeTargetsTable(std::ostream& out, const Targets& targets) {
  char line[400];
  std::snprintf(line, sizeof line, "%-11s %-8s %3s %8s %8s %8s %8s %8s %7s %6s %-6s %8s %-6s %7s %9s %8s %6s %8s\n",
                "terrain", "rays", "thr", "dda", "bvh", "grid", "floor", "scalar", "dda/bvh", "target", "", "dda/grid",
                "", "scl/bvh", "dda-floor", "hit/miss", "primID", "dt/t.max");
  out << "Traversal targets 1-3 (Mrays/s medians; ratios: medians of the per-round ratios; scalar: dda-scalar,\n"
         "the 2D-DDA walk; dda-floor in ns/ray; hit/miss, primID not explained by a shared edge and max |dt|/t:\n"
         "dda against bvh)\n"
      << line;
  for (const TargetRow& r : targets.rays) {
    if (!r.missing.empty()) {
      std::snprintf(line, sizeof line, "%-11s %-8s %3d   -- %s\n", r.terrain.c_str(), r.raySet.c_str(), r.threads,
                    r.missing.c_str());
      out << line;
      continue;
    }
    const std::string toGrid = r.ratioToGrid > 0 ? fmt::format("{:.2f}", r.ratioToGrid) : "-";
    const std::string scalar = r.scalarToBvh > 0 ? fmt::format("{:.2f}", r.scalarToBvh) : "-";
    const std::string aboveFloor = r.hasFloor ? fmt::format("{:.1f}", r.nsAboveFloor) : "-";
    std::snprintf(line, sizeof line,
                  "%-11s %-8s %3d %8s %8s %8s %8s %8s %7.2f %6.1f %-6s %8s %-6s %7s %9s %8llu %6llu %8.1e\n",
                  r.terrain.c_str(), r.raySet.c_str(), r.threads, speed(r.dda).c_str(), speed(r.bvh).c_str(),
                  speed(r.grid).c_str(), speed(r.floor).c_str(), speed(r.ddaScalar).c_str(), r.ratioToBvh, r.target,
                  verdict(r.met()), toGrid.c_str(), r.ratioToGrid > 0 ? verdict(r.gridMet()) : "-", scalar.c_str(),
                  aboveFloor.c_str(), (unsigned long long)r.accuracy.hitMissDisagreements,
                  (unsigned long long)r.accuracy.primIDUnexplained, r.accuracy.relDtMax);
    out << line;
  }
  out << "dda/bvh targets met: " << of(tally(targets.rays, [](const TargetRow& r) { return r.met(); }))
      << "; dda >= grid: " << of(tally(targets.rays, [](const TargetRow& r) { return r.gridMet(); })) << "\n";

  out << "\nTarget 4, size sweep: dda's ns/ray at most bvh's (dda/bvh: median of the per-round ratios, >= 1)\n";
  std::snprintf(line, sizeof line, "%-11s %-8s %3s %9s %9s %7s\n", "terrain", "rays", "thr", "dda ns", "bvh ns",
                "dda/bvh");
  out << line;
  for (const SweepTargetRow& r : targets.sweep) {
    if (!r.missing.empty())
      std::snprintf(line, sizeof line, "%-11s %-8s %3d   -- %s\n", r.terrain.c_str(), r.raySet.c_str(), r.threads,
                    r.missing.c_str());
    else
      std::snprintf(line, sizeof line, "%-11s %-8s %3d %9.1f %9.1f %7.2f %s\n", r.terrain.c_str(), r.raySet.c_str(),
                    r.threads, r.ddaNs, r.bvhNs, r.ratioToBvh, verdict(r.met()));
    out << line;
  }
  out << "dda ns/ray <= bvh's: " << of(tally(targets.sweep, [](const SweepTargetRow& r) { return r.met(); })) << "\n";

  out << "\nTarget 8, memory: bytes a sample of the whole geometry, at most 4.5 for dda (float heights) and 2.5\n"
         "for dda16 (16-bit); grids of at most 128 cells a side exempt\n";
  std::snprintf(line, sizeof line, "%-15s %-11s %-6s %8s %5s\n", "terrain", "size", "method", "B/sample", "limit");
  out << line;
  int exempt = 0;
  for (const MemoryTargetRow& r : targets.memory) {
    exempt += r.exempt();
    const std::string size = std::to_string(r.nx) + "x" + std::to_string(r.ny);
    if (!r.missing.empty())
      std::snprintf(line, sizeof line, "%-15s %-11s %-6s   -- %s\n", r.terrain.c_str(), size.c_str(), r.method.c_str(),
                    r.missing.c_str());
    else
      std::snprintf(line, sizeof line, "%-15s %-11s %-6s %8.2f %5.1f %s\n", r.terrain.c_str(), size.c_str(),
                    r.method.c_str(), r.bytesPerSample, r.limit, r.exempt() ? "exempt" : verdict(r.met()));
    out << line;
  }
  out << "bytes a sample within the limit: "
      << of(tally(targets.memory, [](const MemoryTargetRow& r) { return r.met(); })) << " (" << exempt << " exempt)\n";

  out << "\nTarget 9: dda's camera rays over " << largeTerrain() << " within "
      << fmt::format("{:.1f}", LargeTargetRow::kTargetRatio)
      << "x of its throughput over fbm1000 (ratio of the two Mrays/s medians)\n";
  std::snprintf(line, sizeof line, "%3s %8s %9s %7s\n", "thr", "fbm1000", largeTerrain().c_str(), "ratio");
  out << line;
  for (const LargeTargetRow& r : targets.large) {
    if (!r.missing.empty())
      std::snprintf(line, sizeof line, "%3d   -- %s\n", r.threads, r.missing.c_str());
    else
      std::snprintf(line, sizeof line, "%3d %8.2f %9.2f %7.2f %s\n", r.threads, r.small, r.large, r.ratio,
                    verdict(r.met()));
    out << line;
  }
  out << largeTerrain() << " within " << fmt::format("{:.1f}", LargeTargetRow::kTargetRatio)
      << "x: " << of(tally(targets.large, [](const LargeTargetRow& r) { return r.met(); })) << "\n";
}

void writeTargetsMarkdown(std::ostream& md, const Targets& targets) {
  const Tally met = tally(targets.rays, [](const TargetRow& r) { return r.met(); });
  const Tally gridMet = tally(targets.rays, [](const TargetRow& r) { return r.gridMet(); });
  md << "## Traversal targets\n\n"
     << "Issue 18's targets, 1 thread and all threads. 1: dda at least 2× bvh on camera, topdown, random and "
        "shadow rays and 1.5× on grazing rays over fbm1000, fbm4096 and puget1k; 2: at least 1× on every set "
        "over land64 and kauai-srtm; 3: at least grid everywhere. Mrays/s medians; dda/bvh, dda/grid and "
        "dda-scalar/bvh are medians of the per-round ratios (all methods timed side by side in each round); "
        "dda-scalar is the 2D-DDA walk the wide tree replaced; dda−floor is the median of the per-round "
        "differences in ns per ray, what the walk costs beyond Embree's user-geometry path (floor clips each "
        "ray to the box and hits nothing). Accuracy: dda against bvh (hit/miss disagreements, primIDs not "
        "explained by a shared edge, max |Δt|/t).\n\n"
     << "Met: dda/bvh " << of(met) << ", dda ≥ grid " << of(gridMet) << ".\n\n"
     << "| terrain | rays | thr | dda | bvh | grid | floor | dda-scalar | dda/bvh | target | | dda/grid | ≥ grid | "
        "dda-scalar/bvh | dda−floor ns | hit/miss | primID | max \\|Δt\\|/t |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TargetRow& r : targets.rays) {
    md << "| " << r.terrain << " | " << r.raySet << " | " << r.threads << " | ";
    if (!r.missing.empty()) {
      md << r.missing << " |";
      for (int cell = 0; cell < 14; ++cell) md << " |";
      md << "\n";
      continue;
    }
    md << speed(r.dda) << " | " << speed(r.bvh) << " | " << speed(r.grid) << " | " << speed(r.floor) << " | "
       << speed(r.ddaScalar) << " | " << fmt::format("{:.2f}", r.ratioToBvh) << " | " << fmt::format("{:.1f}", r.target)
       << " | " << mdVerdict(r.met()) << " | " << (r.ratioToGrid > 0 ? fmt::format("{:.2f}", r.ratioToGrid) : "—")
       << " | " << (r.ratioToGrid > 0 ? mdVerdict(r.gridMet()) : "—") << " | "
       << (r.scalarToBvh > 0 ? fmt::format("{:.2f}", r.scalarToBvh) : "—") << " | "
       << (r.hasFloor ? fmt::format("{:.1f}", r.nsAboveFloor) : "—") << " | " << r.accuracy.hitMissDisagreements
       << " | " << r.accuracy.primIDUnexplained << " | " << fmt::format("{:.1e}", r.accuracy.relDtMax) << " |\n";
  }

  md << "\n### Size sweep (target 4)\n\n"
     << "dda's ns a ray at most bvh's at every fBm size from 64² to 4096², camera and random rays: the median of "
        "the per-round dda/bvh ratios at least 1. Met: "
     << of(tally(targets.sweep, [](const SweepTargetRow& r) { return r.met(); })) << ".\n\n"
     << "| terrain | rays | thr | dda ns/ray | bvh ns/ray | dda/bvh | |\n|---|---|---|---|---|---|---|\n";
  for (const SweepTargetRow& r : targets.sweep) {
    md << "| " << r.terrain << " | " << r.raySet << " | " << r.threads << " | ";
    if (!r.missing.empty())
      md << r.missing << " | | | |\n";
    else
      md << fmt::format("{:.1f}", r.ddaNs) << " | " << fmt::format("{:.1f}", r.bvhNs) << " | "
         << fmt::format("{:.2f}", r.ratioToBvh) << " | " << mdVerdict(r.met()) << " |\n";
  }

  int exempt = 0;
  for (const MemoryTargetRow& r : targets.memory) exempt += r.exempt();
  md << "\n### Memory (target 8)\n\n"
     << "Bytes a height sample of the whole geometry, (hfe::heightfieldGeometryBytes: heights, trees and the "
        "rest the library holds, plus Embree's bytes for the scene) / samples: at most 4.5 for float heights "
        "(dda) and 2.5 for 16-bit heights (dda16). Grids of at most "
     << MemoryTargetRow::kExemptCells
     << " cells a side are exempt. Met: " << of(tally(targets.memory, [](const MemoryTargetRow& r) { return r.met(); }))
     << " (" << exempt << " exempt).\n\n"
     << "| terrain | size | method | B/sample | limit | |\n|---|---|---|---|---|---|\n";
  for (const MemoryTargetRow& r : targets.memory) {
    md << "| " << r.terrain << " | " << r.nx << "×" << r.ny << " | " << r.method << " | ";
    if (!r.missing.empty())
      md << r.missing << " | | |\n";
    else
      md << fmt::format("{:.2f}", r.bytesPerSample) << " | " << fmt::format("{:.1f}", r.limit) << " | "
         << (r.exempt() ? "exempt" : mdVerdict(r.met())) << " |\n";
  }

  md << "\n### fBm 16385² against 1000² (target 9)\n\n"
     << "dda's camera rays over " << largeTerrain() << " within " << fmt::format("{:.1f}", LargeTargetRow::kTargetRatio)
     << "× of its throughput over fbm1000, in the same run: fbm1000's Mrays/s median over " << largeTerrain()
     << "'s (the terrains are timed one after the other, not side by side).\n\n"
     << "| thr | fbm1000 Mrays/s | " << largeTerrain() << " | ratio | |\n|---|---|---|---|---|\n";
  for (const LargeTargetRow& r : targets.large) {
    if (!r.missing.empty())
      md << "| " << (r.threads ? std::to_string(r.threads) : "—") << " | " << r.missing << " | | | |\n";
    else
      md << "| " << r.threads << " | " << fmt::format("{:.2f}", r.small) << " | " << fmt::format("{:.2f}", r.large)
         << " | " << fmt::format("{:.2f}", r.ratio) << " | " << mdVerdict(r.met()) << " |\n";
  }
  md << "\n";
}

nlohmann::ordered_json targetsJson(const Targets& targets) {
  using json = nlohmann::ordered_json;
  const auto orNull = [](bool has, double v) { return has ? json(v) : json(); };
  json rays = json::array();
  for (const TargetRow& r : targets.rays) {
    json j;
    j["terrain"] = r.terrain;
    j["ray_set"] = r.raySet;
    j["threads"] = r.threads;
    j["target_ratio_to_bvh"] = r.target;
    if (!r.missing.empty()) {
      j["error"] = r.missing;
      rays.push_back(j);
      continue;
    }
    j["mrays_per_s"] = {{"dda", r.dda},
                        {"bvh", r.bvh},
                        {"grid", orNull(r.grid > 0, r.grid)},
                        {"floor", orNull(r.floor > 0, r.floor)},
                        {"dda_scalar", orNull(r.ddaScalar > 0, r.ddaScalar)}};
    j["ratio_to_bvh"] = r.ratioToBvh;
    j["met"] = r.met();
    j["ratio_to_grid"] = orNull(r.ratioToGrid > 0, r.ratioToGrid);
    j["grid_met"] = r.gridMet();
    j["dda_scalar_ratio_to_bvh"] = orNull(r.scalarToBvh > 0, r.scalarToBvh);
    j["ns_above_floor"] = orNull(r.hasFloor, r.nsAboveFloor);
    j["accuracy_vs_bvh"] = {{"hit_miss_disagreements", r.accuracy.hitMissDisagreements},
                            {"primid_unexplained", r.accuracy.primIDUnexplained},
                            {"rel_dt_max", r.accuracy.relDtMax}};
    rays.push_back(j);
  }
  json sweep = json::array();
  for (const SweepTargetRow& r : targets.sweep) {
    json j{{"terrain", r.terrain}, {"ray_set", r.raySet}, {"side", r.side}, {"threads", r.threads}};
    if (!r.missing.empty())
      j["error"] = r.missing;
    else
      j["dda_ns_per_ray"] = r.ddaNs, j["bvh_ns_per_ray"] = r.bvhNs, j["ratio_to_bvh"] = r.ratioToBvh;
    j["met"] = r.met();
    sweep.push_back(j);
  }
  json memory = json::array();
  for (const MemoryTargetRow& r : targets.memory) {
    json j{
        {"terrain", r.terrain}, {"nx", r.nx}, {"ny", r.ny}, {"method", r.method}, {"limit_bytes_per_sample", r.limit}};
    if (!r.missing.empty())
      j["error"] = r.missing;
    else
      j["bytes_per_sample"] = r.bytesPerSample;
    j["exempt"] = r.exempt();
    j["met"] = r.met();
    memory.push_back(j);
  }
  json large = json::array();
  for (const LargeTargetRow& r : targets.large) {
    json j{{"threads", r.threads > 0 ? json(r.threads) : json()}, {"target_ratio", LargeTargetRow::kTargetRatio}};
    if (!r.missing.empty())
      j["error"] = r.missing;
    else
      j["fbm1000_mrays_per_s"] = r.small, j[largeTerrain() + "_mrays_per_s"] = r.large, j["ratio"] = r.ratio;
    j["met"] = r.met();
    large.push_back(j);
  }
  return {{"rays", rays}, {"sweep", sweep}, {"memory", memory}, {"large", large}};
}

}  // namespace hfe::bench
