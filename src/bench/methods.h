// The ways of tracing a heightfield that hf_bench compares, each built into its own Embree scene. Every
// method is one row of a table (methods.cpp): its name, what it builds (the DDA with a walk configuration
// and options, a triangle BVH with scene flags, Embree's grid), and its memory estimate. An ablation of a
// walk lever (core/walk_config.h) is one row.
#pragma once
#include "bench/grid_geometry.h"
#include "bench/rays.h"
#include "core/walk_config.h"
#include "util/memory_monitor.h"

#include <hfembree/hfembree.h>

#include <hfembree/embree.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hfe::bench {

// What building a method over `samples` height samples adds to the process, from the bytes a sample
// measured on fBm 4096^2 (docs/BENCHMARKS.md): held after the build, and at the build's peak. The DDA
// methods share the heightfield's samples, so theirs is the hierarchy (and the floor's, nothing more).
struct MemoryEstimate {
  double heldPerSample = 0, peakPerSample = 0;
  double heldBytes = 0, peakBytes = 0;
};

enum class MethodKind { Dda, Floor, Bvh, Grid };

struct MethodSpec {
  const char* name;
  MethodKind kind;
  MemoryEstimate perSample;   // heldPerSample and peakPerSample only
  detail::WalkConfig walk{};  // Dda and Floor
  bool shadingNormals = false;
  bool sixteenBit = false;                                  // traces the terrain's 16-bit heights (sixteenBitTerrain)
  RTCSceneFlags sceneFlags = RTC_SCENE_FLAG_NONE;           // Bvh
  RTCBuildQuality buildQuality = RTC_BUILD_QUALITY_MEDIUM;  // Bvh
};

// A method: a row of the table. The methods the code names have accessors; the rest are reached by name.
class Method {
 public:
  static Method dda();
  static Method dda16();
  static Method bvh();
  static Method bvhCompact();
  static Method grid();
  static Method floor();
  const MethodSpec& spec() const;
  bool operator==(Method other) const { return row_ == other.row_; }
  bool operator!=(Method other) const { return row_ != other.row_; }
  bool operator<(Method other) const { return row_ < other.row_; }  // table order

 private:
  friend const std::vector<Method>& allMethods();
  explicit Method(uint16_t row) : row_(row) {}
  uint16_t row_;
};

const std::vector<Method>& allMethods();
std::string methodName(Method m);
std::vector<std::string> methodNames(const std::vector<Method>& ms);
// Parses a method name as methodName() writes it; throws hfe::Error naming the valid ones.
Method parseMethod(const std::string& name);
bool isDda(Method m);  // the DDA geometry (not the floor)
// False for floor, the DDA geometry built with WalkConfig::clipOnly: it clips every ray to the box and
// hits nothing, so its hits are not compared with the reference's.
bool tracesSurface(Method m);
// Traces the terrain's 16-bit heights (dda16, dda16-tiled: MethodSpec::sixteenBit).
bool tracesSixteenBit(Method m);
MemoryEstimate estimateMemory(Method m, uint64_t samples);

// One method's committed scene over one heightfield, with what it cost to build.
class BuiltMethod {
 public:
  // Builds the method's geometry and scene on the device. collectStats applies to the DDA methods.
  // dda16 needs a 16-bit hf (sixteenBitTerrain), the others take the float terrain.
  // Throws hfe::Error when Embree fails (for example RTC_ERROR_OUT_OF_MEMORY past the monitor's limit).
  BuiltMethod(RTCDevice device, util::MemoryMonitor& monitor, const Heightfield& hf, Method method,
              bool collectStats = false);
  ~BuiltMethod();
  BuiltMethod(const BuiltMethod&) = delete;
  BuiltMethod& operator=(const BuiltMethod&) = delete;

  Method method() const { return method_; }
  RTCScene scene() const { return scene_; }
  double buildSeconds() const { return buildSeconds_; }
  int64_t embreeBytes() const { return embreeBytes_; }          // retained after the commit
  int64_t embreePeakBytes() const { return embreePeakBytes_; }  // highest during the build
  int64_t libraryBytes() const { return libraryBytes_; }        // hfe::heightfieldGeometryBytes
  // Rewrites the primIDs of hits from this method's scene as pbrt primIDs (only the grid's differ).
  void toPbrtPrimIDs(std::vector<Hit>* hits) const;
  TraversalStats stats() const;
  void resetStats() const;

 private:
  void release();
  Method method_;
  RTCScene scene_ = nullptr;
  RTCGeometry heightfield_ = nullptr;  // the DDA geometry, released with releaseHeightfieldGeometry
  std::unique_ptr<GridGeometry> grid_;
  double buildSeconds_ = 0;
  int64_t embreeBytes_ = 0, embreePeakBytes_ = 0, libraryBytes_ = 0;
};

}  // namespace hfe::bench
