// How far one method's hits are from the reference's (the native BVH over the same triangles).
#pragma once
#include "bench/rays.h"

#include <hfembree/hfembree.h>

#include <cstdint>
#include <vector>

namespace hfe::bench {

struct Accuracy {
  uint64_t rays = 0;
  uint64_t hitMissDisagreements = 0;  // one hits (or is occluded), the other does not
  uint64_t bothHit = 0;
  uint64_t primIDExplained = 0;    // different triangles, but the hit lies on an edge or vertex they share
  uint64_t primIDUnexplained = 0;  // different triangles for any other reason
  double relDtMax = 0;             // |t - t_ref| / t_ref over the rays both hit
  double relDtP999 = 0;            // its 99.9th percentile
};

// Compares hits (primIDs already pbrt's) with the reference's, ray by ray. A primID disagreement is
// explained when the two triangles share a vertex and the reference's hit point lies within a
// thousandth of a cell of the other triangle's footprint, i.e. the ray hit their common boundary.
Accuracy compareHits(const Heightfield& hf, const RaySet& set, const std::vector<Hit>& hits,
                     const std::vector<Hit>& reference);

}  // namespace hfe::bench
