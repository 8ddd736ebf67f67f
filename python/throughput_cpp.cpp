// The C++ side of tests/python/measure_throughput.py: traces the rays of a file through the library's DDA
// geometry the way a C++ application would (one scene, rtcIntersect1 or rtcOccluded1 in a tbb::parallel_for
// over the rays, util::forEachRay as the module's, results into arrays), and prints the rays per second of
// each timed repeat as JSON.
//
//   hfe_throughput_cpp TERRAIN RAYS intersect|occluded REPEATS [--voids interpolate]
//
// RAYS: little-endian float32 records of 8 values a ray: org xyz, dir xyz, tnear, tfar.
#include <hfembree/hfembree.h>
#include <hfembree/io.h>

#include "util/ray_batch.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: hfe_throughput_cpp TERRAIN RAYS intersect|occluded REPEATS [--voids interpolate]\n";
    return 2;
  }
  try {
    hfe::io::RasterOptions options;
    if (argc > 6 && std::string(argv[5]) == "--voids" && std::string(argv[6]) == "interpolate")
      options.voids = hfe::io::VoidPolicy::Interpolate;
    const hfe::Heightfield hf = hfe::io::makeHeightfield(hfe::io::loadHeightGrid(argv[1], options));
    std::ifstream in(argv[2], std::ios::binary | std::ios::ate);
    if (!in) throw hfe::Error(std::string(argv[2]) + ": cannot open");
    const size_t bytes = size_t(in.tellg());
    std::vector<float> rays(bytes / sizeof(float));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(rays.data()), std::streamsize(rays.size() * sizeof(float)));
    const size_t n = rays.size() / 8;
    const bool occluded = std::string(argv[3]) == "occluded";
    const int repeats = std::max(1, std::atoi(argv[4]));

    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene scene = rtcNewScene(device);
    RTCGeometry g = hfe::newHeightfieldGeometry(device, hf);
    rtcAttachGeometry(scene, g);
    rtcCommitScene(scene);

    std::vector<float> t(n), uv(2 * n), normal(3 * n);
    std::vector<unsigned> prim(n);
    std::vector<char> blockedBytes(n);
    auto pass = [&] {
      hfe::util::forEachRay(n, [&](hfe::rtc::Query& query, size_t k) {
        const float* p = &rays[8 * k];
        RTCRay ray = hfe::util::makeRay(p, p + 3, p[6], p[7]);
        if (occluded) {
          query.occluded(scene, ray);
          blockedBytes[k] = ray.tfar < 0;
          return;
        }
        RTCRayHit rh = hfe::util::makeRayHit(ray);
        query.intersect(scene, rh);
        const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        t[k] = hit ? rh.ray.tfar : 1.0f / 0.0f;
        prim[k] = rh.hit.primID;
        uv[2 * k] = rh.hit.u, uv[2 * k + 1] = rh.hit.v;
        normal[3 * k] = rh.hit.Ng_x, normal[3 * k + 1] = rh.hit.Ng_y, normal[3 * k + 2] = rh.hit.Ng_z;
      });
    };
    pass();  // untimed
    std::vector<double> rates;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      pass();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates.push_back(double(n) / s);
    }
    size_t hits = 0;
    for (size_t k = 0; k < n; ++k) hits += occluded ? blockedBytes[k] != 0 : t[k] < 1.0f / 0.0f;
    std::printf("{\"rays\": %zu, \"hits\": %zu, \"rates\": [", n, hits);
    for (size_t r = 0; r < rates.size(); ++r) std::printf("%s%.6g", r ? ", " : "", rates[r]);
    std::printf("]}\n");
    rtcReleaseScene(scene);
    hfe::releaseHeightfieldGeometry(g);
    rtcReleaseDevice(device);
  } catch (const std::exception& e) {
    std::cerr << "hfe_throughput_cpp: " << e.what() << "\n";
    return 1;
  }
}
