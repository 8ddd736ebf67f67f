#include "bench/targets.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

namespace hfe::bench {
namespace {

const std::vector<std::string> kTerrains{"fbm1000", "fbm4096", "puget1k", "land64", "kauai-srtm"};
const std::vector<std::string> kSets{"camera", "topdown", "grazing", "random", "shadow"};
const std::vector<Method> kMethods{Method::dda(), Method::bvh(), Method::grid(), Method::floor()};

// A Mrays/s figure, or a dash where the method has none.
std::string speed(double mrays) { return mrays > 0 ? fmt::format("{:.2f}", mrays) : "-"; }

struct Tally {
  int rows = 0, met = 0, gridMet = 0;
};
Tally tally(const std::vector<TargetRow>& rows) {
  Tally t;
  for (const TargetRow& r : rows) {
    ++t.rows;
    t.met += r.met();
    t.gridMet += r.gridMet();
  }
  return t;
}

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
  run.methods = kMethods;
  return run;
}

double targetRatio(const std::string& terrain, const std::string& raySet) {
  if (terrain == "land64" || terrain == "kauai-srtm") return 1;
  return raySet == "grazing" ? 1.5 : 2;
}

std::vector<TargetRow> targetRows(const std::vector<Record>& records) {
  std::vector<int> threads;
  for (const Record& r : records)
    if (std::find(threads.begin(), threads.end(), r.threads) == threads.end()) threads.push_back(r.threads);
  std::vector<TargetRow> rows;
  for (const std::string& terrain : kTerrains)
    for (const std::string& set : kSets)
      for (int th : threads) {
        const bool present = std::any_of(records.begin(), records.end(), [&](const Record& r) {
          return r.terrain == terrain && r.raySet == set && r.threads == th;
        });
        if (!present) continue;
        TargetRow row;
        row.terrain = terrain, row.raySet = set, row.threads = th;
        row.target = targetRatio(terrain, set);
        const Record* d = findRecord(records, terrain, set, "dda", th);
        const Record* b = findRecord(records, terrain, set, "bvh", th);
        const Record* g = findRecord(records, terrain, set, "grid", th);
        const Record* f = findRecord(records, terrain, set, "floor", th);
        if (b) row.bvh = b->mraysMedian;
        if (g) row.grid = g->mraysMedian;
        if (f) row.floor = f->mraysMedian;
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

void writeTargetsTable(std::ostream& out, const std::vector<TargetRow>& rows) {
  char line[400];
  std::snprintf(line, sizeof line, "%-11s %-8s %3s %8s %8s %8s %8s %7s %6s %-6s %8s %-6s %9s %8s %6s %8s\n", "terrain",
                "rays", "thr", "dda", "bvh", "grid", "floor", "dda/bvh", "target", "", "dda/grid", "", "dda-floor",
                "hit/miss", "primID", "dt/t.max");
  out << "Traversal targets (Mrays/s medians; ratios: medians of the per-round ratios; dda-floor in ns/ray;\n"
         "hit/miss, primID not explained by a shared edge and max |dt|/t: dda against bvh)\n"
      << line;
  for (const TargetRow& r : rows) {
    if (!r.missing.empty()) {
      std::snprintf(line, sizeof line, "%-11s %-8s %3d   -- %s\n", r.terrain.c_str(), r.raySet.c_str(), r.threads,
                    r.missing.c_str());
      out << line;
      continue;
    }
    const std::string toGrid = r.ratioToGrid > 0 ? fmt::format("{:.2f}", r.ratioToGrid) : "-";
    const std::string aboveFloor = r.hasFloor ? fmt::format("{:.1f}", r.nsAboveFloor) : "-";
    std::snprintf(line, sizeof line, "%-11s %-8s %3d %8s %8s %8s %8s %7.2f %6.1f %-6s %8s %-6s %9s %8llu %6llu %8.1e\n",
                  r.terrain.c_str(), r.raySet.c_str(), r.threads, speed(r.dda).c_str(), speed(r.bvh).c_str(),
                  speed(r.grid).c_str(), speed(r.floor).c_str(), r.ratioToBvh, r.target, r.met() ? "met" : "MISSED",
                  toGrid.c_str(), r.ratioToGrid > 0 ? (r.gridMet() ? "met" : "MISSED") : "-", aboveFloor.c_str(),
                  (unsigned long long)r.accuracy.hitMissDisagreements, (unsigned long long)r.accuracy.primIDUnexplained,
                  r.accuracy.relDtMax);
    out << line;
  }
  const Tally t = tally(rows);
  out << "dda/bvh targets met: " << t.met << " of " << t.rows << "; dda >= grid: " << t.gridMet << " of " << t.rows
      << "\n";
}

void writeTargetsMarkdown(std::ostream& md, const std::vector<TargetRow>& rows) {
  const Tally t = tally(rows);
  md << "## Traversal targets\n\n"
     << "Issue 8's targets: dda at least 2× bvh on camera, topdown, random and shadow rays and 1.5× on grazing "
        "rays over fbm1000, fbm4096 and puget1k; at least 1× on every set over land64 and kauai-srtm; and at "
        "least grid everywhere. Mrays/s medians; dda/bvh and dda/grid are medians of the per-round ratios "
        "(all methods timed side by side in each round); dda−floor is the median of the per-round differences "
        "in ns per ray, what the walk costs beyond Embree's user-geometry path (floor clips each ray to the box "
        "and hits nothing). Accuracy: dda against bvh (hit/miss disagreements, primIDs not explained by a "
        "shared edge, max |Δt|/t).\n\n"
     << "Met: dda/bvh " << t.met << " of " << t.rows << ", dda ≥ grid " << t.gridMet << " of " << t.rows << ".\n\n"
     << "| terrain | rays | thr | dda | bvh | grid | floor | dda/bvh | target | | dda/grid | ≥ grid | dda−floor ns | "
        "hit/miss | primID | max \\|Δt\\|/t |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TargetRow& r : rows) {
    md << "| " << r.terrain << " | " << r.raySet << " | " << r.threads << " | ";
    if (!r.missing.empty()) {
      md << r.missing << " |";
      for (int cell = 0; cell < 12; ++cell) md << " |";
      md << "\n";
      continue;
    }
    md << speed(r.dda) << " | " << speed(r.bvh) << " | " << speed(r.grid) << " | " << speed(r.floor) << " | "
       << fmt::format("{:.2f}", r.ratioToBvh) << " | " << fmt::format("{:.1f}", r.target) << " | "
       << (r.met() ? "met" : "**missed**") << " | " << (r.ratioToGrid > 0 ? fmt::format("{:.2f}", r.ratioToGrid) : "—")
       << " | " << (r.ratioToGrid > 0 ? (r.gridMet() ? "met" : "**missed**") : "—") << " | "
       << (r.hasFloor ? fmt::format("{:.1f}", r.nsAboveFloor) : "—") << " | " << r.accuracy.hitMissDisagreements
       << " | " << r.accuracy.primIDUnexplained << " | " << fmt::format("{:.1e}", r.accuracy.relDtMax) << " |\n";
  }
  md << "\n";
}

nlohmann::ordered_json targetsJson(const std::vector<TargetRow>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  const auto orNull = [](bool has, double v) { return has ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  for (const TargetRow& r : rows) {
    nlohmann::ordered_json j;
    j["terrain"] = r.terrain;
    j["ray_set"] = r.raySet;
    j["threads"] = r.threads;
    j["target_ratio_to_bvh"] = r.target;
    if (!r.missing.empty()) {
      j["error"] = r.missing;
      out.push_back(j);
      continue;
    }
    j["mrays_per_s"] = {
        {"dda", r.dda}, {"bvh", r.bvh}, {"grid", orNull(r.grid > 0, r.grid)}, {"floor", orNull(r.floor > 0, r.floor)}};
    j["ratio_to_bvh"] = r.ratioToBvh;
    j["met"] = r.met();
    j["ratio_to_grid"] = orNull(r.ratioToGrid > 0, r.ratioToGrid);
    j["grid_met"] = r.gridMet();
    j["ns_above_floor"] = orNull(r.hasFloor, r.nsAboveFloor);
    j["accuracy_vs_bvh"] = {{"hit_miss_disagreements", r.accuracy.hitMissDisagreements},
                            {"primid_unexplained", r.accuracy.primIDUnexplained},
                            {"rel_dt_max", r.accuracy.relDtMax}};
    out.push_back(j);
  }
  return out;
}

}  // namespace hfe::bench
