#include "bench/grid_geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace hfe::bench {
namespace {

// Splits n vertices into spans of at most maxSide vertices that share their end vertices.
std::vector<std::pair<uint32_t, uint32_t>> spans(uint32_t n, uint32_t maxSide) {
  std::vector<std::pair<uint32_t, uint32_t>> out;  // (first vertex, vertex count)
  for (uint32_t start = 0; start + 1 < n; start += maxSide - 1) out.push_back({start, std::min(maxSide, n - start)});
  return out;
}

}  // namespace

GridGeometry::GridGeometry(RTCDevice device, const Heightfield& hf, uint32_t maxSide) : nx_(hf.nx()), ny_(hf.ny()) {
  if (maxSide < 2 || maxSide > kMaxGridSide)
    throw Error("grid side limit " + std::to_string(maxSide) + " outside [2, 32767]");
  geometry_ = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_GRID);
  if (!geometry_) throw Error("rtcNewGeometry(RTC_GEOMETRY_TYPE_GRID) failed");
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), hf.sampleCount()));
  if (!vertices) {
    rtcReleaseGeometry(geometry_);
    throw Error("cannot allocate the grid's vertex buffer (" + std::to_string(hf.sampleCount()) + " vertices)");
  }
  for (uint32_t row = 0; row < ny_; ++row)
    for (uint32_t i = 0; i < nx_; ++i) {
      const Vec3 p = hf.vertex(i, ny_ - 1 - row);
      float* out = vertices + 3 * (size_t(row) * nx_ + i);
      out[0] = p.x, out[1] = p.y, out[2] = p.z;
    }
  for (const auto& [row0, height] : spans(ny_, maxSide))
    for (const auto& [col0, width] : spans(nx_, maxSide)) tiles_.push_back({col0, row0, width, height});
  auto* grids = static_cast<RTCGrid*>(
      rtcSetNewGeometryBuffer(geometry_, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), tiles_.size()));
  if (!grids) {
    rtcReleaseGeometry(geometry_);
    throw Error("cannot allocate the grid buffer");
  }
  for (size_t g = 0; g < tiles_.size(); ++g) {
    const Tile& t = tiles_[g];
    grids[g] = {unsigned(size_t(t.row0) * nx_ + t.col0), nx_, uint16_t(t.width), uint16_t(t.height)};
  }
  rtcCommitGeometry(geometry_);
}

unsigned GridGeometry::pbrtPrimID(unsigned gridIndex, float u, float v) const {
  const Tile& t = tiles_.at(gridIndex);
  const auto cell = [](double f, uint32_t cells, uint32_t* index) {
    const double c = std::clamp(std::floor(f), 0.0, double(cells - 1));
    *index = uint32_t(c);
    return f - c;  // position inside the cell, [0, 1]
  };
  uint32_t cx, cy;
  const double fx = cell(double(u) * (t.width - 1), t.width - 1, &cx);
  const double fy = cell(double(v) * (t.height - 1), t.height - 1, &cy);
  // Grid quad rows rr and rr+1 (reversed) are field rows j+1 and j; pbrt's local y runs the other way.
  const uint32_t i = t.col0 + cx, rr = t.row0 + cy, j = ny_ - 2 - rr;
  const double fyPbrt = 1 - fy;
  const unsigned k = fx >= fyPbrt ? 0 : 1;  // k=0 is the triangle below pbrt's diagonal
  return 2 * (j * (nx_ - 1) + i) + k;
}

}  // namespace hfe::bench
