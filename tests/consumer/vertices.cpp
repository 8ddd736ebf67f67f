// The vertices an application gets from the public API, compiled with the application's own flags (ctest
// consumer.clang_fma builds this with clang++ -O3 -march=native -ffp-contract=fast), against the ones the
// library's geometries use, which it computes with -ffp-contract=off:
//   1. bit for bit against the vertex buffer of newTriangleGeometry (rtcGetGeometryBufferData), every
//      vertex of grids placed away from the origin, where an FMA-contracted x0 + float(i)*dx rounds
//      differently from the two-step one;
//   2. against the DDA: a ray straight down through each vertex's (x, y) must hit the heightfield geometry
//      on that very vertex, i.e. on a triangle that has it as a corner, with the barycentrics of that
//      corner. One ulp of x moves the barycentrics by ulp(x)/dx, which these placements make at least
//      2^-16, far above the rounding of u and v (an ulp or two of 1).
// Prints the first mismatches and their count; exit code 0 only if there are none.
#include <hfembree/hfembree.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

struct Case {
  uint32_t nx, ny;
  hfe::Placement placement;
};

uint32_t bitsOf(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

std::vector<float> heightsFor(uint32_t nx, uint32_t ny) {
  std::vector<float> h(size_t(nx) * ny);
  uint32_t s = 12345;
  for (float& z : h) {
    s = s * 1664525u + 1013904223u;
    z = float(s >> 8) * (1.0f / 16777216.0f) * 3.0f - 1.0f;
  }
  return h;
}

long checkCase(RTCDevice device, const Case& c) {
  const std::vector<float> heights = heightsFor(c.nx, c.ny);
  const hfe::Heightfield hf(c.nx, c.ny, heights.data(), c.placement);
  long bad = 0;
  auto report = [&](const char* what, uint32_t i, uint32_t j, const char* detail) {
    if (++bad <= 5)
      std::printf("  x0=%g dx=%g y0=%g dy=%g: %s at vertex (%u, %u): %s\n", c.placement.x0, c.placement.dx,
                  c.placement.y0, c.placement.dy, what, i, j, detail);
  };

  // 1. The triangle mesh's vertex buffer: FLOAT3, vertex j*nx + i (the index buffer says which is which).
  RTCGeometry mesh = hfe::newTriangleGeometry(device, hf);
  const auto* vb = static_cast<const float*>(rtcGetGeometryBufferData(mesh, RTC_BUFFER_TYPE_VERTEX, 0));
  const auto* ib = static_cast<const uint32_t*>(rtcGetGeometryBufferData(mesh, RTC_BUFFER_TYPE_INDEX, 0));
  long contracted = 0;  // vertices where an FMA would have rounded differently: the case must have some
  for (uint32_t j = 0; j < c.ny; ++j)
    for (uint32_t i = 0; i < c.nx; ++i) {
      // The first index of cell (i, j)'s triangle 0 is vertex (i, j); the last row and column are corners
      // of the cell before them.
      const uint32_t ci = i < c.nx - 1 ? i : i - 1, cj = j < c.ny - 1 ? j : j - 1;
      const uint32_t* tri = ib + 3 * 2 * (size_t(cj) * (c.nx - 1) + ci);  // k = 0: v00, v10, v11
      const uint32_t index = i == ci ? (j == cj ? tri[0] : tri[5] /* k=1: v01 */) : (j == cj ? tri[1] : tri[2]);
      const float* b = vb + 3 * size_t(index);
      const hfe::Vec3 v = hf.vertex(i, j);
      if (bitsOf(v.x) != bitsOf(b[0]) || bitsOf(v.y) != bitsOf(b[1]) || bitsOf(v.z) != bitsOf(b[2])) {
        char d[160];
        std::snprintf(d, sizeof d, "vertex() (%.9g, %.9g, %.9g), mesh (%.9g, %.9g, %.9g)", v.x, v.y, v.z, b[0], b[1],
                      b[2]);
        report("vertex() differs from newTriangleGeometry's buffer", i, j, d);
      }
      const float fx = std::fma(float(i), c.placement.dx, c.placement.x0);
      const float fy = std::fma(float(j), c.placement.dy, c.placement.y0);
      contracted += (bitsOf(fx) != bitsOf(b[0])) + (bitsOf(fy) != bitsOf(b[1]));
    }
  rtcReleaseGeometry(mesh);
  if (contracted == 0) report("test case too easy", 0, 0, "no coordinate where an FMA rounds differently");

  // 2. The DDA: straight down through each vertex.
  RTCGeometry dda = hfe::newHeightfieldGeometry(device, hf);
  RTCScene scene = rtcNewScene(device);
  rtcAttachGeometry(scene, dda);
  rtcCommitScene(scene);
  const float tol = 1.0f / (1 << 21);  // 4 ulps of 1
  const float top = hf.maxHeight() + 1.0f;
  for (uint32_t j = 0; j < c.ny; ++j)
    for (uint32_t i = 0; i < c.nx; ++i) {
      const hfe::Vec3 v = hf.vertex(i, j);
      RTCRayHit rh{};
      rh.ray = {v.x, v.y, top, 0.0f, 0.0f, 0.0f, -1.0f, 0.0f, INFINITY, ~0u, 0, 0};
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
#if HFE_EMBREE_VERSION >= 4
      rtcIntersect1(scene, &rh);  // Embree 4: no context, the arguments are optional
#else
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      rtcIntersect1(scene, &context, &rh);
#endif
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        report("the DDA misses a ray down through", i, j, "no hit");
        continue;
      }
      const hfe::CellTriangle ct = hfe::cellOfPrimitive(hf, rh.hit.primID);
      // Corners (i, j offsets) and their (u, v): k=0 (00, 10, 11), k=1 (00, 11, 01).
      const uint32_t corner[2][3][2] = {{{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}};
      const float uv[3][2] = {{0, 0}, {1, 0}, {0, 1}};
      int which = -1;
      for (int q = 0; q < 3; ++q)
        if (ct.i + corner[ct.k][q][0] == i && ct.j + corner[ct.k][q][1] == j) which = q;
      char d[160];
      std::snprintf(d, sizeof d, "hit cell (%u, %u) k=%u u=%.9g v=%.9g", ct.i, ct.j, ct.k, rh.hit.u, rh.hit.v);
      if (which < 0)
        report("the DDA hits a triangle without the vertex", i, j, d);
      else if (!(std::fabs(rh.hit.u - uv[which][0]) <= tol && std::fabs(rh.hit.v - uv[which][1]) <= tol))
        report("the DDA hits off the vertex", i, j, d);
    }
  rtcReleaseScene(scene);
  hfe::releaseHeightfieldGeometry(dda);
  std::printf("  x0=%g dx=%g y0=%g dy=%g, %ux%u: %ld mismatches (%ld coordinates an FMA would move)\n", c.placement.x0,
              c.placement.dx, c.placement.y0, c.placement.dy, c.nx, c.ny, bad, contracted);
  return bad;
}

}  // namespace

int main() {
  // Spacings that are not powers of two, origins far enough from 0 (in spacings) that an ulp of x is a
  // visible fraction of a cell, both signs.
  const Case cases[] = {
      {97, 65, {1000.3f, -517.7f, 0.37f, 0.29f}},
      {64, 96, {-123.456f, 45.678f, 0.713f, 0.377f}},
      {129, 33, {7.1f, 3.9f, 0.0123f, 0.0077f}},
  };
  RTCDevice device = rtcNewDevice(nullptr);
  long bad = 0;
  for (const Case& c : cases) bad += checkCase(device, c);
  rtcReleaseDevice(device);
  std::printf("%s: %ld mismatches between hfe::Heightfield::vertex() and the library's geometries\n",
              bad ? "FAIL" : "ok", bad);
  return bad ? 1 : 0;
}
