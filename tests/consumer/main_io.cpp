// The installed io component: writes a small raw float32 raster, loads it with hfe::io::loadRawFloat32
// and checks the samples and their orientation (raster row 0 is the north edge, j = ny-1), writes the grid
// as a 16-bit PNG (libpng) and a float TIFF (OpenImageIO, through the installed plugin, which run.cmake
// names in HFEMBREE_OIIO_PLUGIN) and reads both back, then traces the loaded terrain. Exit code 0 only if
// all agree.
#include <hfembree/io.h>

#include <exception>

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) try {
  const std::string path = std::string(argc > 1 ? argv[1] : ".") + "/consumer_io.f32";
  const uint32_t nx = 4, ny = 3;
  float raster[nx * ny];
  for (uint32_t r = 0; r < ny; ++r)
    for (uint32_t c = 0; c < nx; ++c) raster[r * nx + c] = float(10 * r + c);
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(raster, sizeof raster, 1, f);  // little-endian on every machine Debian's Embree runs on
    std::fclose(f);
  } else {
    std::printf("cannot write %s\n", path.c_str());
    return 1;
  }
  const hfe::io::HeightGrid grid = hfe::io::loadRawFloat32(path, nx, ny);
  int bad = 0;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i)
      if (grid.height(i, j) != raster[(ny - 1 - j) * nx + i]) ++bad;
  // The heights are integers 0..23: the PNG's 16-bit quantization keeps them to within its step / 2.
  const std::string png = path + ".png", tiff = path + ".tif";
  hfe::io::writePng16(png, grid);
  hfe::io::writeFloatTiff(tiff, grid);
  const hfe::io::HeightGrid fromPng = hfe::io::loadImageHeightfield(png);
  const hfe::io::HeightGrid fromTiff = hfe::io::loadImageHeightfield(tiff);
  const float step = 23.0f / 65535.0f;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      if (std::fabs(fromPng.height(i, j) - grid.height(i, j)) > step) ++bad;
      if (fromTiff.height(i, j) != grid.height(i, j)) ++bad;
    }
  std::remove(png.c_str());
  std::remove(tiff.c_str());
  const hfe::Heightfield hf = hfe::io::makeHeightfield(grid);
  RTCDevice device = rtcNewDevice(nullptr);
  RTCGeometry g = hfe::newHeightfieldGeometry(device, hf);
  RTCScene scene = rtcNewScene(device);
  rtcAttachGeometry(scene, g);
  rtcCommitScene(scene);
  RTCRayHit rh{};
  // Straight down onto sample (1, 1) = raster row 1, column 1: height 11.
  const hfe::Vec3 v = hf.vertex(1, 1);
  rh.ray = {v.x, v.y, 100.0f, 0.0f, 0.0f, 0.0f, -1.0f, 0.0f, INFINITY, ~0u, 0, 0};
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
#if HFE_EMBREE_VERSION >= 4
  rtcIntersect1(scene, &rh);  // Embree 4: no context, the arguments are optional
#else
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(scene, &context, &rh);
#endif
  const float z = 100.0f - rh.ray.tfar;
  rtcReleaseScene(scene);
  hfe::releaseHeightfieldGeometry(g);
  rtcReleaseDevice(device);
  std::remove(path.c_str());
  std::printf("io: %d wrong samples, hit z=%.7g (expected 11)\n", bad, z);
  return bad == 0 && std::fabs(z - 11.0f) <= 1e-4f ? 0 : 1;
} catch (const std::exception& e) {
  std::printf("io: %s\n", e.what());
  return 1;
}
