#include "bench/methods.h"

#include "util/embree_error.h"

#include <chrono>

namespace hfe::bench {
const std::vector<Method>& allMethods() {
  static const std::vector<Method> methods{
      Method::Dda,           Method::Dda16,       Method::DdaNormals,   Method::DdaNoCellBounds,
      Method::DdaFlat,       Method::DdaFinest2,  Method::DdaFinest4,   Method::DdaFinest8,
      Method::DdaNoPrefetch, Method::DdaTopStart, Method::DdaNoTopLoop, Method::DdaNoRisingExit,
      Method::Bvh,           Method::BvhCompact,  Method::BvhRobust,    Method::BvhHigh,
      Method::Grid,          Method::Floor};
  return methods;
}

std::string methodName(Method m) {
  switch (m) {
    case Method::Dda: return "dda";
    case Method::Dda16: return "dda16";
    case Method::DdaNormals: return "dda-normals";
    case Method::DdaNoCellBounds: return "dda-nocellbounds";
    case Method::DdaFlat: return "dda-flat";
    case Method::DdaFinest2: return "dda-finest2";
    case Method::DdaFinest4: return "dda-finest4";
    case Method::DdaFinest8: return "dda-finest8";
    case Method::DdaNoPrefetch: return "dda-noprefetch";
    case Method::DdaTopStart: return "dda-topstart";
    case Method::DdaNoTopLoop: return "dda-notoploop";
    case Method::DdaNoRisingExit: return "dda-norisingexit";
    case Method::Bvh: return "bvh";
    case Method::BvhCompact: return "bvh-compact";
    case Method::BvhRobust: return "bvh-robust";
    case Method::BvhHigh: return "bvh-high";
    case Method::Grid: return "grid";
    case Method::Floor: return "floor";
  }
  return "?";
}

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

bool isDda(Method m) {
  return m == Method::Dda || m == Method::Dda16 || m == Method::DdaNormals || m == Method::DdaNoCellBounds ||
         m == Method::DdaFlat || m == Method::DdaFinest2 || m == Method::DdaFinest4 || m == Method::DdaFinest8 ||
         m == Method::DdaNoPrefetch || m == Method::DdaTopStart || m == Method::DdaNoTopLoop ||
         m == Method::DdaNoRisingExit;
}

bool tracesSurface(Method m) { return m != Method::Floor; }

MemoryEstimate estimateMemory(Method m, uint64_t samples) {
  MemoryEstimate e;
  switch (m) {
    case Method::Bvh:
    case Method::BvhRobust: e = {163, 227}; break;
    case Method::BvhHigh: e = {163, 291}; break;
    case Method::BvhCompact: e = {101, 101}; break;
    case Method::Grid: e = {30.4, 32.4}; break;
    case Method::DdaNormals: e = {8.17, 8.17}; break;
    case Method::DdaFinest2: e = {2.7, 2.7}; break;
    case Method::DdaFinest4: e = {0.7, 0.7}; break;
    case Method::DdaFlat: e = {0, 0}; break;
    case Method::Floor:
    case Method::Dda:
    case Method::Dda16:
    case Method::DdaNoCellBounds:
    case Method::DdaFinest8:
    case Method::DdaNoPrefetch:
    case Method::DdaTopStart:
    case Method::DdaNoTopLoop:
    case Method::DdaNoRisingExit: e = {0.17, 0.17}; break;
  }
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
  if (method == Method::Dda16 && !hf.isQuantized())
    throw Error("dda16 traces a 16-bit heightfield, got float heights (make it with sixteenBitTerrain)");
  const auto start = std::chrono::steady_clock::now();
  scene_ = rtcNewScene(device);
  RTCGeometry geometry = nullptr;
  try {
    switch (method) {
      case Method::Dda:
      case Method::Dda16:
      case Method::DdaNormals:
      case Method::DdaNoCellBounds:
      case Method::DdaFlat:
      case Method::DdaFinest2:
      case Method::DdaFinest4:
      case Method::DdaFinest8:
      case Method::DdaNoPrefetch:
      case Method::DdaTopStart:
      case Method::DdaNoTopLoop:
      case Method::DdaNoRisingExit:
      case Method::Floor: {
        // Each ablation turns off one trick of the default configuration (dda-normals adds the normals);
        // floor keeps only the box clip.
        GeometryOptions options;
        options.shadingNormals = method == Method::DdaNormals;
        options.cellBounds = method != Method::DdaNoCellBounds;
        options.blockLevels = method != Method::DdaFlat;
        options.finestBlockCells = method == Method::DdaFinest2   ? 2
                                   : method == Method::DdaFinest4 ? 4
                                   : method == Method::DdaFinest8 ? 8
                                                                  : 0;
        options.prefetchSamples = method != Method::DdaNoPrefetch;
        options.lowStart = method != Method::DdaTopStart;
        options.topLevelLoop = method != Method::DdaNoTopLoop;
        options.risingExit = method != Method::DdaNoRisingExit;
        options.clipOnly = method == Method::Floor;
        options.collectStats = collectStats;
        heightfield_ = newHeightfieldGeometry(device, hf, options);
        rtcAttachGeometry(scene_, heightfield_);
        break;
      }
      case Method::Bvh:
      case Method::BvhCompact:
      case Method::BvhRobust:
      case Method::BvhHigh:
        if (method == Method::BvhCompact) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_COMPACT);
        if (method == Method::BvhRobust) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        if (method == Method::BvhHigh) rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        geometry = newTriangleGeometry(device, hf);
        break;
      case Method::Grid:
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
