// Embree glue: the heightfield as an RTC_GEOMETRY_TYPE_USER geometry with one primitive, whose bounds,
// intersect and occluded callbacks run the 2D-DDA of traversal.h. Packets (N > 1) are traced lane by
// lane; inactive lanes are never read for tracing nor written.
#include <hfembree/hfembree.h>

#include "traversal.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace hfe {

// Grants the geometry a share of the Heightfield's samples instead of a copy.
struct HeightfieldAccess {
  static std::shared_ptr<const float[]> heights(const Heightfield& hf) { return hf.heights_; }
};

namespace {

struct GeometryData {
  std::shared_ptr<const float[]> heights;
  std::unique_ptr<float[]> ranges[detail::kMaxLevels];  // per level: [min, max] of each cell or block
  detail::TraversalGrid grid;
  Bounds bounds;
  std::unique_ptr<ShadingNormals> normals;
  size_t bytes = 0;
  int blockLevels = 0;
  std::atomic<uint64_t> rays{0}, cellsVisited{0}, cellsPassed{0}, triangleTests{0};
  std::atomic<uint64_t> blocksVisited[detail::kMaxLevels] = {};  // [L], L >= 1
};

// Embree's packets are at most 16 wide; a hit packet of that width for the filter callbacks.
constexpr unsigned kMaxPacket = 16;
struct alignas(64) HitPacket {
  uint32_t words[kMaxPacket * (7 + RTC_MAX_INSTANCE_LEVEL_COUNT)];
};

void writeHit(RTCHitN* hit, unsigned N, unsigned i, const detail::TriangleHit& h, unsigned primID,
              unsigned geomID, const RTCIntersectContext* context) {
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

detail::RayGeom rayOf(RTCRayN* ray, unsigned N, unsigned i) {
  return {{RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i)},
          {RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i)}};
}

template <bool kStats>
void addCounters(GeometryData* d, const detail::TraversalCounters& c) {
  if (!kStats) return;
  d->rays.fetch_add(c.rays, std::memory_order_relaxed);
  d->cellsVisited.fetch_add(c.cellsVisited, std::memory_order_relaxed);
  d->cellsPassed.fetch_add(c.cellsPassed, std::memory_order_relaxed);
  d->triangleTests.fetch_add(c.triangleTests, std::memory_order_relaxed);
  for (int l = 1; l < detail::kMaxLevels; ++l) d->blocksVisited[l].fetch_add(c.blocksVisited[l], std::memory_order_relaxed);
}

// Offers a candidate hit of lane i to the filters (geometry and context) through filterCall, which is
// rtcFilterIntersection or rtcFilterOcclusion bound to the callback's arguments. Embree's filters read the
// candidate's distance from the ray's tfar: it is set to the candidate's t for the call and restored if
// the candidate is rejected. On acceptance the candidate, as the filters left it, is in `candidate`.
template <class FilterCall>
bool acceptedByFilters(FilterCall&& filterCall, void* userPtr, RTCIntersectContext* context, RTCRayN* ray,
                       unsigned N, unsigned i, unsigned geomID, const detail::TriangleHit& h, unsigned primID,
                       HitPacket& candidate) {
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

template <bool kCellBounds, int kLevels, bool kStats>
void intersectN(const RTCIntersectFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  const unsigned N = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, N);
  auto filterCall = [args](const RTCFilterFunctionNArguments* f) { rtcFilterIntersection(args, f); };
  detail::TraversalCounters counters;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    auto onHit = [&](const detail::TriangleHit& h, unsigned primID, float tCur) -> float {
      HitPacket candidate;
      if (!acceptedByFilters(filterCall, args->geometryUserPtr, args->context, ray, N, i, args->geomID, h, primID,
                             candidate))
        return tCur;
      copyHit(reinterpret_cast<RTCHitN*>(&candidate), hit, N, i);
      return h.t;
    };
    detail::traverse<kCellBounds, kLevels, kStats>(d->grid, rayOf(ray, N, i), RTCRayN_tnear(ray, N, i),
                                                   RTCRayN_tfar(ray, N, i), counters, onHit);
  }
  addCounters<kStats>(d, counters);
}

template <bool kCellBounds, int kLevels, bool kStats>
void occludedN(const RTCOccludedFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  const unsigned N = args->N;
  RTCRayN* ray = args->ray;
  auto filterCall = [args](const RTCFilterFunctionNArguments* f) { rtcFilterOcclusion(args, f); };
  detail::TraversalCounters counters;
  for (unsigned i = 0; i < N; ++i) {
    if (args->valid[i] == 0) continue;
    auto onHit = [&](const detail::TriangleHit& h, unsigned primID, float tCur) -> float {
      HitPacket candidate;
      if (!acceptedByFilters(filterCall, args->geometryUserPtr, args->context, ray, N, i, args->geomID, h, primID,
                             candidate))
        return tCur;
      RTCRayN_tfar(ray, N, i) = -detail::kInf;  // Embree's mark of an occluded ray
      return -detail::kInf;
    };
    detail::traverse<kCellBounds, kLevels, kStats>(d->grid, rayOf(ray, N, i), RTCRayN_tnear(ray, N, i),
                                                   RTCRayN_tfar(ray, N, i), counters, onHit);
  }
  addCounters<kStats>(d, counters);
}

// hf_bench's floor: the box clip every walk starts with, and nothing else. The empty asm keeps the
// compiler from dropping a clip whose result is otherwise unused.
inline void keepResult(bool in, float t0, float t1) { asm volatile("" : : "r"(in), "x"(t0), "x"(t1)); }

void clipOnlyIntersectN(const RTCIntersectFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    float t0 = 0, t1 = 0;
    const bool in = detail::clipToBox(d->grid, rayOf(ray, args->N, i), RTCRayN_tnear(ray, args->N, i),
                                      RTCRayN_tfar(ray, args->N, i), t0, t1);
    keepResult(in, t0, t1);
  }
}

void clipOnlyOccludedN(const RTCOccludedFunctionNArguments* args) {
  auto* d = static_cast<GeometryData*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    float t0 = 0, t1 = 0;
    const bool in = detail::clipToBox(d->grid, rayOf(args->ray, args->N, i), RTCRayN_tnear(args->ray, args->N, i),
                                      RTCRayN_tfar(args->ray, args->N, i), t0, t1);
    keepResult(in, t0, t1);
  }
}

// The box Embree culls with, widened by a few ulps of its coordinates: Embree's default (non-robust) box
// test rounds, and far from the origin would otherwise drop rays that touch the terrain's edge or its
// flat floor. The walk clips to the exact box itself, so the widening changes no hit.
void boundsOf(const RTCBoundsFunctionArguments* args) {
  const auto* d = static_cast<const GeometryData*>(args->geometryUserPtr);
  constexpr float kWiden = 8.0f * std::numeric_limits<float>::epsilon();
  auto lower = [](float v) { return v - kWiden * std::fabs(v) - std::numeric_limits<float>::min(); };
  auto upper = [](float v) { return v + kWiden * std::fabs(v) + std::numeric_limits<float>::min(); };
  RTCBounds* b = args->bounds_o;
  b->lower_x = lower(d->bounds.lower.x), b->lower_y = lower(d->bounds.lower.y), b->lower_z = lower(d->bounds.lower.z);
  b->upper_x = upper(d->bounds.upper.x), b->upper_y = upper(d->bounds.upper.y), b->upper_z = upper(d->bounds.upper.z);
}

template <bool kCellBounds, int kLevels, bool kStats>
void setCallbacks(RTCGeometry g) {
  rtcSetGeometryIntersectFunction(g, intersectN<kCellBounds, kLevels, kStats>);
  rtcSetGeometryOccludedFunction(g, occludedN<kCellBounds, kLevels, kStats>);
}

// The callbacks for a set of options, chosen once here so the hot path has no branch on them.
template <bool kCellBounds, int kLevels>
void setCallbacks(RTCGeometry g, int levels, bool stats) {
  if constexpr (kLevels > 1) {
    if (levels < kLevels) return setCallbacks<kCellBounds, kLevels - 1>(g, levels, stats);
  }
  stats ? setCallbacks<kCellBounds, kLevels, true>(g) : setCallbacks<kCellBounds, kLevels, false>(g);
}

// [min, max] of each block of a level from those of its children one level down; edge blocks may have
// fewer children.
std::unique_ptr<float[]> blockRanges(const float* child, const detail::Axis& cx, const detail::Axis& cy,
                                     const detail::Axis& bx, const detail::Axis& by) {
  using detail::kFanout;
  std::unique_ptr<float[]> ranges(new float[2 * size_t(bx.count) * by.count]);
  for (uint32_t bj = 0; bj < by.count; ++bj)
    for (uint32_t bi = 0; bi < bx.count; ++bi) {
      float lo = detail::kInf, hi = -detail::kInf;
      for (uint32_t j = bj * kFanout; j < std::min(cy.count, (bj + 1) * kFanout); ++j)
        for (uint32_t i = bi * kFanout; i < std::min(cx.count, (bi + 1) * kFanout); ++i) {
          lo = std::fmin(lo, child[2 * (size_t(j) * cx.count + i)]);
          hi = std::fmax(hi, child[2 * (size_t(j) * cx.count + i) + 1]);
        }
      ranges[2 * (size_t(bj) * bx.count + bi)] = lo;
      ranges[2 * (size_t(bj) * bx.count + bi) + 1] = hi;
    }
  return ranges;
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
  const size_t cells = size_t(nx - 1) * (ny - 1);
  d->ranges[0].reset(new float[2 * cells]);
  for (uint32_t j = 0; j + 1 < ny; ++j) {
    const float* row0 = d->heights.get() + size_t(j) * nx;
    const float* row1 = row0 + nx;
    float* range = d->ranges[0].get() + 2 * size_t(j) * (nx - 1);
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      range[2 * i] = std::fmin(std::fmin(row0[i], row0[i + 1]), std::fmin(row1[i], row1[i + 1]));
      range[2 * i + 1] = std::fmax(std::fmax(row0[i], row0[i + 1]), std::fmax(row1[i], row1[i + 1]));
    }
  }
  const Placement& p = hf.placement();
  detail::TraversalGrid& grid = d->grid;
  grid.x[0] = detail::cellAxis(p.x0, p.dx, nx);
  grid.y[0] = detail::cellAxis(p.y0, p.dy, ny);
  grid.ranges[0] = d->ranges[0].get();
  size_t rangeBytes = 2 * cells * sizeof(float);
  // A block level pays only while it has more than two blocks along a side (measured: a third level of
  // 2x2 blocks over 1000^2 cost 3-8 % on camera and grazing rays, one of 8x8 over 4096^2 saved 5-15 %).
  int levels = 1;
  for (uint32_t scale = detail::kFanout; options.blockLevels && levels < detail::kMaxLevels;
       scale *= detail::kFanout, ++levels) {
    const detail::Axis bx = detail::blockAxis(grid.x[0], scale), by = detail::blockAxis(grid.y[0], scale);
    if (bx.count <= 2 && by.count <= 2) break;
    d->ranges[levels] = blockRanges(grid.ranges[levels - 1], grid.x[levels - 1], grid.y[levels - 1], bx, by);
    grid.x[levels] = bx;
    grid.y[levels] = by;
    grid.ranges[levels] = d->ranges[levels].get();
    rangeBytes += 2 * size_t(bx.count) * by.count * sizeof(float);
  }
  grid.heights = d->heights.get();
  grid.zmin = hf.minHeight();
  grid.zmax = hf.maxHeight();
  d->bounds = hf.bounds();
  if (options.shadingNormals) d->normals = std::make_unique<ShadingNormals>(hf);
  d->bytes = sizeof(GeometryData) + hf.sampleCount() * sizeof(float) + rangeBytes +
             (d->normals ? d->normals->memoryBytes() : 0);

  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (!g) throw Error("rtcNewGeometry(USER) failed with Embree error " + std::to_string(rtcGetDeviceError(device)));
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, d.get());
  rtcSetGeometryBoundsFunction(g, boundsOf, nullptr);
  d->blockLevels = levels - 1;
  if (options.clipOnly) {
    rtcSetGeometryIntersectFunction(g, clipOnlyIntersectN);
    rtcSetGeometryOccludedFunction(g, clipOnlyOccludedN);
  } else if (options.cellBounds)
    setCallbacks<true, detail::kMaxLevels>(g, levels, options.collectStats);
  else
    setCallbacks<false, detail::kMaxLevels>(g, levels, options.collectStats);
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
  if (!d->normals) throw Error("heightfield geometry was built without shading normals (GeometryOptions::shadingNormals)");
  return d->normals->interpolate(primID, u, v);
}

size_t heightfieldGeometryBytes(RTCGeometry geometry) { return dataOf(geometry)->bytes; }

TraversalStats traversalStats(RTCGeometry geometry) {
  const GeometryData* d = dataOf(geometry);
  TraversalStats s;
  s.rays = d->rays.load(), s.cellsVisited = d->cellsVisited.load(), s.cellsPassed = d->cellsPassed.load();
  s.triangleTests = d->triangleTests.load();
  s.blockLevels = d->blockLevels;
  for (int l = 1; l <= d->blockLevels && l <= TraversalStats::kMaxBlockLevels; ++l)
    s.blocksVisited[l - 1] = d->blocksVisited[l].load();
  return s;
}

void resetTraversalStats(RTCGeometry geometry) {
  GeometryData* d = dataOf(geometry);
  d->rays = 0, d->cellsVisited = 0, d->cellsPassed = 0, d->triangleTests = 0;
  for (auto& b : d->blocksVisited) b = 0;
}

}  // namespace hfe
