// hfembree: a terrain heightfield as an Embree user geometry, traced with a 2D-DDA over its cells, and
// the same surface as a native Embree triangle mesh (the reference the DDA agrees with). Embree 3 or 4,
// whichever hfembree was built against (<hfembree/embree.h>: HFE_EMBREE_VERSION).
//
// The core knows only Embree. It prints nothing, keeps no global state and does no file I/O.
#pragma once

#include <hfembree/embree.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>

namespace hfe {

// Every invalid input is reported as an hfe::Error naming the problem and the offending value.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Sample (i, j) sits at (x0 + i*dx, y0 + j*dy). The float expression is evaluated exactly so, and only
// in Heightfield::vertex(), by the triangle mesh and the DDA alike: both see bit-identical vertices.
struct Placement {
  float x0 = 0, y0 = 0, dx = 1, dy = 1;
};

struct Vec3 {
  float x = 0, y = 0, z = 0;
};

struct Bounds {
  Vec3 lower, upper;
};

// Largest accepted grid. Each side must stay below 2^24 so that float(i) is exact, and the sample count
// below 2^30 so that primIDs (2 per cell) fit in 31 bits and the heights in 4 GiB.
constexpr uint32_t kMaxSide = (1u << 24) - 1;
constexpr uint64_t kMaxSamples = uint64_t(1) << 30;
// Largest |coordinate| of a vertex (placement and heights alike); the constructors refuse more (hfe::Error)
// rather than build what no ray can hit. The triangle test, Embree's mesh and the DDA alike, multiplies
// three coordinate differences in float: (2e12)^3 = 8e36 stays below FLT_MAX = 3.4e38, while at a uniform
// scale of 1e13 both geometries miss every ray (measured; the differential fuzz target found it). A ray's
// origin must be as near for its hits to be found: the same products take its distance to the triangle.
// (Past 1.844e18 Embree's builders would also drop the geometry whole.)
constexpr float kMaxCoordinate = 1e12f;

// 16-bit heights: sample q (0..65535) is the height offset + scale * q, that float expression evaluated
// exactly so (a product rounded, then a sum rounded; never an FMA) by the library alone, for both
// geometries. scale > 0 and offset finite, with offset + scale * 65535 finite.
struct Quantization {
  float offset = 0, scale = 1;
};

class Heightfield {
 public:
  // heights[j*nx + i] is the height of sample (i, j); nx, ny >= 2. Copies the samples.
  // Without a placement the samples span the unit square, as pbrt's heightfield:
  // dx = 1/(nx-1), dy = 1/(ny-1).
  Heightfield(uint32_t nx, uint32_t ny, const float* heights);
  Heightfield(uint32_t nx, uint32_t ny, const float* heights, const Placement& placement);
  // The same with 16-bit samples (2 bytes a sample instead of 4): samples[j*nx + i] is sample (i, j),
  // its height quantization.offset + quantization.scale * samples[j*nx + i]. Copies the samples.
  Heightfield(uint32_t nx, uint32_t ny, const uint16_t* samples, const Quantization& quantization);
  Heightfield(uint32_t nx, uint32_t ny, const uint16_t* samples, const Quantization& quantization,
              const Placement& placement);

  uint32_t nx() const { return nx_; }
  uint32_t ny() const { return ny_; }
  uint64_t sampleCount() const { return uint64_t(nx_) * ny_; }
  uint64_t cellCount() const { return uint64_t(nx_ - 1) * (ny_ - 1); }
  uint32_t triangleCount() const { return uint32_t(2 * cellCount()); }
  const Placement& placement() const { return placement_; }
  // Float heights, row-major; nullptr for a 16-bit heightfield (read height() or quantizedSamples()).
  const float* heights() const { return heights_.get(); }
  bool isQuantized() const { return samples16_ != nullptr; }
  // 16-bit samples, row-major, and their quantization; nullptr (and {0, 1}) for a float heightfield.
  const uint16_t* quantizedSamples() const { return samples16_.get(); }
  const Quantization& quantization() const { return quantization_; }
  // The height of sample (i, j), either storage: for 16 bits, decoded as the geometries decode it.
  float height(uint32_t i, uint32_t j) const {
    const size_t k = size_t(j) * nx_ + i;
    return heights_ ? heights_[k] : decodedHeight(k);
  }
  // Bytes of the samples themselves: 4 or 2 a sample.
  size_t sampleBytes() const { return size_t(sampleCount()) * (samples16_ ? sizeof(uint16_t) : sizeof(float)); }
  float minHeight() const { return zmin_; }
  float maxHeight() const { return zmax_; }

  // The position of sample (i, j), bit for bit as both geometries use it. Out of line on purpose: the
  // library computes it with -ffp-contract=off, so an application's flags (-march=native, -ffp-contract)
  // cannot turn it into an FMA that moves the vertex by an ulp from the library's.
  Vec3 vertex(uint32_t i, uint32_t j) const;
  // The box of all vertices (exact, no padding).
  Bounds bounds() const;

  // Texture coordinates of a point of a hit, as pbrt's heightfield: s = x/(nx-1), t = y/(ny-1) in grid
  // units, where (primID, u, v) is the hit as either geometry reports it.
  void textureCoords(unsigned primID, float u, float v, float* s, float* t) const;

 private:
  float decodedHeight(size_t k) const;  // out of line, for the same reason as vertex()

  uint32_t nx_, ny_;
  Placement placement_;
  // Exactly one of the two is set; shared with the geometries made from this heightfield.
  std::shared_ptr<const float[]> heights_;
  std::shared_ptr<const uint16_t[]> samples16_;
  Quantization quantization_;
  float zmin_, zmax_;
  friend struct HeightfieldAccess;
};

// 16-bit heights from float ones, exactly: every height must be q.offset + q.scale * n for an integer n
// in [0, 65535] (as Quantization defines it, bit for bit), else hfe::Error naming the first sample that
// is not. Placement kept. A 16-bit heightfield is returned as is if its quantization is q.
Heightfield quantizeHeights(const Heightfield& hf, const Quantization& q);
// On purpose, lossy: offset = the lowest height, scale = (highest - lowest) / 65535 (a flat field: 1), each
// sample the nearest n (clamped to [0, 65535]). *maxError, if given, receives the largest |new - old|
// height over all samples.
Heightfield quantizeHeightsLossy(const Heightfield& hf, float* maxError = nullptr);

// Per-vertex shading normals, the original report's smooth shading: each sample keeps the average dpdu
// and dpdv of its up to six adjacent triangles; a hit interpolates them with its barycentrics and crosses
// them. On a grid the tangents are (1, 0, a) and (0, 1, b) with slopes a, b: two floats a sample suffice.
// Built only when asked for.
class ShadingNormals {
 public:
  explicit ShadingNormals(const Heightfield& hf);
  // The unit normal at a hit (primID, u, v) of either geometry, in the heightfield's own space.
  Vec3 interpolate(unsigned primID, float u, float v) const;
  size_t memoryBytes() const { return size_t(nx_) * ny_ * 2 * sizeof(float); }

 private:
  uint32_t nx_, ny_;
  std::shared_ptr<const float[]> slopes_;  // (a, b) per sample, row-major
};

struct GeometryOptions {
  // Build per-vertex shading normals with the geometry (see shadingNormal()). Off: no memory for them.
  bool shadingNormals = false;
  // Count cells visited, cells whose range passed and triangle tests (see traversalStats()). Costs atomic
  // increments on every ray; for measurement only.
  bool collectStats = false;
#if HFE_EMBREE_VERSION >= 4
  // Also run the filter of each query's QueryContext (below) on the geometry's hits, after its own filter
  // (rtcSetGeometryIntersectFilterFunction), as Embree runs the filter of RTCIntersectArguments on its own
  // geometries. On: every query of a scene holding the geometry must pass a QueryContext.
  bool filterFromContext = false;
#endif
};

#if HFE_EMBREE_VERSION >= 4
// Embree 4 hands a user geometry's callbacks the query's context but not its arguments, and
// rtcInvokeIntersectFilterFromGeometry runs the geometry's own filter alone: the filter of
// RTCIntersectArguments / RTCOccludedArguments never reaches a heightfield's hits by itself. For a geometry
// built with filterFromContext, pass it in this context as well:
//   hfe::QueryContext context(filter);
//   RTCIntersectArguments args;
//   rtcInitIntersectArguments(&args);
//   args.context = &context.embree;
//   args.filter = filter;  // for Embree's own geometries (with RTC_SCENE_FLAG_FILTER_FUNCTION_IN_ARGUMENTS)
// (Embree 3's rtcFilterIntersection runs both filters, the context's included: nothing to do there.)
struct QueryContext {
  RTCRayQueryContext embree;  // first: the callbacks find the rest of the struct from its address
  RTCFilterFunctionN filter;
  explicit QueryContext(RTCFilterFunctionN filter_ = nullptr) : filter(filter_) { rtcInitRayQueryContext(&embree); }
};
#endif

// A committed Embree user geometry that traces hf with the 2D-DDA. It holds its own reference to the
// heights, so hf may be destroyed afterwards. The caller attaches it to scenes as any geometry.
//
// Embree has no destruction callback for user geometries, so the traversal data cannot die with the
// Embree handle by itself: release the geometry with releaseHeightfieldGeometry() (which also drops the
// caller's Embree reference) once no scene uses it any more, i.e. after rtcReleaseScene, or after
// rtcDetachGeometry and rtcCommitScene.
RTCGeometry newHeightfieldGeometry(RTCDevice device, const Heightfield& hf, const GeometryOptions& options = {});
void releaseHeightfieldGeometry(RTCGeometry geometry);

// The functions below take a geometry made by newHeightfieldGeometry (they read its user data, which the
// application must leave alone).
//
// The interpolated shading normal at a hit of a heightfield geometry built with shadingNormals on.
// Throws hfe::Error if the geometry has none.
Vec3 shadingNormal(RTCGeometry geometry, unsigned primID, float u, float v);

// A hit's point and how far rounding may have moved it: for each axis, |exact - p| <= error, where exact is
// the point the hit names exactly, (1-u-v)*v0 + u*v1 + v*v2 over the float vertices of its triangle.
struct HitPoint {
  Vec3 p;
  Vec3 error;
};
// The point of a hit (primID, u, v) of either geometry, in the heightfield's own space, with its bound.
// Embree's convention: u weights the triangle's second vertex, v its third (the triangles as
// newTriangleGeometry lists them). Takes the heightfield, not a geometry; hfe::Error for a primID past
// hf.triangleCount().
HitPoint hitPoint(const Heightfield& hf, unsigned primID, float u, float v);
// The same for any triangle (v0, v1, v2) and hit (u, v) on it, such as a mesh of the application's own.
HitPoint hitPoint(const Vec3& v0, const Vec3& v1, const Vec3& v2, float u, float v);
// The origin of a secondary ray of direction w that leaves the hit (a shadow or reflection ray), to trace
// with tnear = 0: p moved along Ng (the geometric normal Embree reports, any length) to w's side, by the
// most the error box reaches along it, each coordinate then one float further from p (pbrt-v4's offset).
// The triangle's exact plane is then strictly behind the origin, and neither geometry finds the triangle
// again (tests/test_hit_point.cpp: none of 14 million such rays; from p itself, about half do). In the
// space of hit and Ng: for a heightfield inside an instance, object space; the rounding of the origin's
// way to world space and Embree's back through the instance is then the application's to allow for (the
// tracer, src/render/render_scene.cpp, takes it as a tnear). hfe::Error if Ng is zero or not finite.
Vec3 offsetRayOrigin(const HitPoint& hit, const Vec3& Ng, const Vec3& w);

// Bytes the library itself holds for a heightfield geometry: heights, block ranges, normals if any.
// Embree's own allocations for it are not included (measure those with a device memory monitor).
size_t heightfieldGeometryBytes(RTCGeometry geometry);

struct TraversalStats {
  static constexpr int kMaxBlockLevels = 24;
  uint64_t rays = 0;           // rays whose segment overlapped the heightfield's box
  uint64_t cellsVisited = 0;   // cells the walk entered (the wide walk: those whose box and range met the ray)
  uint64_t cellsPassed = 0;    // cells whose height range overlapped the ray
  uint64_t triangleTests = 0;  // ray-triangle tests run
  // blocksVisited[l-1]: blocks of hierarchy level l (l = 1 is the finest blocks) whose range the walk
  // tested; blockLevels of them exist for this geometry. For the wide walk (grids above 64 cells a side), the
  // nodes of level l (4^l cells a side; l = 1 holds cells) whose children it tested.
  uint64_t blocksVisited[kMaxBlockLevels] = {};
  int blockLevels = 0;
};
// Counters of a geometry built with collectStats on (all zero otherwise); reset sets them to zero.
TraversalStats traversalStats(RTCGeometry geometry);
void resetTraversalStats(RTCGeometry geometry);

// The same surface as a native Embree triangle mesh with pbrt's split:
//   cell (i, j): k=0 = (v(i,j), v(i+1,j), v(i+1,j+1)), k=1 = (v(i,j), v(i+1,j+1), v(i,j+1)),
//   primID = 2*(j*(nx-1) + i) + k.
// Committed; Embree owns the vertex and index buffers, so rtcReleaseGeometry frees everything. Vertex
// buffer 0 is RTC_FORMAT_FLOAT3, 12 bytes a vertex, vertex (i, j) at j*nx + i, each exactly vertex(i, j);
// the index buffer is RTC_FORMAT_UINT3, triangle primID at primID.
RTCGeometry newTriangleGeometry(RTCDevice device, const Heightfield& hf);

// The cell (i, j) and triangle k of a primID of either geometry.
struct CellTriangle {
  uint32_t i, j, k;
};
inline CellTriangle cellOfPrimitive(const Heightfield& hf, unsigned primID) {
  const uint32_t cell = primID >> 1;
  return {cell % (hf.nx() - 1), cell / (hf.nx() - 1), primID & 1u};
}

}  // namespace hfe
