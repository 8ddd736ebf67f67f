// A heightfield geometry: its data built from a Heightfield and a walk configuration, its callbacks chosen
// once (core/geometry_data.h), and the public calls that read it back.
#include "core/embree_api.h"
#include "core/geometry_data.h"
#include "core/traversal.h"
#include "core/walk_config.h"
#include "core/wide_walk.h"

#include <algorithm>
#include <string>

namespace hfe {

// Grants the geometry a share of the Heightfield's samples instead of a copy.
struct HeightfieldAccess {
  static std::shared_ptr<const float[]> heights(const Heightfield& hf) { return hf.heights_; }
  static std::shared_ptr<const uint16_t[]> samples16(const Heightfield& hf) { return hf.samples16_; }
};

namespace {

using detail::GeometryData;

// Samples beyond this many bytes get prefetched (WalkConfig::prefetchSamples). Measured for the rows of
// samples alone, camera and random rays, 1 thread, ratio of ns a ray without / with: fBm 1000^2 (4 MB)
// 0.97 and 1.00, 2048^2 0.99 and 1.22, 4096^2 1.04 and 1.17, 16385^2 1.10 and 1.09; the children's
// ranges on top of that: 4096^2 1.01 and 1.08, 16385^2 1.06 and 1.07.
constexpr size_t kPrefetchSampleBytes = size_t(8) << 20;

// The walk's levers (core/traversal.h) for a configuration on this heightfield.
unsigned leversOf(const detail::WalkConfig& c, const Heightfield& hf) {
  using namespace detail;
  return (c.cellBounds ? kCellBounds : 0u) |
         (c.prefetchSamples && hf.sampleBytes() > kPrefetchSampleBytes ? kPrefetch : 0u) |
         (c.lowStart ? kLowStart : 0u) | (c.topLevelLoop ? kTopLevelLoop : 0u) | (c.risingExit ? kRisingExit : 0u);
}

// Whether any of the scalar walk's levers differs from the shipped scalar walk.
bool usesScalarLevers(const detail::WalkConfig& c) {
  const detail::WalkConfig d;
  return c.cellBounds != d.cellBounds || c.blockLevels != d.blockLevels || c.finestBlockCells != d.finestBlockCells ||
         c.lowStart != d.lowStart || c.topLevelLoop != d.topLevelLoop || c.risingExit != d.risingExit;
}

void setWideCallbacks(RTCGeometry g, detail::Isa isa, bool quantized, bool tiled, bool collectStats) {
  using detail::Isa;
  switch (isa == Isa::Best ? detail::bestIsa() : isa) {
    case Isa::Avx512: return detail::setWideWalkCallbacksAvx512(g, quantized, tiled, collectStats);
    case Isa::Avx2: return detail::setWideWalkCallbacksAvx2(g, quantized, tiled, collectStats);
    default: return detail::setWideWalkCallbacksSse2(g, quantized, tiled, collectStats);
  }
}

// The samples in tiles (WalkConfig::tiledSamples) instead of the Heightfield's: its bytes.
size_t useTiledSamples(GeometryData& d, const Heightfield& hf) {
  using namespace detail;
  const TileLayout layout = TileLayout::of(hf.nx(), hf.ny());
  if (hf.isQuantized()) {
    d.tiledSamples16 = tileSamples(d.samples16.get(), hf.nx(), hf.ny(), layout);
    d.tiledUint16Samples = {d.tiledSamples16.get(), layout, hf.quantization().offset, hf.quantization().scale};
  } else {
    d.tiledHeights = tileSamples(d.heights.get(), hf.nx(), hf.ny(), layout);
    d.tiledFloatSamples = {d.tiledHeights.get(), layout};
  }
  d.heights.reset(), d.samples16.reset();
  d.floatSamples = {}, d.uint16Samples = {};
  return layout.count() * (hf.isQuantized() ? sizeof(uint16_t) : sizeof(float));
}

GeometryData* dataOf(RTCGeometry geometry) {
  auto* d = static_cast<GeometryData*>(rtcGetGeometryUserData(geometry));
  if (!d) throw Error("not a heightfield geometry (no hfembree data)");
  return d;
}

}  // namespace

RTCGeometry detail::newHeightfieldGeometry(RTCDevice device, const Heightfield& hf, const GeometryOptions& options,
                                           const WalkConfig& config) {
  if (!device) throw Error("newHeightfieldGeometry: device is null");
  using Walk = detail::WalkConfig::Walk;
  const bool wide =
      !config.clipOnly && (config.walk == Walk::Wide ||
                           (config.walk == Walk::ByGrid && std::max(hf.nx(), hf.ny()) - 1 > detail::kScalarGridCells));
  if (wide && usesScalarLevers(config))
    throw Error(
        "WalkConfig: cellBounds, blockLevels, finestBlockCells, lowStart, topLevelLoop and "
        "risingExit are the scalar walk's levers; this grid takes the wide walk (walk = Walk::Scalar forces "
        "the scalar one)");
  if (!wide && (config.isa != detail::Isa::Best || config.tiledSamples) && !config.clipOnly)
    throw Error(
        "WalkConfig: an instruction set and tiled samples are the wide walk's; this grid takes the scalar walk "
        "(walk = Walk::Wide forces the wide one)");
  if (!wide && !(config.flatNodes && config.fastStart) && !config.clipOnly)
    throw Error(
        "WalkConfig: flatNodes and fastStart are the wide walk's levers; this grid takes the scalar walk (walk = "
        "Walk::Wide forces the wide one)");
  if (wide && !detail::isaSupported(config.isa))
    throw Error(std::string("WalkConfig: this CPU cannot run the wide walk for ") + detail::isaName(config.isa));
  auto d = std::make_unique<GeometryData>();
  d->heights = HeightfieldAccess::heights(hf);
  d->samples16 = HeightfieldAccess::samples16(hf);
  d->floatSamples = {d->heights.get()};
  d->uint16Samples = {d->samples16.get(), hf.quantization().offset, hf.quantization().scale};
  // Each walk's data only: the wide tree, or the scalar walk's blocks (the axes are in both).
  d->hierarchy = buildHierarchy(hf, config.blockLevels && !wide, config.finestBlockCells);
  if (wide) d->wide = buildWideTree(hf, config.flatNodes);
  d->widePrefetch = config.prefetchSamples && hf.sampleBytes() > kPrefetchSampleBytes;
  d->wideFastStart = config.fastStart;
  d->bounds = hf.bounds();
  if (options.shadingNormals) d->normals = std::make_unique<ShadingNormals>(hf);
  d->filterFromContext = rtc::filterFromContext(options);
  const bool tiled = wide && config.tiledSamples;
  const size_t sampleBytes = tiled ? useTiledSamples(*d, hf) : hf.sampleBytes();
  d->bytes = sizeof(GeometryData) + sampleBytes + d->hierarchy.bytes + d->wide.bytes +
             (d->normals ? d->normals->memoryBytes() : 0);

  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  if (!g) throw Error("rtcNewGeometry(USER) failed with Embree error " + std::to_string(rtcGetDeviceError(device)));
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, d.get());
  setBoundsCallback(g);
  if (config.clipOnly) {
    setFloorCallbacks(g);
  } else if (wide) {
    setWideCallbacks(g, config.isa, hf.isQuantized(), tiled, options.collectStats);
  } else if (!setWalkCallbacks(g, hf.isQuantized(), options.collectStats, leversOf(config, hf))) {
    rtcReleaseGeometry(g);
    throw Error(
        "WalkConfig: the walk is compiled for the shipped levers with at most one of cellBounds, lowStart, "
        "topLevelLoop and risingExit off");
  }
  rtcCommitGeometry(g);
  d.release();
  return g;
}

RTCGeometry newHeightfieldGeometry(RTCDevice device, const Heightfield& hf, const GeometryOptions& options) {
  return detail::newHeightfieldGeometry(device, hf, options, detail::WalkConfig{});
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
  s.blockLevels = d->wide.levels ? d->wide.levels : d->grid().top;
  for (int l = 1; l <= s.blockLevels && l <= TraversalStats::kMaxBlockLevels; ++l)
    s.blocksVisited[l - 1] = d->blocksVisited[l].load();
  return s;
}

void resetTraversalStats(RTCGeometry geometry) {
  GeometryData* d = dataOf(geometry);
  d->rays = 0, d->cellsVisited = 0, d->cellsPassed = 0, d->triangleTests = 0;
  for (auto& b : d->blocksVisited) b = 0;
}

}  // namespace hfe
