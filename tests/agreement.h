// The agreement harness: the same rays through a scene of DDA heightfield geometries and through the same
// scene built from native Embree triangle meshes (the oracle), compared ray by ray. Disagreements the
// contract allows are classified with the double-precision brute force (brute_force.h):
//   shared edge: both hit at the same t, on two triangles that share a vertex or an edge;
//   grazing:     the segment passes within float rounding of a triangle's border (or of its own ends), and
//                each answer is one a correctly rounded float test could give.
// Everything else is a mismatch.
#pragma once

#include <hfembree/hfembree.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hfe::test {

struct Ray {
  Vec3 org, dir;
  float tnear = 0, tfar = 1.0f / 0.0f;
};

// An Embree device that records every error it reports.
class Device {
 public:
  Device();
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  RTCDevice get() const { return device_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  static void onError(void* self, RTCError code, const char* message);
  RTCDevice device_;
  std::vector<std::string> errors_;
};

// What to build: heightfields (kept alive by the caller) attached under the given geomIDs, optionally with
// an intersection and occlusion filter on every geometry that rejects odd primIDs, optionally reached
// through one instance.
struct SceneSetup {
  std::vector<const Heightfield*> heightfields;
  std::vector<unsigned> geomIDs;  // empty: 0, 1, 2, ...
  GeometryOptions options;
  bool rejectOddPrimIDs = false;
  // Pass the reject-odd filter in the intersect context (RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION) instead
  // of on the geometries.
  bool filterInContext = false;
  bool instanced = false;
  unsigned instanceID = 0;                // the instance's geomID in the top scene
  std::array<float, 12> objectToWorld{};  // 3x4 column-major, as RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR
};

// The DDA scene and the triangle scene of one setup, with identical geomIDs.
class ScenePair {
 public:
  ScenePair(RTCDevice device, SceneSetup setup);
  ~ScenePair();
  ScenePair(const ScenePair&) = delete;
  ScenePair& operator=(const ScenePair&) = delete;

  RTCScene dda() const { return ddaTop_; }
  RTCScene bvh() const { return bvhTop_; }
  const SceneSetup& setup() const { return setup_; }
  RTCGeometry ddaGeometry(size_t k) const { return ddaGeoms_[k]; }

 private:
  SceneSetup setup_;
  RTCScene ddaScene_ = nullptr, bvhScene_ = nullptr, ddaTop_ = nullptr, bvhTop_ = nullptr;
  std::vector<RTCGeometry> ddaGeoms_, bvhGeoms_;
};

enum class Path {
  Intersect1,
  Intersect4,
  Intersect8,
  Intersect16,
  Occluded1,
  Occluded4,
  Occluded8,
  Occluded16
};
const char* pathName(Path path);
bool isOcclusion(Path path);
inline constexpr Path kAllPaths[] = {Path::Intersect1, Path::Intersect4, Path::Intersect8, Path::Intersect16,
                                     Path::Occluded1,  Path::Occluded4,  Path::Occluded8,  Path::Occluded16};

// What one ray returned. Packet paths leave some lanes inactive (a fixed pattern of the ray index);
// those are filled with sentinels and must come back untouched.
struct TraceResult {
  bool active = true;
  bool untouched = true;  // inactive lanes only: every word of the lane kept its sentinel
  bool hit = false;       // a hit, or occluded
  float t = 0, u = 0, v = 0;
  std::array<float, 3> ng{};
  unsigned primID = RTC_INVALID_GEOMETRY_ID, geomID = RTC_INVALID_GEOMETRY_ID,
           instID = RTC_INVALID_GEOMETRY_ID;
};
std::vector<TraceResult> trace(RTCScene scene, const std::vector<Ray>& rays, Path path,
                               RTCFilterFunctionN contextFilter = nullptr);
// The filter of SceneSetup::rejectOddPrimIDs: rejects every hit with an odd primID.
void rejectOddFilter(const RTCFilterFunctionNArguments* args);

struct AgreementStats {
  uint64_t rays = 0;  // active rays compared
  uint64_t inactive = 0;
  uint64_t hits = 0;  // rays the triangle scene hit (or found occluded)
  uint64_t agree = 0;
  uint64_t sharedEdge = 0;
  uint64_t grazing = 0;
  // Mismatches by kind.
  uint64_t hitMiss = 0, primID = 0, geomOrInst = 0, t = 0, uv = 0, ng = 0, laneWritten = 0, unclassified = 0;
  // Over the rays that hit the same primitive: max |dt|/t, and the errors in units of the ray's float
  // rounding bound (PlaneHit::tRounding, baryRounding; for Ng see compareScenes). maxNgExactUlps: the
  // DDA's Ng against the exact cross product, in units of eps*|e1||e2|.
  double maxRelDt = 0, maxDtUlps = 0, maxUvErr = 0, maxUvUlps = 0, maxNgRelErr = 0, maxNgUlps = 0;
  double maxNgExactUlps = 0;
  std::vector<std::string> examples;  // the first few mismatches, with hex floats

  uint64_t mismatches() const {
    return hitMiss + primID + geomOrInst + t + uv + ng + laneWritten + unclassified;
  }
  void add(const AgreementStats& o);
};

// Tolerances, in units of the per-ray float rounding bounds above. The bounds are first-order estimates
// of Moeller-Trumbore's error in float; the factor covers the constant they leave out. Measured over all
// agreement cases: t within 3, u/v within 2.9, Ng within 1.8 of these units.
constexpr double kToleranceUlps = 16;

AgreementStats compareScenes(const ScenePair& scenes, const std::vector<Ray>& rays, Path path);
// The same comparison of results traced elsewhere; setup describes the surface the BVH results come from.
AgreementStats compareResults(const SceneSetup& setup, const std::vector<Ray>& rays, Path path,
                              const std::vector<TraceResult>& dda, const std::vector<TraceResult>& bvh);

// Prints one line and records the figures as test properties named "<name>.<figure>".
void report(const std::string& name, const AgreementStats& s);

// The contract: no mismatch at all, and shared-edge and grazing cases at most the given fractions of rays.
void expectAgreement(const std::string& name, const AgreementStats& s, double maxSharedEdgeFraction,
                     double maxGrazingFraction);

// ---- ray sets, deterministic in (heightfield, count, seed) ----
// Low oblique pinhole camera from outside the box, looking at its centre.
std::vector<Ray> cameraRays(const Heightfield& hf, int count, uint64_t seed);
// Perspective from high above, looking down.
std::vector<Ray> topDownRays(const Heightfield& hf, int count, uint64_t seed);
// 1-3 degrees above the horizon, from outside the box towards points inside it.
std::vector<Ray> grazingRays(const Heightfield& hf, int count, uint64_t seed);
// Origins in twice the box, directions uniform on the sphere, lengths from 0.1 to 10.
std::vector<Ray> randomRays(const Heightfield& hf, int count, uint64_t seed);
// One or two direction components exactly +0 or -0.
std::vector<Ray> axisParallelRays(const Heightfield& hf, int count, uint64_t seed);
// Straight down and straight up (dir = (+-0, +-0, +-1)).
std::vector<Ray> verticalRays(const Heightfield& hf, int count, uint64_t seed);
// Aimed exactly at sample positions (the float vertex minus the float origin).
std::vector<Ray> vertexRays(const Heightfield& hf, int count, uint64_t seed);
// Projections along the grid lines x = x_i or y = y_j (origin on the line, that component of dir +-0).
std::vector<Ray> gridLineRays(const Heightfield& hf, int count, uint64_t seed);
// Origins inside the box, above and below the surface, random directions.
std::vector<Ray> insideRays(const Heightfield& hf, int count, uint64_t seed);
// Origins strictly below the surface, directions mostly upwards.
std::vector<Ray> belowSurfaceRays(const Heightfield& hf, int count, uint64_t seed);
// Random and camera rays with tnear > 0 and a finite tfar, so that segments end before and after hits.
std::vector<Ray> segmentRays(const Heightfield& hf, int count, uint64_t seed);
// From the triangle scene's hits of the given rays towards a point light (one per hit); tnear > 0 keeps
// the ray off its own surface, tfar stops it short of the light.
std::vector<Ray> shadowRays(RTCScene bvhScene, const std::vector<Ray>& primary, const Vec3& light);

// The rays mapped by a 3x4 column-major affine matrix (origin as a point, direction as a vector).
std::vector<Ray> transformRays(const std::vector<Ray>& rays, const std::array<float, 12>& m);

}  // namespace hfe::test
