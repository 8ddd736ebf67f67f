// Tracing a ray set through an Embree scene on a given number of threads, timed.
#pragma once
#include "bench/rays.h"

#include <hfembree/embree.h>

#include <vector>

namespace hfe::bench {

// Traces every ray of the set (rtcIntersect1, or rtcOccluded1 for occlusion sets) on `threads` threads
// (a TBB task arena of that many, util::forEachRay), writes one Hit per ray to *hits (resized) and returns
// the wall-clock seconds from the first ray to the last. packet 4, 8 or 16: the rays in consecutive groups
// of that many, each group one rtcIntersect4/8/16 (rtcOccluded4/8/16) call.
double traceRays(RTCScene scene, const RaySet& set, int threads, std::vector<Hit>* hits, int packet = 1);

}  // namespace hfe::bench
