// The wide walk's callbacks, one setter per instruction set it is compiled for (core/wide_walk_<isa>.cpp,
// each walk core/wide_walk.inc built for its set), for row-major or tiled samples (core/sample_tiles.h).
#pragma once

#include <hfembree/embree.h>

namespace hfe::detail {

void setWideWalkCallbacksSse2(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats);
void setWideWalkCallbacksAvx2(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats);
void setWideWalkCallbacksAvx512(RTCGeometry geometry, bool quantized, bool tiled, bool collectStats);

}  // namespace hfe::detail
