// hf_profile: traces one of hf_bench's ray sets over one terrain with one method, once, on one thread,
// for an instruction count under valgrind's callgrind (scripts/count-instructions.sh runs it so). hf_bench
// itself cannot run under valgrind 3.19: Debian's OpenImageIO pulls in libhwy, whose static initializer
// executes RDTSCP, which valgrind does not decode. This program links neither OpenImageIO nor the loaders.
//
//   hf_profile N METHOD SET RAYS [PACKET]    e.g. hf_profile 1000 dda camera 20000 16
//   hf_profile TILE.hgt METHOD SET RAYS [PACKET]   an SRTM tile as hf_bench loads it (kauai-srtm: N22W160.hgt)
//
// PACKET 4, 8 or 16 traces the rays in consecutive groups of that many (rtcIntersect4/8/16), as hf_bench's
// --packet; 1, the default, one by one.
// It prints the rays traced; with --toggle-collect='*measuredTrace*' callgrind counts only the tracing of
// the measured set (the shadow set's reference camera rays excluded).
#include "bench/methods.h"
#include "bench/terrains.h"
#include "bench/trace.h"
#include "util/memory_monitor.h"

#include <hfembree/hfembree.h>
#include <hfembree/io.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

using namespace hfe::bench;

RaySet raySet(const std::string& name, const hfe::Heightfield& hf, RTCDevice device, hfe::util::MemoryMonitor& monitor,
              size_t rays) {
  if (name == "camera") return cameraRays(hf, rays, 1);
  if (name == "topdown") return topdownRays(hf, rays, 2);
  if (name == "grazing") return grazingRays(hf, rays, 3);
  if (name == "random") return randomRays(hf, rays, 4);
  if (name == "shadow") {  // from the camera rays' hits on the reference, as hf_bench makes them
    const RaySet camera = cameraRays(hf, rays, 1);
    const BuiltMethod reference(device, monitor, hf, Method::bvh());
    std::vector<Hit> hits;
    traceRays(reference.scene(), camera, 1, &hits);
    return shadowRays(hf, camera, hits);
  }
  throw hfe::Error("unknown ray set '" + name + "' (camera, topdown, grazing, random, shadow)");
}

// An SRTM tile as hf_bench's loadTerrainFile loads it: voids interpolated, x, y and z scaled alike so that
// the longer side spans [0, 1], float heights. With the SRTM loader alone, and io::scaleHeights and
// io::makeHeightfield done here: their object also holds the image loader, whose OpenImageIO valgrind
// cannot start.
Terrain loadSrtmTerrain(const std::string& path) {
  hfe::io::RasterOptions o;
  o.voids = hfe::io::VoidPolicy::Interpolate;
  hfe::io::HeightGrid g = hfe::io::loadSrtmHgt(path, o);
  const double ex = double(g.nx - 1) * g.placement.dx, ey = double(g.ny - 1) * g.placement.dy;
  const double s = 1.0 / std::max(ex, ey);
  g.placement = {0, 0, float(g.placement.dx * s), float(g.placement.dy * s)};
  const float f = float(s);
  if (g.is16Bit()) {
    const hfe::Quantization q{g.quantization.offset * f, g.quantization.scale * f};
    g.heights.resize(g.samples16.size());  // a grid of 16-bit samples alone gives float heights from them
    for (size_t k = 0; k < g.heights.size(); ++k) g.heights[k] = q.offset + q.scale * float(g.samples16[k]);
  } else {
    for (float& h : g.heights) h *= f;
  }
  Terrain t;
  t.name = path;
  t.hf = std::make_unique<hfe::Heightfield>(g.nx, g.ny, g.heights.data(), g.placement);
  return t;
}

// Out of line, so that callgrind can collect this call alone.
__attribute__((noinline)) void measuredTrace(const BuiltMethod& built, const RaySet& set, std::vector<Hit>* hits,
                                             int packet) {
  traceRays(built.scene(), set, 1, hits, packet);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr,
                 "usage: hf_profile N|TILE.hgt METHOD SET RAYS [PACKET] (an N x N fBm terrain or an SRTM tile, one "
                 "hf_bench method and set; PACKET rays a call, 1, 4, 8 or 16)\n");
    return 2;
  }
  try {
    const std::string first = argv[1];
    const bool tile = first.size() > 4 && first.compare(first.size() - 4, 4, ".hgt") == 0;
    const long side = tile ? 2 : std::strtol(argv[1], nullptr, 10), rays = std::strtol(argv[4], nullptr, 10);
    const long packet = argc == 6 ? std::strtol(argv[5], nullptr, 10) : 1;
    if (side < 2 || side > 16385 || rays < 1 || rays > (1 << 24))
      throw hfe::Error("N must be in [2, 16385] and RAYS in [1, 2^24]");
    if (packet != 1 && packet != 4 && packet != 8 && packet != 16) throw hfe::Error("PACKET must be 1, 4, 8 or 16");
    TerrainSpec spec;
    spec.name = tile ? first : "fbm" + std::to_string(side);
    spec.nx = spec.ny = uint32_t(side);
    const Terrain terrain = tile ? loadSrtmTerrain(first) : loadFbmTerrain(spec);
    const Method method = parseMethod(argv[2]);
    if (method.spec().sixteenBit) throw hfe::Error("hf_profile traces float heights: dda16 is not offered");
    RTCDevice device = rtcNewDevice(nullptr);
    {
      hfe::util::MemoryMonitor monitor(device);
      const RaySet set = raySet(argv[3], *terrain.hf, device, monitor, size_t(rays));
      const BuiltMethod built(device, monitor, *terrain.hf, method);
      std::vector<Hit> hits;
      measuredTrace(built, set, &hits, int(packet));
      std::printf("%s %s %s: %zu rays\n", spec.name.c_str(), argv[2], argv[3], set.rays.size());
    }
    rtcReleaseDevice(device);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hf_profile: %s\n", e.what());
    return 1;
  }
  return 0;
}
