#include "benchmark_run.h"

#include "trace.h"

#include <algorithm>
#include <chrono>
#include <map>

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

std::vector<RaySet> makeRaySets(const RunConfig& config, const Terrain& terrain, RTCScene reference) {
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
    traceRays(reference, sets.back(), int(config.threads.back()), &hits);
    RaySet s = shadowRays(hf, sets.back(), hits);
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
  const int bvh = indexOf(Method::Bvh), grid = indexOf(Method::Grid), floor = indexOf(Method::Floor);
  for (size_t s = 0; s < sets.size(); ++s) {
    // The untimed first pass warms the caches and gives the hits the accuracy is judged on.
    std::vector<Accuracy> accuracy;
    for (const BuiltMethod* b : built) {
      traceRays(b->scene(), sets[s], config.threads.back(), &hits);
      b->toPbrtPrimIDs(&hits);
      accuracy.push_back(tracesSurface(b->method()) ? compareHits(hf, sets[s], hits, reference[s]) : Accuracy{});
    }
    const double rays = double(sets[s].rays.size());
    for (int threads : config.threads) {
      std::vector<std::vector<double>> mrays(built.size()), ratio(built.size()), ratioGrid(built.size()),
          aboveFloor(built.size());
      for (int r = 0; r < config.repeats; ++r) {
        for (size_t m = 0; m < built.size(); ++m)
          mrays[m].push_back(rays / traceRays(built[m]->scene(), sets[s], threads, &hits) * 1e-6);
        for (size_t m = 0; m < built.size(); ++m) {
          if (bvh >= 0) ratio[m].push_back(mrays[m].back() / mrays[size_t(bvh)].back());
          if (grid >= 0) ratioGrid[m].push_back(mrays[m].back() / mrays[size_t(grid)].back());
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
void addStats(RTCDevice device, util::MemoryMonitor& monitor, const Terrain& terrain, Method method,
              const std::vector<RaySet>& sets, std::vector<Record>* records, size_t first) {
  BuiltMethod counting(device, monitor, *terrain.hf, method, true);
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

void failedRecords(const Terrain& terrain, Method method, const std::vector<RaySet>& sets,
                   const RunConfig& config, const std::string& error, std::vector<Record>* out) {
  for (const RaySet& set : sets)
    for (int threads : config.threads) {
      Record rec;
      rec.terrain = terrain.name;
      rec.nx = terrain.hf->nx(), rec.ny = terrain.hf->ny();
      rec.raySet = set.name;
      rec.rays = set.rays.size();
      rec.method = methodName(method);
      rec.threads = threads;
      rec.tracesSurface = tracesSurface(method);
      rec.error = error;
      out->push_back(rec);
    }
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
  for (const TerrainSpec& spec : config.terrains) {
    const auto start = std::chrono::steady_clock::now();
    const Terrain terrain = loadTerrain(spec, config.rays, config.seed);
    const Heightfield& hf = *terrain.hf;
    config.log("terrain " + terrain.name + ": " + terrain.description);
    if (descriptions)
      descriptions->push_back(terrain.name + " (" + std::to_string(hf.nx()) + "×" + std::to_string(hf.ny()) +
                              "): " + terrain.description);
    // The reference: its hits are what every method is compared with, and it makes the shadow rays.
    // Every method stays built until the terrain is done, for the interleaved repeats.
    std::vector<std::unique_ptr<BuiltMethod>> owned;
    std::vector<RaySet> sets;
    std::vector<std::vector<Hit>> reference;
    try {
      owned.push_back(std::make_unique<BuiltMethod>(device, monitor, hf, config.reference));
    } catch (const Error& e) {
      config.log("  reference " + methodName(config.reference) + " failed, terrain skipped: " + e.what());
      for (Method m : config.methods) failedRecords(terrain, m, {}, config, e.what(), &records);
      continue;
    }
    config.log("  " + methodName(config.reference) + ": built in " + std::to_string(owned[0]->buildSeconds()) + " s");
    sets = makeRaySets(config, terrain, owned[0]->scene());
    reference.resize(sets.size());
    for (size_t s = 0; s < sets.size(); ++s) traceRays(owned[0]->scene(), sets[s], config.threads.back(), &reference[s]);
    std::vector<const BuiltMethod*> built;
    for (Method method : config.methods) {
      if (method == config.reference) {
        built.push_back(owned[0].get());
        continue;
      }
      try {
        owned.push_back(std::make_unique<BuiltMethod>(device, monitor, hf, method));
        built.push_back(owned.back().get());
        config.log("  " + methodName(method) + ": built in " + std::to_string(owned.back()->buildSeconds()) + " s");
      } catch (const Error& e) {
        config.log("  " + methodName(method) + ": " + e.what());
        failedRecords(terrain, method, sets, config, e.what(), &records);
      }
    }
    const size_t measured = records.size();
    measure(config, terrain, built, sets, reference, &records);
    owned.clear();  // before the statistics builds, which need memory of their own
    if (config.ddaStats)
      for (Method method : config.methods)
        if (isDda(method)) try {
            addStats(device, monitor, terrain, method, sets, &records, measured);
          } catch (const Error& e) {
            config.log("  " + methodName(method) + " statistics: " + e.what());
          }
    config.log("  " + terrain.name + " done in " +
               std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) +
               " s");
  }
  return records;
}

}  // namespace hfe::bench
