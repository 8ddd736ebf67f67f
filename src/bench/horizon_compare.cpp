#include "bench/horizon_compare.h"

#include <hfembree/analysis.h>
#include <hfembree/io.h>

#include "analysis/horizon_bisection.h"
#include "analysis/horizon_walk.h"
#include "bench/process_memory.h"
#include "bench/tracer_target.h"
#include "util/memory_monitor.h"
#include "util/rng.h"

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>

namespace hfe::bench {
namespace {

// walk: exact, the shipped levers; walk-accurate: the same to the bisection's accuracy
// (HorizonOptions::accuracy), the like-for-like one; walk-nolookfirst, walk-nolookbeside: the exact walk
// without one of its levers (each walk from scratch, or not from the previous point's maximum);
// walk-norowlanes: every sample's walks one by one, not kRowLanes samples of a row at a time;
// walk-sse2, walk-avx2: the row walk in that instruction set, not the widest this CPU runs.
enum class HorizonMethod {
  Walk,
  WalkAccurate,
  WalkNoLookFirst,
  WalkNoLookBeside,
  WalkNoRowLanes,
  WalkSse2,
  WalkAvx2,
  BisectDda,
  BisectMesh,
  GuessDda,
  GuessMesh
};
constexpr HorizonMethod kAllMethods[] = {HorizonMethod::Walk,
                                         HorizonMethod::WalkAccurate,
                                         HorizonMethod::WalkNoLookFirst,
                                         HorizonMethod::WalkNoLookBeside,
                                         HorizonMethod::WalkNoRowLanes,
                                         HorizonMethod::WalkSse2,
                                         HorizonMethod::WalkAvx2,
                                         HorizonMethod::BisectDda,
                                         HorizonMethod::BisectMesh,
                                         HorizonMethod::GuessDda,
                                         HorizonMethod::GuessMesh};
bool isRowLever(HorizonMethod m) {
  return m == HorizonMethod::WalkNoRowLanes || m == HorizonMethod::WalkSse2 || m == HorizonMethod::WalkAvx2;
}
// The row walk's levers only for every sample (rows), and none in an instruction set this CPU lacks.
std::vector<HorizonMethod> methodsFor(bool rows) {
  std::vector<HorizonMethod> out;
  for (HorizonMethod m : kAllMethods)
    if ((rows || !isRowLever(m)) && (m != HorizonMethod::WalkAvx2 || hfe::detail::isaSupported(hfe::detail::Isa::Avx2)))
      out.push_back(m);
  return out;
}
constexpr size_t kAccurate = 1;  // methods[kAccurate] is walk-accurate
bool isWalk(HorizonMethod m) {
  return m == HorizonMethod::Walk || m == HorizonMethod::WalkAccurate || m == HorizonMethod::WalkNoLookFirst ||
         m == HorizonMethod::WalkNoLookBeside || isRowLever(m);
}
const char* methodName(HorizonMethod m) {
  switch (m) {
    case HorizonMethod::Walk: return "walk";
    case HorizonMethod::WalkNoLookFirst: return "walk-nolookfirst";
    case HorizonMethod::WalkNoLookBeside: return "walk-nolookbeside";
    case HorizonMethod::WalkNoRowLanes: return "walk-norowlanes";
    case HorizonMethod::WalkSse2: return "walk-sse2";
    case HorizonMethod::WalkAvx2: return "walk-avx2";
    case HorizonMethod::WalkAccurate: return "walk-accurate";
    case HorizonMethod::BisectDda: return "bisect-dda";
    case HorizonMethod::BisectMesh: return "bisect-mesh";
    case HorizonMethod::GuessDda: return "guess-dda";
    case HorizonMethod::GuessMesh: return "guess-mesh";
  }
  return "";
}

// A file in its own units (io's placement: SRTM in metres), or fBm at 30 m a sample with heights scaled
// alike (its relief a tenth of the longer side).
std::unique_ptr<Heightfield> metricTerrain(const TerrainSpec& spec, std::string* description) {
  if (!spec.path.empty()) {
    io::RasterOptions o;
    o.voids = io::VoidPolicy::Interpolate;
    auto hf = std::make_unique<Heightfield>(io::makeHeightfield(io::loadHeightGrid(spec.path, o)));
    *description = spec.path + (hf->isQuantized() ? ", 16-bit" : ", float");
    return hf;
  }
  const Terrain t = loadFbmTerrain(spec);
  const double scale = 30.0 * (std::max(t.hf->nx(), t.hf->ny()) - 1);
  std::vector<float> h(t.hf->sampleCount());
  for (uint32_t j = 0; j < t.hf->ny(); ++j)
    for (uint32_t i = 0; i < t.hf->nx(); ++i) h[size_t(j) * t.hf->nx() + i] = float(t.hf->height(i, j) * scale);
  *description = "fBm, 30 m a sample, float";
  return std::make_unique<Heightfield>(t.hf->nx(), t.hf->ny(), h.data(), Placement{0, 0, 30, 30});
}

struct Run {
  std::vector<float> angles;
  double seconds = 0;
  uint64_t rays = 0;
  size_t structureBytes = 0;
  int64_t peakRss = 0;
};

// cells: the samples of `every` in its order where given (the walks then take them as horizonAtSamples
// does, a row at a time), or any points.
Run runMethod(HorizonMethod m, const Heightfield& hf, const std::vector<double>& az,
              const std::vector<analysis::Point2>& cells, const analysis::SampleWindow* every,
              const HorizonCompareConfig& c) {
  Run run;
  analysis::HorizonOptions options{c.observerHeight, std::numeric_limits<double>::infinity()};
  std::vector<analysis::Point2> points;
  if (isWalk(m) && !every) {
    const Placement& p = hf.placement();
    for (const analysis::Point2& cell : cells) points.push_back({p.x0 + cell.x * p.dx, p.y0 + cell.y * p.dy});
  }
  resetPeakResident();
  const int64_t residentAtStart = residentBytes();
  const auto t0 = std::chrono::steady_clock::now();
  if (isWalk(m)) {
    analysis::detail::WalkLevers levers;
    levers.lookFirst = m != HorizonMethod::WalkNoLookFirst;
    levers.lookBeside = m != HorizonMethod::WalkNoLookBeside;
    levers.rowLanes = m != HorizonMethod::WalkNoRowLanes;
    if (m == HorizonMethod::WalkSse2) levers.isa = analysis::detail::Isa::Sse2;
    if (m == HorizonMethod::WalkAvx2) levers.isa = analysis::detail::Isa::Avx2;
    if (m == HorizonMethod::WalkAccurate) options.accuracy = c.accuracy * M_PI / 180;
    run.angles = every ? analysis::detail::horizonAtSamples(hf, az, options, *every, levers)
                       : analysis::detail::horizon(hf, az, points, options, levers);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.structureBytes = hf.sampleBytes() + analysis::detail::HorizonWalker(hf).bytes();
  } else {
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw Error("rtcNewDevice failed");
    {
      util::MemoryMonitor monitor(device);
      using analysis::detail::ElevationSearch;
      using analysis::detail::OcclusionScene;
      const bool dda = m == HorizonMethod::BisectDda || m == HorizonMethod::GuessDda;
      const bool guess = m == HorizonMethod::GuessDda || m == HorizonMethod::GuessMesh;
      analysis::detail::BisectionResult r = analysis::detail::horizonByBisection(
          device, hf, dda ? OcclusionScene::Heightfield : OcclusionScene::TriangleMesh, az, cells, options,
          c.accuracy * M_PI / 180, guess ? ElevationSearch::FromPreviousAzimuth : ElevationSearch::Bisection);
      run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      run.angles = std::move(r.angles);
      run.rays = r.rays;
      run.structureBytes = r.libraryBytes + size_t(std::max<int64_t>(0, monitor.peak()));
    }
    rtcReleaseDevice(device);
  }
  run.peakRss = peakResidentBytes() - residentAtStart;
  return run;
}

}  // namespace

std::vector<HorizonCompareRow> compareHorizons(const HorizonCompareConfig& c) {
  std::vector<double> az;
  for (int k = 0; k < c.azimuths; ++k) az.push_back(2 * M_PI * k / c.azimuths);
  std::vector<HorizonCompareRow> rows;
  const std::vector<HorizonMethod> methods = methodsFor(c.points == 0);
  for (const TerrainSpec& spec : c.terrains) {
    HorizonCompareRow row;
    const std::unique_ptr<Heightfield> hf = metricTerrain(spec, &row.description);
    row.terrain = spec.name;
    row.nx = hf->nx(), row.ny = hf->ny();
    // The grid's outer ring is left out: rays along its boundary edges graze triangles with no neighbour
    // across, which Embree's triangle test, robust or not, may not count (horizons up to 112 degrees low
    // there, measured); the walk and the heightfield geometry include them.
    std::vector<analysis::Point2> cells;
    const analysis::SampleWindow inner{1, 1, hf->nx() - 2, hf->ny() - 2};
    if (c.points == 0) {
      for (uint32_t j = 1; j + 1 < hf->ny(); ++j)
        for (uint32_t i = 1; i + 1 < hf->nx(); ++i) cells.push_back({double(i), double(j)});
    } else {
      util::SplitMix64 rng(c.seed);
      for (size_t k = 0; k < c.points; ++k)
        cells.push_back({double(1 + rng.next() % (hf->nx() - 2)), double(1 + rng.next() % (hf->ny() - 2))});
    }
    row.queries = cells.size() * az.size();
    for (int threads : c.threads) {
      const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
      std::vector<std::vector<double>> seconds(methods.size()), ratios(methods.size()), accurateRatios(methods.size());
      std::vector<Run> first(methods.size());
      for (int round = 0; round < c.rounds; ++round) {
        std::vector<double> t(methods.size());
        for (size_t n = 0; n < methods.size(); ++n) {
          const size_t m = (n + size_t(round)) % methods.size();  // each method first in turn
          c.log(fmt::format("{}: {} with {} thread(s), round {}", row.terrain, methodName(methods[m]), threads,
                            round + 1));
          Run run = runMethod(methods[m], *hf, az, cells, c.points == 0 ? &inner : nullptr, c);
          t[m] = run.seconds;
          seconds[m].push_back(run.seconds);
          if (round == 0) first[m] = std::move(run);
        }
        for (size_t m = 0; m < methods.size(); ++m) {
          ratios[m].push_back(t[m] / t[0]);
          accurateRatios[m].push_back(t[m] / t[kAccurate]);
        }
      }
      for (size_t m = 0; m < methods.size(); ++m) {
        HorizonMethodFigures f;
        f.method = methodName(methods[m]);
        f.threads = threads;
        f.seconds = median(seconds[m]);
        f.walkSpeedup = median(ratios[m]);
        f.accurateSpeedup = median(accurateRatios[m]);
        f.raysPerQuery = double(first[m].rays) / double(row.queries);
        f.structureBytes = first[m].structureBytes;
        f.peakRssBytes = first[m].peakRss;
        double sum = 0;
        for (size_t q = 0; q < first[m].angles.size(); ++q) {
          const double e = std::abs(double(first[m].angles[q]) - first[0].angles[q]) * 180 / M_PI;
          f.maxErrorDeg = std::max(f.maxErrorDeg, e);
          sum += e;
        }
        f.meanErrorDeg = sum / double(first[m].angles.size());
        row.methods.push_back(f);
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void writeHorizonCompareMarkdown(std::ostream& out, const HorizonCompareConfig& c,
                                 const std::vector<HorizonCompareRow>& rows) {
  out << fmt::format(
      "Horizon in {} even azimuths, the observer {} m above the surface; bisection to {} degrees; {} rounds, "
      "medians.\n\n",
      c.azimuths, c.observerHeight, c.accuracy, c.rounds);
  for (const HorizonCompareRow& r : rows) {
    out << fmt::format("### {} ({} x {}, {}): {} queries\n\n", r.terrain, r.nx, r.ny, r.description, r.queries);
    out << "| method | threads | time s | Mqueries/s | walk's speed over it | walk-accurate's speed over it | rays a "
           "query | kept MiB | peak RSS growth MiB | max error deg | mean error deg "
           "|\n|---|---|---|---|---|---|---|---|---|---|---|"
           "\n";
    for (const HorizonMethodFigures& f : r.methods)
      out << fmt::format(
          "| {} | {} | {:.2f} | {:.3f} | {:.2f} | {:.2f} | {:.1f} | {:.1f} | {:.0f} | {:.3g} | {:.3g} |\n", f.method,
          f.threads, f.seconds, double(r.queries) / f.seconds / 1e6, f.walkSpeedup, f.accurateSpeedup, f.raysPerQuery,
          double(f.structureBytes) / (1 << 20), double(f.peakRssBytes) / (1 << 20), f.maxErrorDeg, f.meanErrorDeg);
    out << "\n";
  }
}

}  // namespace hfe::bench
