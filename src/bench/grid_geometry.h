// Embree's native RTC_GEOMETRY_TYPE_GRID over a heightfield's vertices, with the hits mapped back to
// the pbrt primIDs of the reference triangle mesh.
#pragma once
#include "bench/rays.h"

#include <hfembree/hfembree.h>

#include <hfembree/embree.h>

#include <vector>

namespace hfe::bench {

// Embree limits a grid to 32767 vertices a side; larger fields become several grids sharing edges.
constexpr uint32_t kMaxGridSide = 32767;

// Embree splits each grid quad along (x+1,y)-(x,y+1), pbrt along (i,j)-(i+1,j+1). The vertex rows are
// stored in reverse order (grid row y = field row ny-1-y), which turns Embree's diagonal into pbrt's,
// so both geometries have exactly the same triangles.
class GridGeometry {
 public:
  // A committed grid geometry; Embree owns its buffers. The caller releases it with rtcReleaseGeometry.
  GridGeometry(RTCDevice device, const Heightfield& hf) : GridGeometry(device, hf, kMaxGridSide) {}
  // maxSide < 32767 forces the split into several grids on small fields (for testing it).
  GridGeometry(RTCDevice device, const Heightfield& hf, uint32_t maxSide);

  RTCGeometry geometry() const { return geometry_; }
  size_t gridCount() const { return tiles_.size(); }
  // A grid hit (primID = grid index, u/v over the whole grid) as the pbrt primID of the same triangle.
  unsigned pbrtPrimID(unsigned gridIndex, float u, float v) const;

 private:
  struct Tile {
    uint32_t col0, row0, width, height;  // row0 counts reversed rows
  };
  RTCGeometry geometry_;
  uint32_t nx_, ny_;
  std::vector<Tile> tiles_;
};

}  // namespace hfe::bench
