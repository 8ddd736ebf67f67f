// hf_profile: traces one of hf_bench's ray sets over one terrain with one method, once, on one thread,
// for an instruction count under valgrind's callgrind (scripts/count-instructions.sh runs it so): hf_bench's
// interleaved rounds and repeats would count everything many times over.
//
//   hf_profile N METHOD SET RAYS [PACKET]      e.g. hf_profile 1000 dda camera 20000 16
//   hf_profile FILE METHOD SET RAYS [PACKET]   a terrain file as hf_bench --terrain loads it (kauai-srtm:
//                                              N22W160.hgt). Valgrind cannot decode a TIFF's way in
//                                              (OpenImageIO's libhwy executes RDTSCP): PNG, EXR, .hgt and
//                                              .pbrt files only.
//
// PACKET 4, 8 or 16 traces the rays in consecutive groups of that many (rtcIntersect4/8/16), as hf_bench's
// --packet; 1, the default, one by one.
// It prints the rays traced; with --toggle-collect='*measuredTrace*' callgrind counts only the tracing of
// the measured set (the shadow set's reference camera rays excluded).
#include "bench/methods.h"
#include "bench/terrain_files.h"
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

// Out of line, so that callgrind can collect this call alone.
__attribute__((noinline)) void measuredTrace(const BuiltMethod& built, const RaySet& set, std::vector<Hit>* hits,
                                             int packet) {
  traceRays(built.scene(), set, 1, hits, packet);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr,
                 "usage: hf_profile N|FILE METHOD SET RAYS [PACKET] (an N x N fBm terrain or a terrain file, one "
                 "hf_bench method and set; PACKET rays a call, 1, 4, 8 or 16)\n");
    return 2;
  }
  try {
    const std::string first = argv[1];
    char* end = nullptr;
    const long number = std::strtol(argv[1], &end, 10);
    const bool file = *end != '\0';
    const long side = file ? 2 : number, rays = std::strtol(argv[4], nullptr, 10);
    const long packet = argc == 6 ? std::strtol(argv[5], nullptr, 10) : 1;
    if (side < 2 || side > 16385 || rays < 1 || rays > (1 << 24))
      throw hfe::Error("N must be in [2, 16385] and RAYS in [1, 2^24]");
    if (packet != 1 && packet != 4 && packet != 8 && packet != 16) throw hfe::Error("PACKET must be 1, 4, 8 or 16");
    TerrainSpec spec;
    spec.name = file ? first : "fbm" + std::to_string(side);
    spec.nx = spec.ny = uint32_t(side);
    if (file) spec.path = first;
    const Terrain terrain = file ? loadTerrainFile(spec) : loadFbmTerrain(spec);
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
