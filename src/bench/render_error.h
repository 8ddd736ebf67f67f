// Render error against render time: each scene rendered by the tracer (hfembree_render, in process)
// with each accel at 1..64 spp, compared with a high-spp bvh render of the same scene; and the image
// error of 16-bit heights against float ones.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hfe::bench {

struct RenderErrorConfig {
  std::filesystem::path shared;   // for scenes/cs348b
  std::string extraScene;         // --scene: rendered too
  std::filesystem::path workDir;  // generated includes (landsea-big's sea-l.pbrt) go here
  std::vector<int> spp{1, 2, 4, 8, 16, 32, 64};
  int referenceSpp = 256;
  int threads = 0;  // 0: all cores
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

struct RenderPoint {
  std::string scene, accel;
  int spp = 0;
  double buildSeconds = 0, renderSeconds = 0;
  double rmse = 0, relMse = 0;
  double seconds() const { return buildSeconds + renderSeconds; }
};

// A scene rendered with 16-bit heights (dda16: every heightfield through quantizeHeightsLossy, or kept
// where it is 16-bit already) against the same scene with float heights (dda), at the same spp: the
// renderer's samples depend only on the pixel, so the difference is the quantization's alone.
struct SixteenBitImageError {
  std::string scene;
  int spp = 0;
  double maxHeightError = 0;  // largest over the scene's heightfields, in their object space
  double relief = 0;          // the largest of their height ranges, in the same units
  double rmse = 0, relMse = 0;
  size_t differingPixels = 0, pixels = 0;
};

struct RenderErrorResult {
  std::vector<std::string> scenes, accels;  // accels: dda, dda16 (16-bit heights), bvh
  std::vector<RenderPoint> points;
  std::vector<SixteenBitImageError> sixteenBit;
  std::string note;  // how it was measured, and any scene that could not be
};

RenderErrorResult measureRenderError(const RenderErrorConfig& config);

// Makes dir/sea-l.pbrt, the stand-in for landsea-big's missing 1000^2 sea (hfe_terrain's preset sea-l,
// as hf_terrain --preset sea-l writes it) unless it exists; returns dir for the scene parser's includes.
// Throws hfe::Error on failure.
std::filesystem::path ensureSeaStandIn(const std::filesystem::path& dir);

}  // namespace hfe::bench
