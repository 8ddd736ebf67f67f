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

// Times one built method on every ray set and thread count, and compares its hits with the reference's.
void measure(const RunConfig& config, const Terrain& terrain, const BuiltMethod& built,
             const std::vector<RaySet>& sets, const std::vector<std::vector<Hit>>& reference,
             std::vector<Record>* out) {
  const Heightfield& hf = *terrain.hf;
  std::vector<Hit> hits;
  for (size_t s = 0; s < sets.size(); ++s) {
    // The untimed first pass warms the caches and gives the hits the accuracy is judged on.
    traceRays(built.scene(), sets[s], config.threads.back(), &hits);
    built.toPbrtPrimIDs(&hits);
    const Accuracy accuracy = compareHits(hf, sets[s], hits, reference[s]);
    for (int threads : config.threads) {
      std::vector<double> mrays;
      for (int r = 0; r < config.repeats; ++r)
        mrays.push_back(double(sets[s].rays.size()) / traceRays(built.scene(), sets[s], threads, &hits) * 1e-6);
      const Timing t = summarize(mrays);
      Record rec;
      rec.terrain = terrain.name;
      rec.nx = hf.nx(), rec.ny = hf.ny();
      rec.raySet = sets[s].name;
      rec.rays = sets[s].rays.size();
      rec.method = methodName(built.method());
      rec.threads = threads;
      rec.repeats = config.repeats;
      rec.mraysMedian = t.median, rec.mraysMin = t.min, rec.mraysMax = t.max;
      rec.buildSeconds = built.buildSeconds();
      rec.embreeBytes = built.embreeBytes();
      rec.embreePeakBytes = built.embreePeakBytes();
      rec.libraryBytes = built.libraryBytes();
      rec.accuracy = accuracy;
      out->push_back(rec);
    }
  }
}

// Traces each set once through a statistics-collecting build of the DDA method and attaches the
// per-ray averages to the method's records.
void addStats(RTCDevice device, MemoryMonitor& monitor, const Terrain& terrain, Method method,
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
      if (r.raySet != set.name) continue;
      r.hasStats = true;
      r.boxRays = set.rays.empty() ? 0 : double(st.rays) / double(set.rays.size());
      r.cellsVisited = double(st.cellsVisited) * per;
      r.cellsPassed = double(st.cellsPassed) * per;
      r.triangleTests = double(st.triangleTests) * per;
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
      rec.error = error;
      out->push_back(rec);
    }
}

void fillRatios(std::vector<Record>* records, size_t first) {
  std::map<std::pair<std::string, int>, double> bvh;
  for (size_t n = first; n < records->size(); ++n) {
    const Record& r = (*records)[n];
    if (r.method == "bvh" && r.error.empty()) bvh[{r.raySet, r.threads}] = r.mraysMedian;
  }
  for (size_t n = first; n < records->size(); ++n) {
    Record& r = (*records)[n];
    const auto it = bvh.find({r.raySet, r.threads});
    if (r.error.empty() && it != bvh.end() && it->second > 0) r.ratioToBvh = r.mraysMedian / it->second;
  }
}

}  // namespace

const std::vector<std::string>& allRaySets() {
  static const std::vector<std::string> sets{"camera", "topdown", "grazing", "random", "shadow", "scene"};
  return sets;
}

std::vector<Record> runBenchmark(const RunConfig& config, RTCDevice device, MemoryMonitor& monitor,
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
    const size_t first = records.size();
    // The reference: its hits are what every method is compared with, and it makes the shadow rays.
    std::vector<RaySet> sets;
    std::vector<std::vector<Hit>> reference;
    {
      std::unique_ptr<BuiltMethod> bvh;
      try {
        bvh = std::make_unique<BuiltMethod>(device, monitor, hf, Method::Bvh);
      } catch (const Error& e) {
        config.log(std::string("  reference bvh failed, terrain skipped: ") + e.what());
        for (Method m : config.methods) failedRecords(terrain, m, {}, config, e.what(), &records);
        continue;
      }
      sets = makeRaySets(config, terrain, bvh->scene());
      reference.resize(sets.size());
      for (size_t s = 0; s < sets.size(); ++s) traceRays(bvh->scene(), sets[s], config.threads.back(), &reference[s]);
      if (std::find(config.methods.begin(), config.methods.end(), Method::Bvh) != config.methods.end()) {
        config.log("  bvh: built in " + std::to_string(bvh->buildSeconds()) + " s");
        measure(config, terrain, *bvh, sets, reference, &records);
      }
    }
    for (Method method : config.methods) {
      if (method == Method::Bvh) continue;
      const size_t before = records.size();
      try {
        const BuiltMethod built(device, monitor, hf, method);
        config.log("  " + methodName(method) + ": built in " + std::to_string(built.buildSeconds()) + " s");
        measure(config, terrain, built, sets, reference, &records);
      } catch (const Error& e) {
        config.log("  " + methodName(method) + ": " + e.what());
        failedRecords(terrain, method, sets, config, e.what(), &records);
        continue;
      }
      if (config.ddaStats && isDda(method)) addStats(device, monitor, terrain, method, sets, &records, before);
    }
    fillRatios(&records, first);
    config.log("  " + terrain.name + " done in " +
               std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) +
               " s");
  }
  return records;
}

}  // namespace hfe::bench
