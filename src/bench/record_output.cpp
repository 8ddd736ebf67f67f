#include "bench/record_output.h"

#include <hfembree/hfembree.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace hfe::bench {
namespace {

std::ofstream openOutput(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write " + path);
  return out;
}

double fraction(uint64_t count, uint64_t of) { return of ? double(count) / double(of) : 0.0; }

nlohmann::ordered_json toJson(const Record& r) {
  nlohmann::ordered_json j;
  j["terrain"] = r.terrain;
  j["nx"] = r.nx;
  j["ny"] = r.ny;
  j["samples"] = r.samples();
  j["ray_set"] = r.raySet;
  j["rays"] = r.rays;
  j["method"] = r.method;
  j["threads"] = r.threads;
  j["terrain_s"] = r.terrainSeconds;
  j["peak_process_bytes"] = r.peakProcessBytes;
  if (!r.error.empty()) {
    j["error"] = r.error;
    j["skipped"] = r.skipped;
    if (r.skipped) j["needed_bytes"] = {{"build_peak", r.neededBytes}, {"held", r.neededHeldBytes}};
    return j;
  }
  j["repeats"] = r.repeats;
  j["mrays_per_s"] = {{"median", r.mraysMedian}, {"min", r.mraysMin}, {"max", r.mraysMax}};
  j["ns_per_ray"] = r.nsPerRay();
  j["ratio_to_bvh"] = r.ratioToBvh > 0 ? nlohmann::ordered_json(r.ratioToBvh) : nlohmann::ordered_json();
  j["ratio_to_grid"] = r.ratioToGrid > 0 ? nlohmann::ordered_json(r.ratioToGrid) : nlohmann::ordered_json();
  j["ratio_to_dda"] =
      r.ratioToDda > 0
          ? nlohmann::ordered_json({{"median", r.ratioToDda}, {"min", r.ratioToDdaMin}, {"max", r.ratioToDdaMax}})
          : nlohmann::ordered_json();
  j["ns_above_floor"] = r.hasFloor ? nlohmann::ordered_json(r.nsAboveFloor) : nlohmann::ordered_json();
  j["build_s"] = r.buildSeconds;
  j["memory"] = {{"embree_bytes", r.embreeBytes},
                 {"embree_peak_bytes", r.embreePeakBytes},
                 {"library_bytes", r.libraryBytes},
                 {"bytes_per_sample", r.bytesPerSample()}};
  // Against the float terrain: 0 and exact for every method but a lossy dda16.
  j["heights"] = {{"exact", r.exactHeights},
                  {"max_error", r.maxHeightError},
                  {"step", r.heightStep > 0 ? nlohmann::ordered_json(r.heightStep) : nlohmann::ordered_json()},
                  {"quantize_s", r.quantizeSeconds}};
  // floor hits nothing by design: null, so that no summary counts its misses as disagreements.
  j["traces_surface"] = r.tracesSurface;
  const Accuracy& a = r.accuracy;
  if (!r.tracesSurface)
    j["accuracy"] = nullptr;
  else
    j["accuracy"] = {{"reference", r.reference},
                     {"rays", a.rays},
                     {"both_hit", a.bothHit},
                     {"hit_miss_disagreements", a.hitMissDisagreements},
                     {"hit_miss_fraction", fraction(a.hitMissDisagreements, a.rays)},
                     {"primid_unexplained", a.primIDUnexplained},
                     {"primid_unexplained_fraction", fraction(a.primIDUnexplained, a.bothHit)},
                     {"primid_shared_edge", a.primIDExplained},
                     {"primid_shared_edge_fraction", fraction(a.primIDExplained, a.bothHit)},
                     {"rel_dt_max", a.relDtMax},
                     {"rel_dt_p999", a.relDtP999}};
  if (r.hasStats)
    j["dda_stats"] = {{"box_rays_fraction", r.boxRays},
                      {"cells_visited_per_ray", r.cellsVisited},
                      {"cells_passed_per_ray", r.cellsPassed},
                      {"triangle_tests_per_ray", r.triangleTests},
                      {"blocks_visited_per_ray", r.blocksVisited}};
  return j;
}

std::string humanBytes(double b) {
  if (b >= 1 << 30) return fmt::format("{:.2f}G", b / (1 << 30));
  if (b >= 1 << 20) return fmt::format("{:.1f}M", b / (1 << 20));
  return fmt::format("{:.0f}k", b / 1024);
}

}  // namespace

std::string blockVisits(const std::vector<double>& perLevel) { return fmt::format("{:.1f}", fmt::join(perLevel, "/")); }

void writeTable(std::ostream& out, const std::vector<Record>& records) {
  char line[480];
  // ns>floor: ns/ray above floor's (negative: faster than a user geometry can be); blk: blocks tested per
  // ray, finest level first.
  std::snprintf(line, sizeof line,
                "%-14s %-8s %-16s %3s %8s %17s %6s %6s %8s %8s %7s %6s %7s %8s %8s %8s %9s %6s %6s %s\n", "terrain",
                "rays", "method", "thr", "Mray/s", "[min, max]", "x bvh", "x dda", "ns/ray", "ns>floor", "build",
                "B/smp", "mem", "hit/miss", "primID", "dt/t.max", "dt/t.999", "cells", "tests", "blk");
  out << line;
  for (const Record& r : records) {
    if (!r.error.empty()) {
      std::snprintf(line, sizeof line, "%-14s %-8s %-16s %3d   -- %s\n", r.terrain.c_str(), r.raySet.c_str(),
                    r.method.c_str(), r.threads, r.error.c_str());
      out << line;
      continue;
    }
    char range[40], floor[16] = "-", toBvh[16] = "-", toDda[16] = "-", stats[120] = "     -      - -",
                    accuracy[64] = "     n/a      n/a      n/a       n/a";
    std::snprintf(range, sizeof range, "[%.2f, %.2f]", r.mraysMin, r.mraysMax);
    if (r.hasFloor && r.tracesSurface) std::snprintf(floor, sizeof floor, "%.1f", r.nsAboveFloor);
    if (r.ratioToBvh > 0) std::snprintf(toBvh, sizeof toBvh, "%.2f", r.ratioToBvh);
    if (r.ratioToDda > 0) std::snprintf(toDda, sizeof toDda, "%.2f", r.ratioToDda);
    if (r.hasStats)
      std::snprintf(stats, sizeof stats, "%6.2f %6.2f %s", r.cellsVisited, r.triangleTests,
                    r.blocksVisited.empty() ? "-" : blockVisits(r.blocksVisited).c_str());
    if (r.tracesSurface)
      std::snprintf(accuracy, sizeof accuracy, "%8llu %8llu %8.1e %9.1e",
                    (unsigned long long)r.accuracy.hitMissDisagreements,
                    (unsigned long long)r.accuracy.primIDUnexplained, r.accuracy.relDtMax, r.accuracy.relDtP999);
    std::snprintf(line, sizeof line, "%-14s %-8s %-16s %3d %8.3f %17s %6s %6s %8.1f %8s %6.2fs %6.1f %7s %s %s\n",
                  r.terrain.c_str(), r.raySet.c_str(), r.method.c_str(), r.threads, r.mraysMedian, range, toBvh, toDda,
                  r.nsPerRay(), floor, r.buildSeconds, r.bytesPerSample(),
                  humanBytes(double(r.embreeBytes + r.libraryBytes)).c_str(), accuracy, stats);
    out << line;
  }
}

void writeTerrainSummary(std::ostream& out, const std::vector<Record>& records) {
  std::vector<std::string> terrains;
  for (const Record& r : records)
    if (std::find(terrains.begin(), terrains.end(), r.terrain) == terrains.end()) terrains.push_back(r.terrain);
  char line[480];
  for (const std::string& t : terrains) {
    const auto first = std::find_if(records.begin(), records.end(), [&](const Record& r) { return r.terrain == t; });
    std::snprintf(line, sizeof line,
                  "%s (%ux%u, %.3gM samples): generated or loaded in %.2f s, peak process memory %.2f GiB", t.c_str(),
                  first->nx, first->ny, double(first->samples()) * 1e-6, first->terrainSeconds,
                  double(first->peakProcessBytes) / double(1 << 30));
    out << line << (first->reference.empty() ? "" : ", accuracy against " + first->reference) << "\n";
    // One line per method: the same for every ray set and thread count.
    std::vector<std::string> done;
    for (const Record& r : records) {
      if (r.terrain != t || std::find(done.begin(), done.end(), r.method) != done.end()) continue;
      done.push_back(r.method);
      if (!r.error.empty()) {
        out << "  " << r.method << ": " << r.error << "\n";
        continue;
      }
      std::snprintf(line, sizeof line, "  %-16s build %8.3f s, %6.2f B/sample, %s", r.method.c_str(), r.buildSeconds,
                    r.bytesPerSample(), humanBytes(double(r.embreeBytes + r.libraryBytes)).c_str());
      out << line;
      if (r.heightStep > 0) {
        std::snprintf(line, sizeof line, "; 16-bit heights %s, max error %.3g (step %.3g), quantized in %.2f s",
                      r.exactHeights ? "exact" : "lossy", r.maxHeightError, r.heightStep, r.quantizeSeconds);
        out << line;
      }
      out << "\n";
    }
  }
}

void writeJson(const std::string& path, const Machine& machine, const std::string& command,
               const std::vector<Record>& records, const nlohmann::ordered_json& extra) {
  nlohmann::ordered_json j;
  j["machine"] = {{"cpu_model", machine.cpuModel}, {"cores", machine.cores},
                  {"memory", machine.memory},      {"os", machine.os},
                  {"compiler", machine.compiler},  {"embree_version", machine.embreeVersion},
                  {"date", machine.date},          {"load_average", machine.loadAverage}};
  j["command"] = command;
  for (const auto& [key, value] : extra.items()) j[key] = value;
  j["records"] = nlohmann::ordered_json::array();
  for (const Record& r : records) j["records"].push_back(toJson(r));
  openOutput(path) << j.dump(1) << "\n";
}

void writeCsv(const std::string& path, const std::vector<Record>& records) {
  std::ofstream out = openOutput(path);
  out << "terrain,nx,ny,ray_set,rays,method,threads,repeats,mrays_median,mrays_min,mrays_max,ns_per_ray,"
         "ratio_to_bvh,ratio_to_grid,ns_above_floor,build_s,embree_bytes,embree_peak_bytes,library_bytes,"
         "bytes_per_sample,both_hit,hit_miss_disagreements,primid_unexplained,primid_shared_edge,rel_dt_max,"
         "rel_dt_p999,box_rays_fraction,cells_visited_per_ray,cells_passed_per_ray,triangle_tests_per_ray,"
         "blocks_visited_per_ray,reference,ratio_to_dda,ratio_to_dda_min,ratio_to_dda_max,exact_heights,"
         "max_height_error,height_step,quantize_s,terrain_s,peak_process_bytes,skipped,needed_bytes,error\n";
  out.precision(9);
  for (const Record& r : records) {
    const Accuracy& a = r.accuracy;
    out << r.terrain << ',' << r.nx << ',' << r.ny << ',' << r.raySet << ',' << r.rays << ',' << r.method << ','
        << r.threads << ',' << r.repeats << ',' << r.mraysMedian << ',' << r.mraysMin << ',' << r.mraysMax << ','
        << r.nsPerRay() << ',' << r.ratioToBvh << ',' << r.ratioToGrid << ',';
    if (r.hasFloor) out << r.nsAboveFloor;
    out << ',' << r.buildSeconds << ',' << r.embreeBytes << ',' << r.embreePeakBytes << ',' << r.libraryBytes << ','
        << r.bytesPerSample() << ',';
    // Empty accuracy fields for floor, which hits nothing by design.
    if (r.tracesSurface)
      out << a.bothHit << ',' << a.hitMissDisagreements << ',' << a.primIDUnexplained << ',' << a.primIDExplained << ','
          << a.relDtMax << ',' << a.relDtP999 << ',';
    else
      out << ",,,,,,";
    // blocks_visited_per_ray: one figure per level, finest first, separated by '/'.
    if (r.hasStats) {
      out << r.boxRays << ',' << r.cellsVisited << ',' << r.cellsPassed << ',' << r.triangleTests << ',';
      for (size_t l = 0; l < r.blocksVisited.size(); ++l) out << (l ? "/" : "") << r.blocksVisited[l];
    } else
      out << ",,,,";
    out << ',' << r.reference << ',' << r.ratioToDda << ',' << r.ratioToDdaMin << ',' << r.ratioToDdaMax << ','
        << r.exactHeights << ',' << r.maxHeightError << ',' << r.heightStep << ',' << r.quantizeSeconds << ','
        << r.terrainSeconds << ',' << r.peakProcessBytes << ',' << r.skipped << ',' << r.neededBytes << ',' << '"'
        << r.error << '"' << '\n';
  }
}

}  // namespace hfe::bench
