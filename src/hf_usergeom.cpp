// Embree glue: the heightfield as an RTC_GEOMETRY_TYPE_USER geometry with one primitive, whose bounds,
// intersect and occluded callbacks run the walk of traversal.h. Packets (N > 1) are traced lane by
// lane; inactive lanes are never read for tracing nor written.
#include <hfembree/hfembree.h>

#include "core/hierarchy.h"
#include "core/traversal.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

namespace hfe {

// Grants the geometry a share of the Heightfield's samples instead of a copy.
struct HeightfieldAccess {
  static std::shared_ptr<const float[]> heights(const Heightfield& hf) { return hf.heights_; }
  static std::shared_ptr<const uint16_t[]> samples16(const Heightfield& hf) { return hf.samples16_; }
};

namespace {

// Samples beyond this many bytes get prefetched (GeometryOptions::prefetchSamples). Measured for the rows
// of samples alone, camera and random rays, 1 thread, ratio of ns a ray without / with: fBm 1000^2 (4 MB)
// 0.97 and 1.00, 2048^2 0.99 and 1.22, 4096^2 1.04 and 1.17, 16385^2 1.10 and 1.09; the children's
// ranges on top of that: 4096^2 1.01 and 1.08, 16385^2 1.06 and 1.07.
constexpr size_t kPrefetchSampleBytes = size_t(8) << 20;

struct GeometryData {
  // The samples, one of the two kinds (the other is null), as the callbacks of that kind read them.
  std::shared_ptr<const float[]> heights;
  std::shared_ptr<const uint16_t[]> samples16;
  detail::FloatSamples floatSamples{};
  detail::Uint16Samples uint16Samples{};
  detail::Hierarchy hierarchy;
  const detail::TraversalGrid& grid = hierarchy.grid;
  detail::TraversalConfig config;
  Bounds bounds;
  std::unique_ptr<ShadingNormals> normals;
  size_t bytes = 0;
  std::atomic<uint64_t> rays{0}, cellsVisited{0}, cellsPassed{0}, triangleTests{0};
  std::atomic<uint64_t> blocksVisited[detail::kMaxLevels] = {};  // [l], l >= 1
};

// Embree's packets are at most 16 wide; a hit packet of that width for the filter callbacks.
constexpr unsigned kMaxPacket = 16;
struct alignas(64) HitPacket {
  uint32_t words[kMaxPacket * (7 + RTC_MAX_INSTANCE_LEVEL_COUNT)];
};

void writeHit(RTCHitN* hit, unsigned N, unsigned i, const detail::TriangleHit& h, unsigned primID, unsigned geomID,
              const RTCIntersectContext* context) {
  RTCHitN_Ng_x(hit, N, i) = h.Ng.x;
  RTCHitN_Ng_y(hit, N, i) = h.Ng.y;
  RTCHitN_Ng_z(hit, N, i) = h.Ng.z;
  RTCHitN_u(hit, N, i) = h.u;
  RTCHitN_v(hit, N, i) = h.v;
  RTCHitN_primID(hit, N, i) = primID;
  RTCHitN_geomID(hit, N, i) = geomID;
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l) RTCHitN_instID(hit, N, i, l) = context->instID[l];
}

void copyHit(RTCHitN* from, RTCHitN* to, unsigned N, unsigned i) {
  RTCHitN_Ng_x(to, N, i) = RTCHitN_Ng_x(from, N, i);
  RTCHitN_Ng_y(to, N, i) = RTCHitN_Ng_y(from, N, i);
  RTCHitN_Ng_z(to, N, i) = RTCHitN_Ng_z(from, N, i);
  RTCHitN_u(to, N, i) = RTCHitN_u(from, N, i);
  RTCHitN_v(to, N, i) = RTCHitN_v(from, N, i);
  RTCHitN_primID(to, N, i) = RTCHitN_primID(from, N, i);
  RTCHitN_geomID(to, N, i) = RTCHitN_geomID(from, N, i);
  for (unsigned l = 0; l < RTC_MAX_INSTANCE_LEVEL_COUNT; ++l)
    RTCHitN_instID(to, N, i, l) = RTCHitN_instID(from, N, i, l);
}

// Lane i of a ray packet, as the walk traces it. A direction far outside float's comfortable range
// (below 2^-32 or above 2^32, denormals among them) is rescaled by a power of two, t with it: exact,
// and it keeps the crossing t and the triangle test's products from underflowing or overflowing.
// The ray's t is then tWalk * 2^tExponent.
struct LaneRay {
  detail::RayGeom geom;
  float tnear, tfar;
  int tExponent = 0;
  float toRay(float tWalk) const { return tExponent ? std::ldexp(tWalk, tExponent) : tWalk; }
};

LaneRay laneRay(RTCRayN* ray, unsigned N, unsigned i) {
  LaneRay l{{{RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)},
             {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)}},
            RTCRayN_tnear(ray, N, i),
            RTCRayN_tfar(ray, N, i)};
  detail::V3& d = l.geom.dir;
  const float m = detail::maxf(std::fabs(d.x), detail::maxf(std::fabs(d.y), std::fabs(d.z)));
  if ((m < 0x1p-32f || m > 0x1p32f) && m > 0.0f && m < detail::kInf) {
    const int e = std::ilogb(m);  // |d| / 2^e in [1, 2)
    d = {std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e)};
    l.tnear = std::ldexp(l.tnear, e);
    l.tfar = std::ldexp(l.tfar, e);
    l.tExponent = -e;
  }
  return l;
}

template <bool kStats>
using CountersOf = std::conditional_t<kStats, detail::TraversalCounters, detail::NoCounters>;

void addCounters(GeometryData*, const detail::NoCounters&) {}
void addCounters(GeometryData* d, const detail::TraversalCounters& c) {
  d->rays.fetch_add(c.rays, std::memory_order_relaxed);
  d->cellsVisited.fetch_add(c.cellsVisited, std::memory_order_relaxed);
  d->cellsPassed.fetch_add(c.cellsPassed, std::memory_order_relaxed);
  d->triangleTests.fetch_add(c.triangleTests, std::memory_order_relaxed);
  for (int l = 1; l < detail::kMaxLevels; ++l)
    d->blocksVisited[l].fetch_add(c.blocksVisited[l], std::memory_order_relaxed);
}

// Offers a candidate hit of lane i to the filters (geometry and context) through filterCall, which is
// rtcFilterIntersection or rtcFilterOcclusion bound to the callback's arguments. Embree's filters read the
// candidate's distance from the ray's tfar: it is set to the candidate's t for the call and restored if
// the candidate is rejected. On acceptance the candidate, as the filters left it, is in `candidate`.
// hit.t is the walk's, in the lane's rescaled units; a t that is not finite in the ray's is no hit.
template <class FilterCall>
bool acceptedByFilters(FilterCall&& filterCall, void* userPtr, RTCIntersectContext* context, RTCRayN* ray, unsigned N,
                       unsigned i, unsigned geomID, const LaneRay& lane, const detail::TriangleHit& hit,
                       unsigned primID, HitPacket& candidate) {
  detail::TriangleHit h = hit;
  h.t = lane.toRay(hit.t);
  if (!(h.t < detail::kInf)) return false;
  RTCHitN* c = reinterpret_cast<RTCHitN*>(&candidate);
  writeHit(c, N, i, h, primID, geomID, context);
  int valid[kMaxPacket] = {};
  valid[i] = -1;
  const RTCFilterFunctionNArguments filter{valid, userPtr, context, ray, c, N};
  float& tfar = RTCRayN_tfar(ray, N, i);
  const float saved = tfar;
  tfar = h.t;
  filterCall(&filter);
  if (valid[i] != 0) return true;
  tfar = saved;
  return false;
}

template <class Samples>
const Samples& samplesOf(const GeometryData* d) {
  if constexpr (std::is_same_v<Samples, detail::FloatSamples>)
    return d->floatSamples;
  else
    return d->uint16Samples;
}

// Walks every active lane of a callback's packet. A candidate hit the filters accept (filterCall is
// rtcFilterIntersection or rtcFilterOcclusion bound to the callback's arguments) goes to
// accept(i, candidate, hit), which records it and returns the walk's new tMax.
template <bool kStats, class Samples, class Args, class FilterCall, class Accept>
void traceLanes(const Args* args, RTCRayN* ray, FilterCall&& filterCall, Accept&& accept) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  const unsigned N = args->N;
  CountersOf<kStats> counters;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay lane = laneRay(ray, N, i);
    auto onHit = [&](const detail::TriangleHit& h, unsigned primID, float tCur) -> float {
      HitPacket candidate;
      if (!acceptedByFilters(filterCall, args->geometryUserPtr, args->context, ray, N, i, args->geomID, lane, h, primID,
                             candidate))
        return tCur;
      return accept(i, candidate, h);
    };
    detail::traverse<kStats>(d->grid, samplesOf<Samples>(d), d->config, lane.geom, lane.tnear, lane.tfar, counters,
                             onHit);
  }
  addCounters(d, counters);
}

template <bool kStats, class Samples>
void intersectN(const RTCIntersectFunctionNArguments* args) {
  const unsigned N = args->N;
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, N);
  traceLanes<kStats, Samples>(
      args, RTCRayHitN_RayN(args->rayhit, N),
      [args](const RTCFilterFunctionNArguments* f) { rtcFilterIntersection(args, f); },
      [&](unsigned i, HitPacket& candidate, const detail::TriangleHit& h) {
        copyHit(reinterpret_cast<RTCHitN*>(&candidate), hit, N, i);
        return h.t;
      });
}

template <bool kStats, class Samples>
void occludedN(const RTCOccludedFunctionNArguments* args) {
  const unsigned N = args->N;
  RTCRayN* ray = args->ray;
  traceLanes<kStats, Samples>(
      args, ray, [args](const RTCFilterFunctionNArguments* f) { rtcFilterOcclusion(args, f); },
      [&](unsigned i, HitPacket&, const detail::TriangleHit&) {
        RTCRayN_tfar(ray, N, i) = -detail::kInf;  // Embree's mark of an occluded ray
        return -detail::kInf;
      });
}

// hf_bench's floor: the box clip every walk starts with, and nothing else. The empty asm keeps the
// compiler from dropping a clip whose result is otherwise unused.
inline void keepResult(bool in, float t0, float t1) { asm volatile("" : : "r"(in), "x"(t0), "x"(t1)); }

void clipOnlyIntersectN(const RTCIntersectFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay lane = laneRay(ray, args->N, i);
    float t0 = 0, t1 = 0;
    keepResult(detail::clipToBox(d->grid, lane.geom, lane.tnear, lane.tfar, t0, t1), t0, t1);
  }
}

void clipOnlyOccludedN(const RTCOccludedFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const LaneRay lane = laneRay(args->ray, args->N, i);
    float t0 = 0, t1 = 0;
    keepResult(detail::clipToBox(d->grid, lane.geom, lane.tnear, lane.tfar, t0, t1), t0, t1);
  }
}

// The box Embree culls with, widened by kBoxWiden (tolerances.h): Embree's default (non-robust) box test
// rounds, and far from the origin would otherwise drop rays that touch the terrain's edge or its flat
// floor. The walk clips to the exact box itself, so the widening changes no hit.
void boundsOf(const RTCBoundsFunctionArguments* args) {
  const auto* d = static_cast<const GeometryData*>(args->geometryUserPtr);
  using detail::kBoxWiden;
  auto lower = [](float v) { return v - kBoxWiden * std::fabs(v) - std::numeric_limits<float>::min(); };
  auto upper = [](float v) { return v + kBoxWiden * std::fabs(v) + std::numeric_limits<float>::min(); };
  RTCBounds* b = args->bounds_o;
  b->lower_x = lower(d->bounds.lower.x), b->lower_y = lower(d->bounds.lower.y), b->lower_z = lower(d->bounds.lower.z);
  b->upper_x = upper(d->bounds.upper.x), b->upper_y = upper(d->bounds.upper.y), b->upper_z = upper(d->bounds.upper.z);
}

template <class Samples>
void setWalkCallbacks(RTCGeometry g, bool collectStats) {
  rtcSetGeometryIntersectFunction(g, collectStats ? intersectN<true, Samples> : intersectN<false, Samples>);
  rtcSetGeometryOccludedFunction(g, collectStats ? occludedN<true, Samples> : occludedN<false, Samples>);
}

GeometryData* dataOf(RTCGeometry geometry) {
  auto* d = static_cast<GeometryData*>(rtcGetGeometryUserData(geometry));
  if (!d) throw Error("not a heightfield geometry (no hfembree data)");
  return d;
}

}  // namespace

RTCGeometry newHeightfieldGeometry(RTCDevice device, const Heightfield& hf, const GeometryOptions& options) {
  if (!device) throw Error("newHeightfieldGeometry: device is null");
  auto d = std::make_unique<GeometryData>();
  const uint32_t nx = hf.nx(), ny = hf.ny();
  d->heights = HeightfieldAccess::heights(hf);
  d->samples16 = HeightfieldAccess::samples16(hf);
  d->floatSamples = {d->heights.get()};
  d->uint16Samples = {d->samples16.get(), hf.quantization().offset, hf.quantization().scale};
  const bool quantized = hf.isQuantized();
  d->hierarchy = detail::buildHierarchy(hf, options.blockLevels, options.finestBlockCells);
  d->config = {options.cellBounds, options.prefetchSamples && hf.sampleBytes() > kPrefetchSampleBytes, options.lowStart,
               options.topLevelLoop, options.risingExit};
  const size_t rangeBytes = d->hierarchy.bytes;
  d->bounds = hf.bounds();
  if (options.shadingNormals) d->normals = std::make_unique<ShadingNormals>(hf);
  d->bytes = sizeof(GeometryData) + hf.sampleBytes() + rangeBytes + (d->normals ? d->normals->memoryBytes() : 0);

  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (!g) throw Error("rtcNewGeometry(USER) failed with Embree error " + std::to_string(rtcGetDeviceError(device)));
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, d.get());
  rtcSetGeometryBoundsFunction(g, boundsOf, nullptr);
  if (options.clipOnly) {
    rtcSetGeometryIntersectFunction(g, clipOnlyIntersectN);
    rtcSetGeometryOccludedFunction(g, clipOnlyOccludedN);
  } else if (quantized) {
    setWalkCallbacks<detail::Uint16Samples>(g, options.collectStats);
  } else {
    setWalkCallbacks<detail::FloatSamples>(g, options.collectStats);
  }
  rtcCommitGeometry(g);
  d.release();
  return g;
}

void releaseHeightfieldGeometry(RTCGeometry geometry) {
  if (!geometry) return;
  auto* d = static_cast<GeometryData*>(rtcGetGeometryUserData(geometry));
  rtcReleaseGeometry(geometry);
  delete d;
}

Vec3 shadingNormal(RTCGeometry geometry, unsigned primID, float u, float v) {
  const GeometryData* d = dataOf(geometry);
  if (!d->normals)
    throw Error("heightfield geometry was built without shading normals (GeometryOptions::shadingNormals)");
  return d->normals->interpolate(primID, u, v);
}

size_t heightfieldGeometryBytes(RTCGeometry geometry) { return dataOf(geometry)->bytes; }

TraversalStats traversalStats(RTCGeometry geometry) {
  const GeometryData* d = dataOf(geometry);
  TraversalStats s;
  s.rays = d->rays.load(), s.cellsVisited = d->cellsVisited.load(), s.cellsPassed = d->cellsPassed.load();
  s.triangleTests = d->triangleTests.load();
  s.blockLevels = d->grid.top;
  for (int l = 1; l <= d->grid.top && l <= TraversalStats::kMaxBlockLevels; ++l)
    s.blocksVisited[l - 1] = d->blocksVisited[l].load();
  return s;
}

void resetTraversalStats(RTCGeometry geometry) {
  GeometryData* d = dataOf(geometry);
  d->rays = 0, d->cellsVisited = 0, d->cellsPassed = 0, d->triangleTests = 0;
  for (auto& b : d->blocksVisited) b = 0;
}

}  // namespace hfe
