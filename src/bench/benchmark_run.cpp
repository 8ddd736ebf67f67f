#include "bench/benchmark_run.h"

#include "bench/process_memory.h"
#include "bench/trace.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

namespace hfe::bench {
namespace {

struct Timing {
  double median, min, max;
};

Timing summarize(std::vector<double> mrays) {
  std::sort(mrays.begin(), mrays.end());
  const size_t n = mrays.size();
  const double median = n % 2 ? mrays[n / 2] : 0.5 * (mrays[n / 2 - 1] + mrays[n / 2]);
  return {median, mrays.front(), mrays.back()};
}

std::vector<RaySet> makeRaySets(const RunConfig& config, const Terrain& terrain, const BuiltMethod& reference) {
  const Heightfield& hf = *terrain.hf;
  std::vector<RaySet> sets;
  const auto wanted = [&](const char* name) {
    return std::find(config.raySets.begin(), config.raySets.end(), name) != config.raySets.end();
  };
  const uint64_t seed = config.seed;
  const bool shadow = wanted("shadow");
  if (wanted("camera") || shadow) sets.push_back(cameraRays(hf, config.rays, seed));
  if (shadow) {
    std::vector<Hit> hits;
    traceRays(reference.scene(), sets.back(), int(config.threads.back()), &hits);
    reference.toPbrtPrimIDs(&hits);  // the shadow rays leave the hit triangle along its normal
    // Also dda16's surface, which lies up to half a step off a float terrain that has no quantization of
    // its own (sixteenBitTerrain: relief / 65535 steps); a whole step, whatever --methods says, so that
    // every run traces the same rays.
    const float slack = terrain.quantization ? 0.0f : (hf.maxHeight() - hf.minHeight()) / 65535.0f;
    RaySet s = shadowRays(hf, sets.back(), hits, slack);
    if (!wanted("camera")) sets.pop_back();
    sets.push_back(std::move(s));
  }
  if (wanted("topdown")) sets.push_back(topdownRays(hf, config.rays, seed + 1));
  if (wanted("grazing")) sets.push_back(grazingRays(hf, config.rays, seed + 2));
  if (wanted("random")) sets.push_back(randomRays(hf, config.rays, seed + 3));
  for (const RaySet& own : terrain.ownRays)
    if (wanted(own.name.c_str())) sets.push_back(own);
  // Keep the order of allRaySets() whatever order they were made in.
  std::stable_sort(sets.begin(), sets.end(), [](const RaySet& a, const RaySet& b) {
    const auto& all = allRaySets();
    return std::find(all.begin(), all.end(), a.name) < std::find(all.begin(), all.end(), b.name);
  });
  return sets;
}

// Times every built method on every ray set and thread count, and compares its hits with the
// reference's. The repeats are interleaved (round r times every method once) so that other work on the
// machine, which comes and goes, falls on all methods alike; the ratio to bvh is the median over the
// rounds of the ratio within a round.
void measure(const RunConfig& config, const Terrain& terrain, const std::vector<const BuiltMethod*>& built,
             const std::vector<RaySet>& sets, const std::vector<std::vector<Hit>>& reference,
             std::vector<Record>* out) {
  const Heightfield& hf = *terrain.hf;
  std::vector<Hit> hits;
  const auto indexOf = [&](Method method) {
    for (size_t m = 0; m < built.size(); ++m)
      if (built[m]->method() == method) return int(m);
    return -1;
  };
  const int bvh = indexOf(Method::bvh()), grid = indexOf(Method::grid()), floor = indexOf(Method::floor()),
            dda = indexOf(Method::dda());
  for (size_t s = 0; s < sets.size(); ++s) {
    // The untimed first pass warms the caches and gives the hits the accuracy is judged on.
    std::vector<Accuracy> accuracy;
    for (const BuiltMethod* b : built) {
      traceRays(b->scene(), sets[s], config.threads.back(), &hits, config.packet);
      b->toPbrtPrimIDs(&hits);
      accuracy.push_back(tracesSurface(b->method()) ? compareHits(hf, sets[s], hits, reference[s]) : Accuracy{});
    }
    const double rays = double(sets[s].rays.size());
    for (int threads : config.threads) {
      std::vector<std::vector<double>> mrays(built.size()), ratio(built.size()), ratioGrid(built.size()),
          ratioDda(built.size()), aboveFloor(built.size());
      for (int r = 0; r < config.repeats; ++r) {
        // Each timed pass follows an untimed one of the same method: the method before it in the round
        // has evicted this one's data (a 1000^2 dda's 4 MB after bvh's 164 MB), and a renderer tracing
        // many rays through one scene runs warm. Without it, dda ran 6 % (up to 11 %) slower on random
        // rays than an identical copy timed after it (dda-scalar-noprefetch below 8 MiB; report of 09:33 UTC).
        for (size_t m = 0; m < built.size(); ++m) {
          traceRays(built[m]->scene(), sets[s], threads, &hits, config.packet);
          mrays[m].push_back(rays / traceRays(built[m]->scene(), sets[s], threads, &hits, config.packet) * 1e-6);
        }
        for (size_t m = 0; m < built.size(); ++m) {
          if (bvh >= 0) ratio[m].push_back(mrays[m].back() / mrays[size_t(bvh)].back());
          if (grid >= 0) ratioGrid[m].push_back(mrays[m].back() / mrays[size_t(grid)].back());
          if (dda >= 0) ratioDda[m].push_back(mrays[m].back() / mrays[size_t(dda)].back());
          if (floor >= 0) aboveFloor[m].push_back(1e3 / mrays[m].back() - 1e3 / mrays[size_t(floor)].back());
        }
      }
      for (size_t m = 0; m < built.size(); ++m) {
        const BuiltMethod& b = *built[m];
        const Timing t = summarize(mrays[m]);
        Record rec;
        rec.terrain = terrain.name;
        rec.nx = hf.nx(), rec.ny = hf.ny();
        rec.raySet = sets[s].name;
        rec.rays = sets[s].rays.size();
        rec.method = methodName(b.method());
        rec.threads = threads;
        rec.repeats = config.repeats;
        rec.mraysMedian = t.median, rec.mraysMin = t.min, rec.mraysMax = t.max;
        if (bvh >= 0) rec.ratioToBvh = summarize(ratio[m]).median;
        if (grid >= 0) rec.ratioToGrid = summarize(ratioGrid[m]).median;
        if (dda >= 0) {
          const Timing d = summarize(ratioDda[m]);
          rec.ratioToDda = d.median, rec.ratioToDdaMin = d.min, rec.ratioToDdaMax = d.max;
        }
        rec.hasFloor = floor >= 0;
        if (rec.hasFloor) rec.nsAboveFloor = summarize(aboveFloor[m]).median;
        rec.buildSeconds = b.buildSeconds();
        rec.embreeBytes = b.embreeBytes();
        rec.embreePeakBytes = b.embreePeakBytes();
        rec.libraryBytes = b.libraryBytes();
        rec.accuracy = accuracy[m];
        rec.tracesSurface = tracesSurface(b.method());
        out->push_back(rec);
      }
    }
  }
}

// Traces each set once through a statistics-collecting build of the DDA method and attaches the
// per-ray averages to the method's records.
void addStats(RTCDevice device, util::MemoryMonitor& monitor, const Heightfield& hf, Method method,
              const std::vector<RaySet>& sets, std::vector<Record>* records, size_t first) {
  BuiltMethod counting(device, monitor, hf, method, true);
  std::vector<Hit> hits;
  for (const RaySet& set : sets) {
    counting.resetStats();
    traceRays(counting.scene(), set, 1, &hits);
    const TraversalStats st = counting.stats();
    const double per = st.rays ? 1.0 / double(st.rays) : 0.0;
    for (size_t n = first; n < records->size(); ++n) {
      Record& r = (*records)[n];
      if (r.raySet != set.name || r.method != methodName(method) || !r.error.empty()) continue;
      r.hasStats = true;
      r.boxRays = set.rays.empty() ? 0 : double(st.rays) / double(set.rays.size());
      r.cellsVisited = double(st.cellsVisited) * per;
      r.cellsPassed = double(st.cellsPassed) * per;
      r.triangleTests = double(st.triangleTests) * per;
      r.blocksVisited.clear();
      for (int l = 0; l < st.blockLevels && l < TraversalStats::kMaxBlockLevels; ++l)
        r.blocksVisited.push_back(double(st.blocksVisited[l]) * per);
    }
  }
}

// One record per ray set and thread count saying why the method has no figures.
void failedRecords(const std::string& terrain, uint32_t nx, uint32_t ny, Method method,
                   const std::vector<std::pair<std::string, size_t>>& sets, const RunConfig& config,
                   const std::string& error, std::vector<Record>* out) {
  for (const auto& [name, rays] : sets)
    for (int threads : config.threads) {
      Record rec;
      rec.terrain = terrain;
      rec.nx = nx, rec.ny = ny;
      rec.raySet = name;
      rec.rays = rays;
      rec.method = methodName(method);
      rec.threads = threads;
      rec.tracesSurface = tracesSurface(method);
      rec.error = error;
      out->push_back(rec);
    }
}

std::vector<std::pair<std::string, size_t>> setSizes(const std::vector<RaySet>& sets) {
  std::vector<std::pair<std::string, size_t>> out;
  for (const RaySet& s : sets) out.push_back({s.name, s.rays.size()});
  return out;
}

std::string seconds(double s) { return fmt::format("{:.2f} s", s); }

// Bytes as GiB with two decimals.
std::string inGiB(double bytes) { return fmt::format("{:.2f} GiB", bytes / double(int64_t(1) << 30)); }

// Empty if a build needing `bytes` at its peak fits beside what the process holds, else why not.
std::string memoryShortfall(const RunConfig& config, double bytes) {
  const int64_t held = residentBytes(), available = availableBytes();
  if (config.memoryLimit > 0 && double(held) + bytes > double(config.memoryLimit))
    return "the process holds " + inGiB(double(held)) + " of the " + inGiB(double(config.memoryLimit)) +
           " limit (--memory-limit)";
  // Other work on the machine holds memory too: leave it a tenth of what is free.
  if (available > 0 && bytes > 0.9 * double(available))
    return "the system has only " + inGiB(double(available)) + " available";
  return "";
}

// Empty if the method fits (see memoryShortfall), else the skipped records' reason with the estimate.
std::string skipReason(const RunConfig& config, Method method, uint64_t samples, MemoryEstimate* estimate) {
  *estimate = estimateMemory(method, samples);
  const std::string why = memoryShortfall(config, estimate->peakBytes);
  if (why.empty()) return "";
  return fmt::format(
      "skipped, not attempted: needs about {} ({:.0f} B/sample at its build peak, {:.0f} held after, measured on "
      "fBm 4096²; {} held) and {}",
      inGiB(estimate->peakBytes), estimate->peakPerSample, estimate->heldPerSample, inGiB(estimate->heldBytes), why);
}

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool measures(const RunConfig& config, Method method) {
  return std::find(config.methods.begin(), config.methods.end(), method) != config.methods.end();
}

// The configured sets by name, without rays: for the records of a terrain that never had its sets made.
std::vector<std::pair<std::string, size_t>> namedSets(const RunConfig& config) {
  std::vector<std::pair<std::string, size_t>> out;
  for (const std::string& s : config.raySets) out.push_back({s, 0});
  return out;
}

// Empty if the terrain can be had within the memory budget, else why it is not generated. Only an fBm
// terrain is checked: the generator holds 16 bytes a sample (doubles, floats, the sea quantile's copy), then
// the heightfield copies the floats, so one past the budget is not generated at all.
std::string generationShortfall(const RunConfig& config, const TerrainSpec& spec) {
  if (!spec.path.empty() || !spec.scene.empty()) return "";
  const double need = 20.0 * double(spec.nx) * double(spec.ny);
  const std::string why = memoryShortfall(config, need);
  return why.empty() ? "" : "terrain not generated: its fBm needs about " + inGiB(need) + " and " + why;
}

// The method every other is compared with: config.reference, else grid, else dda, the first that fits and
// builds. Its hits are what every method is compared with, and it makes the shadow rays.
struct Reference {
  std::unique_ptr<BuiltMethod> built;         // null where none could be built
  std::map<Method, std::string> buildErrors;  // candidates that failed, not built twice
};

Reference buildReference(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor,
                         const Heightfield& hf) {
  Reference ref;
  std::string note;
  for (Method candidate : {config.reference, Method::grid(), Method::dda()}) {
    // grid only where it is measured anyway: built for the reference alone, it would cost 30 B/sample.
    if (ref.built ||
        (candidate == Method::grid() && candidate != config.reference && !measures(config, Method::grid())))
      continue;
    MemoryEstimate estimate;
    if (std::string why = skipReason(config, candidate, hf.sampleCount(), &estimate); !why.empty()) {
      note += "  reference " + methodName(candidate) + ": " + why + "\n";
      continue;
    }
    try {
      ref.built = std::make_unique<BuiltMethod>(device, monitor, hf, candidate);
    } catch (const Error& e) {
      note += "  reference " + methodName(candidate) + ": " + e.what() + "\n";
      ref.buildErrors[candidate] = e.what();
    }
  }
  if (!note.empty()) config.log(note.substr(0, note.size() - 1));
  return ref;
}

// The reference's hits on every set, its primIDs as pbrt's (a grid reference's too), as every method's
// are compared.
std::vector<std::vector<Hit>> referenceHits(const RunConfig& config, const BuiltMethod& reference,
                                            const std::vector<RaySet>& sets) {
  std::vector<std::vector<Hit>> hits(sets.size());
  for (size_t s = 0; s < sets.size(); ++s) {
    traceRays(reference.scene(), sets[s], config.threads.back(), &hits[s]);
    reference.toPbrtPrimIDs(&hits[s]);
  }
  return hits;
}

// dda16's heightfield where dda16 is measured, or why there is none. Kept until the terrain is done, for
// dda16's statistics build (the geometry shares its samples anyway).
struct SixteenBit {
  SixteenBitTerrain terrain;
  std::string error;
};

SixteenBit sixteenBitHeights(const RunConfig& config, const Terrain& terrain) {
  SixteenBit out;
  if (std::none_of(config.methods.begin(), config.methods.end(), tracesSixteenBit)) return out;
  try {
    out.terrain = sixteenBitTerrain(terrain);
    config.log(fmt::format("  16-bit heights: {}, largest error {:.3g}, step {:.3g} ({:.2f} s)",
                           out.terrain.exact ? "exact" : "quantized, lossy", out.terrain.maxError,
                           out.terrain.hf->quantization().scale, out.terrain.seconds));
  } catch (const Error& e) {
    out.error = e.what();
  }
  return out;
}

// The heightfield a method traces: dda16 (and dda16-tiled) the 16-bit heights, every other method the floats.
const Heightfield& fieldFor(Method method, const Terrain& terrain, const SixteenBit& sixteen) {
  return tracesSixteenBit(method) ? *sixteen.terrain.hf : *terrain.hf;
}

// Every method of the run in its order, the reference (owned->front()) in its place, the others built into
// *owned. One without 16-bit heights, past the memory budget or that fails to build gets failed records
// instead (skipped ones with the estimate). Every method stays built until the terrain is done, for the
// interleaved repeats.
std::vector<const BuiltMethod*> buildMethods(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor,
                                             const Terrain& terrain, const SixteenBit& sixteen,
                                             const std::map<Method, std::string>& buildErrors,
                                             const std::vector<RaySet>& sets,
                                             std::vector<std::unique_ptr<BuiltMethod>>* owned,
                                             std::vector<Record>* records) {
  const Heightfield& hf = *terrain.hf;
  const auto fail = [&](Method method, const std::string& error) {
    failedRecords(terrain.name, hf.nx(), hf.ny(), method, setSizes(sets), config, error, records);
  };
  const Method reference = owned->front()->method();
  std::vector<const BuiltMethod*> built;
  for (Method method : config.methods) {
    if (method == reference) {
      built.push_back(owned->front().get());
      continue;
    }
    if (tracesSixteenBit(method) && !sixteen.terrain.hf) {
      config.log("  " + methodName(method) + ": 16-bit heights: " + sixteen.error);
      fail(method, "16-bit heights: " + sixteen.error);
      continue;
    }
    MemoryEstimate estimate;
    if (const std::string why = skipReason(config, method, hf.sampleCount(), &estimate); !why.empty()) {
      config.log("  " + methodName(method) + ": " + why);
      const size_t from = records->size();
      fail(method, why);
      for (size_t n = from; n < records->size(); ++n)
        (*records)[n].skipped = true, (*records)[n].neededBytes = estimate.peakBytes,
        (*records)[n].neededHeldBytes = estimate.heldBytes;
      continue;
    }
    if (const auto failed = buildErrors.find(method); failed != buildErrors.end()) {
      fail(method, failed->second);
      continue;
    }
    try {
      owned->push_back(std::make_unique<BuiltMethod>(device, monitor, fieldFor(method, terrain, sixteen), method));
      built.push_back(owned->back().get());
      config.log("  " + methodName(method) + ": built in " + seconds(owned->back()->buildSeconds()));
    } catch (const Error& e) {
      config.log("  " + methodName(method) + ": " + e.what());
      fail(method, e.what());
    }
  }
  return built;
}

// The DDA methods' per-ray statistics, each from a statistics-collecting build of its own, attached to its
// records from `first` on.
void addDdaStats(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor, const Terrain& terrain,
                 const SixteenBit& sixteen, const std::vector<RaySet>& sets, std::vector<Record>* records,
                 size_t first) {
  for (Method method : config.methods)
    if (isDda(method) && (!tracesSixteenBit(method) || sixteen.terrain.hf)) try {
        addStats(device, monitor, fieldFor(method, terrain, sixteen), method, sets, records, first);
      } catch (const Error& e) {
        config.log("  " + methodName(method) + " statistics: " + e.what());
      }
}

// What every record of a measured terrain, from `first` on, shares: the reference, the time the terrain
// took, the process's peak memory and, for dda16, its heights' quantization.
void describeTerrain(std::vector<Record>* records, size_t first, Method reference, double terrainSeconds, int64_t peak,
                     const SixteenBit& sixteen) {
  for (size_t n = first; n < records->size(); ++n) {
    Record& r = (*records)[n];
    r.reference = methodName(reference);
    r.terrainSeconds = terrainSeconds;
    r.peakProcessBytes = peak;
    if (tracesSixteenBit(parseMethod(r.method)) && sixteen.terrain.hf) {
      r.exactHeights = sixteen.terrain.exact;
      r.maxHeightError = sixteen.terrain.maxError;
      r.heightStep = sixteen.terrain.hf->quantization().scale;
      r.quantizeSeconds = sixteen.terrain.seconds;
    }
  }
}

// One terrain, its records appended: generated or loaded, its reference built and traced, every method
// built and measured, then the DDA methods' statistics. A terrain that cannot be generated, or has no
// reference, gets failed records for every method instead.
void runTerrain(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor, const TerrainSpec& spec,
                std::vector<Record>* records, std::vector<std::string>* descriptions) {
  const auto start = Clock::now();
  const size_t first = records->size();
  resetPeakResident();
  if (const std::string error = generationShortfall(config, spec); !error.empty()) {
    config.log("terrain " + spec.name + ": " + error);
    for (Method m : config.methods)
      failedRecords(spec.name, spec.nx, spec.ny, m, namedSets(config), config, error, records);
    return;
  }
  const Terrain terrain = loadTerrain(spec, config.rays, config.seed);
  const double terrainSeconds = since(start);
  const Heightfield& hf = *terrain.hf;
  config.log("terrain " + terrain.name + ": " + terrain.description + " (" + seconds(terrainSeconds) + ")");
  if (descriptions)
    descriptions->push_back(terrain.name + " (" + std::to_string(hf.nx()) + "×" + std::to_string(hf.ny()) +
                            "): " + terrain.description);
  Reference ref = buildReference(config, device, monitor, hf);
  if (!ref.built) {
    config.log("  no reference could be built, terrain skipped");
    for (Method m : config.methods)
      failedRecords(terrain.name, hf.nx(), hf.ny(), m, namedSets(config), config, "no reference could be built",
                    records);
    return;
  }
  const Method reference = ref.built->method();
  config.log("  reference " + methodName(reference) + ": built in " + seconds(ref.built->buildSeconds()));
  const std::vector<RaySet> sets = makeRaySets(config, terrain, *ref.built);
  const std::vector<std::vector<Hit>> hits = referenceHits(config, *ref.built, sets);
  const SixteenBit sixteen = sixteenBitHeights(config, terrain);
  std::vector<std::unique_ptr<BuiltMethod>> owned;
  owned.push_back(std::move(ref.built));
  const std::vector<const BuiltMethod*> built =
      buildMethods(config, device, monitor, terrain, sixteen, ref.buildErrors, sets, &owned, records);
  const size_t measured = records->size();
  measure(config, terrain, built, sets, hits, records);
  owned.clear();  // before the statistics builds, which need memory of their own
  if (config.ddaStats) addDdaStats(config, device, monitor, terrain, sixteen, sets, records, measured);
  const int64_t peak = peakResidentBytes();
  describeTerrain(records, first, reference, terrainSeconds, peak, sixteen);
  config.log("  " + terrain.name + " done in " + seconds(since(start)) + ", peak process memory " +
             inGiB(double(peak)));
}

}  // namespace

const std::vector<std::string>& allRaySets() {
  static const std::vector<std::string> sets{"camera", "topdown", "grazing", "random", "shadow", "scene"};
  return sets;
}

std::vector<Record> runBenchmark(const RunConfig& config, RTCDevice device, util::MemoryMonitor& monitor,
                                 std::vector<std::string>* descriptions) {
  if (config.threads.empty() || config.repeats < 1 || config.rays < 1)
    throw Error("benchmark needs at least one thread count, one repeat and one ray");
  monitor.setLimit(config.memoryLimit);
  std::vector<Record> records;
  for (const TerrainSpec& spec : config.terrains) runTerrain(config, device, monitor, spec, &records, descriptions);
  return records;
}

}  // namespace hfe::bench
