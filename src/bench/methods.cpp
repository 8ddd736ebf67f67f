#include "bench/methods.h"

#include "util/embree_error.h"

#include <chrono>

namespace hfe::bench {
namespace {

// The shipped walk configuration with one thing changed.
template <class Change>
detail::WalkConfig walkWith(Change change) {
  detail::WalkConfig c;
  change(c);
  return c;
}
// The wide walk on every grid, for an instruction set, with one of its levers changed.
template <class Change>
detail::WalkConfig wideWith(detail::Isa isa, Change change) {
  detail::WalkConfig c;
  c.walk = detail::WalkConfig::Walk::Wide;
  c.isa = isa;
  change(c);
  return c;
}
detail::WalkConfig wideWith(detail::Isa isa) {
  return wideWith(isa, [](auto&) {});
}
// The scalar walk (dda-scalar) on every grid, with one of its levers changed.
template <class Change>
detail::WalkConfig scalarWith(Change change) {
  detail::WalkConfig c;
  c.walk = detail::WalkConfig::Walk::Scalar;
  change(c);
  return c;
}

// Every method, one row each. dda is the shipped walk: the wide tree with the widest SIMD the CPU has
// above 64 cells a side, the scalar 2D DDA up to that (core/walk_config.h). dda-wide and dda-scalar force
// one walk on every grid; dda-sse2, -avx2 and -avx512 force the wide walk's instruction set (a CPU without
// it reports the method as an error, not a figure). dda-tiled and dda16-tiled hold the samples in tiles
// (WalkConfig::tiledSamples), a copy: their estimate includes it; they take the wide walk on every grid,
// as only it reads tiles. dda-noflat is dda-wide without flat nodes met as planes (WalkConfig::flatNodes),
// its ratio to dda-wide what they earn; dda-rootstart likewise starts every ray at the root
// (WalkConfig::fastStart). The rows after dda-scalar each turn off (or fix) one
// of its levers: their ratio to dda-scalar is what that lever earns. Memory estimates: bytes a sample beyond the
// samples, measured on fBm 4096^2 (docs/BENCHMARKS.md), held and at the build's peak.
const std::vector<MethodSpec>& methodTable() {
  using K = MethodKind;
  using detail::Isa;
  static const std::vector<MethodSpec> table{
      {"dda", K::Dda, {0.28, 0.28}},
      {"dda16", K::Dda, {0.28, 0.28}, {}, false, true},
      {"dda-normals", K::Dda, {8.28, 8.28}, {}, true},
      {"dda-wide", K::Dda, {0.28, 0.28}, wideWith(Isa::Best)},
      {"dda-noprefetch", K::Dda, {0.28, 0.28}, walkWith([](auto& c) { c.prefetchSamples = false; })},
      {"dda-noflat", K::Dda, {0.27, 0.27}, wideWith(Isa::Best, [](auto& c) { c.flatNodes = false; })},
      {"dda-rootstart", K::Dda, {0.28, 0.28}, wideWith(Isa::Best, [](auto& c) { c.fastStart = false; })},
      {"dda-tiled", K::Dda, {4.28, 4.28}, wideWith(Isa::Best, [](auto& c) { c.tiledSamples = true; })},
      {"dda16-tiled", K::Dda, {2.28, 2.28}, wideWith(Isa::Best, [](auto& c) { c.tiledSamples = true; }), false, true},
      {"dda-sse2", K::Dda, {0.28, 0.28}, wideWith(Isa::Sse2)},
      {"dda-avx2", K::Dda, {0.28, 0.28}, wideWith(Isa::Avx2)},
      {"dda-avx512", K::Dda, {0.28, 0.28}, wideWith(Isa::Avx512)},
      {"dda-scalar", K::Dda, {0.17, 0.17}, scalarWith([](auto&) {})},
      {"dda-scalar-nocellbounds", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.cellBounds = false; })},
      {"dda-scalar-flat", K::Dda, {0, 0}, scalarWith([](auto& c) { c.blockLevels = false; })},
      {"dda-scalar-finest2", K::Dda, {2.7, 2.7}, scalarWith([](auto& c) { c.finestBlockCells = 2; })},
      {"dda-scalar-finest4", K::Dda, {0.7, 0.7}, scalarWith([](auto& c) { c.finestBlockCells = 4; })},
      {"dda-scalar-finest8", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.finestBlockCells = 8; })},
      {"dda-scalar-noprefetch", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.prefetchSamples = false; })},
      {"dda-scalar-topstart", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.lowStart = false; })},
      {"dda-scalar-notoploop", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.topLevelLoop = false; })},
      {"dda-scalar-norisingexit", K::Dda, {0.17, 0.17}, scalarWith([](auto& c) { c.risingExit = false; })},
      {"bvh", K::Bvh, {163, 227}},
      {"bvh-compact", K::Bvh, {101, 101}, {}, false, false, RTC_SCENE_FLAG_COMPACT},
      {"bvh-robust", K::Bvh, {163, 227}, {}, false, false, RTC_SCENE_FLAG_ROBUST},
      {"bvh-high", K::Bvh, {163, 291}, {}, false, false, RTC_SCENE_FLAG_NONE, RTC_BUILD_QUALITY_HIGH},
      {"grid", K::Grid, {30.4, 32.4}},
      {"floor", K::Floor, {0.17, 0.17}, walkWith([](auto& c) { c.clipOnly = true; })},
  };
  return table;
}

Method named(const char* name) { return parseMethod(name); }

}  // namespace

Method Method::dda() { return named("dda"); }
Method Method::dda16() { return named("dda16"); }
Method Method::bvh() { return named("bvh"); }
Method Method::bvhCompact() { return named("bvh-compact"); }
Method Method::grid() { return named("grid"); }
Method Method::floor() { return named("floor"); }
const MethodSpec& Method::spec() const { return methodTable()[row_]; }

const std::vector<Method>& allMethods() {
  static const std::vector<Method> methods = [] {
    std::vector<Method> all;
    for (size_t row = 0; row < methodTable().size(); ++row) all.push_back(Method(uint16_t(row)));
    return all;
  }();
  return methods;
}

std::string methodName(Method m) { return m.spec().name; }

std::vector<std::string> methodNames(const std::vector<Method>& ms) {
  std::vector<std::string> out;
  for (Method m : ms) out.push_back(methodName(m));
  return out;
}

Method parseMethod(const std::string& name) {
  std::string valid;
  for (Method m : allMethods()) {
    if (methodName(m) == name) return m;
    valid += (valid.empty() ? "" : ", ") + methodName(m);
  }
  throw Error("unknown method '" + name + "' (methods: " + valid + ")");
}

bool isDda(Method m) { return m.spec().kind == MethodKind::Dda; }

bool tracesSurface(Method m) { return m.spec().kind != MethodKind::Floor; }

bool tracesSixteenBit(Method m) { return m.spec().sixteenBit; }

MemoryEstimate estimateMemory(Method m, uint64_t samples) {
  MemoryEstimate e = m.spec().perSample;
  e.heldBytes = e.heldPerSample * double(samples);
  e.peakBytes = e.peakPerSample * double(samples);
  return e;
}

BuiltMethod::BuiltMethod(RTCDevice device, util::MemoryMonitor& monitor, const Heightfield& hf, Method method,
                         bool collectStats)
    : method_(method) {
  rtcGetDeviceError(device);  // clear any earlier error so the one checked below is ours
  const int64_t before = monitor.current();
  monitor.resetPeak();
  const MethodSpec& spec = method.spec();
  if (spec.sixteenBit && !hf.isQuantized())
    throw Error(std::string(spec.name) +
                " traces a 16-bit heightfield, got float heights (make it with sixteenBitTerrain)");
  const auto start = std::chrono::steady_clock::now();
  scene_ = rtcNewScene(device);
  RTCGeometry geometry = nullptr;
  try {
    switch (spec.kind) {
      case MethodKind::Dda:
      case MethodKind::Floor: {
        GeometryOptions options;
        options.shadingNormals = spec.shadingNormals;
        options.collectStats = collectStats;
        heightfield_ = detail::newHeightfieldGeometry(device, hf, options, spec.walk);
        rtcAttachGeometry(scene_, heightfield_);
        break;
      }
      case MethodKind::Bvh:
        rtcSetSceneFlags(scene_, spec.sceneFlags);
        rtcSetSceneBuildQuality(scene_, spec.buildQuality);
        geometry = newTriangleGeometry(device, hf);
        break;
      case MethodKind::Grid:
        grid_ = std::make_unique<GridGeometry>(device, hf);
        geometry = grid_->geometry();
        break;
    }
  } catch (...) {
    rtcReleaseScene(scene_);
    throw;
  }
  if (geometry) {
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);  // the scene keeps it
  }
  rtcCommitScene(scene_);
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  embreeBytes_ = monitor.current() - before;
  embreePeakBytes_ = monitor.peak() - before;
  if (heightfield_) libraryBytes_ = int64_t(heightfieldGeometryBytes(heightfield_));
  if (const RTCError e = rtcGetDeviceError(device); e != RTC_ERROR_NONE) {
    const bool refused = monitor.refused();
    monitor.clearRefused();
    release();
    throw Error("building " + methodName(method) + " on " + std::to_string(hf.nx()) + "x" + std::to_string(hf.ny()) +
                " failed: Embree error " + util::embreeErrorName(e) +
                (refused ? " (past the benchmark's memory limit)" : ""));
  }
}

BuiltMethod::~BuiltMethod() { release(); }

void BuiltMethod::release() {
  if (scene_) rtcReleaseScene(scene_);
  scene_ = nullptr;
  if (heightfield_) releaseHeightfieldGeometry(heightfield_);
  heightfield_ = nullptr;
  grid_.reset();
}

void BuiltMethod::toPbrtPrimIDs(std::vector<Hit>* hits) const {
  if (!grid_) return;
  for (Hit& h : *hits)
    if (h.hit() && h.primID != RTC_INVALID_GEOMETRY_ID) h.primID = grid_->pbrtPrimID(h.primID, h.u, h.v);
}

TraversalStats BuiltMethod::stats() const { return heightfield_ ? traversalStats(heightfield_) : TraversalStats{}; }

void BuiltMethod::resetStats() const {
  if (heightfield_) resetTraversalStats(heightfield_);
}

}  // namespace hfe::bench
