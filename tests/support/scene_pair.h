// The scenes the agreement tests compare: the same heightfields as DDA geometries and as native Embree
// triangle meshes (the oracle), optionally with filters and inside an instance.
#pragma once
#include "core/walk_config.h"

#include <hfembree/hfembree.h>

#include <array>
#include <vector>

namespace hfe::test {

// What to build: heightfields (kept alive by the caller) attached under the given geomIDs, optionally with
// an intersection and occlusion filter on every geometry that rejects odd primIDs, optionally reached
// through one instance.
struct SceneSetup {
  std::vector<const Heightfield*> heightfields;
  std::vector<unsigned> geomIDs;  // empty: 0, 1, 2, ...
  GeometryOptions options;
  detail::WalkConfig walk;  // the shipped walk unless a test turns a lever off
  bool rejectOddPrimIDs = false;
  // Pass the reject-odd filter in the query (rtc::Query, with rtc::kSceneFlagQueryFilter) instead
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

}  // namespace hfe::test
