// The reference: the heightfield as a native Embree triangle mesh with pbrt's split of each cell.
#include <hfembree/hfembree.h>

namespace hfe {

RTCGeometry newTriangleGeometry(RTCDevice device, const Heightfield& hf) {
  const uint32_t nx = hf.nx(), ny = hf.ny();
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geom) throw Error("rtcNewGeometry(TRIANGLE) failed");
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), hf.sampleCount()));
  auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(uint32_t), hf.triangleCount()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geom);
    throw Error("cannot allocate the triangle mesh of a " + std::to_string(nx) + "x" + std::to_string(ny) +
                " heightfield");
  }
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      const Vec3 p = hf.vertex(i, j);
      float* v = vertices + 3 * (size_t(j) * nx + i);
      v[0] = p.x, v[1] = p.y, v[2] = p.z;
    }
  for (uint32_t j = 0; j + 1 < ny; ++j)
    for (uint32_t i = 0; i + 1 < nx; ++i) {
      const uint32_t v00 = j * nx + i, v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
      uint32_t* t = indices + 6 * (size_t(j) * (nx - 1) + i);
      t[0] = v00, t[1] = v10, t[2] = v11;  // k = 0
      t[3] = v00, t[4] = v11, t[5] = v01;  // k = 1
    }
  rtcCommitGeometry(geom);
  return geom;
}

}  // namespace hfe
