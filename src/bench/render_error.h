// Render error against render time: each scene rendered by the tracer (the viewer_offline executable,
// run as a subprocess) with each accel at 1..64 spp, compared with a high-spp bvh reference.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hfe::bench {

struct RenderErrorConfig {
  std::filesystem::path shared;     // for scenes/cs348b
  std::string extraScene;           // --scene: rendered too
  std::filesystem::path workDir;    // renders go here
  std::filesystem::path renderer;   // viewer_offline; empty: looked for next to hf_bench's build
  std::vector<std::string> accels{"dda", "bvh"};
  std::vector<int> spp{1, 2, 4, 8, 16, 32, 64};
  int referenceSpp = 1024;
  std::function<void(const std::string&)> log = [](const std::string&) {};
};

struct RenderPoint {
  std::string scene, accel;
  int spp = 0;
  double seconds = 0;  // wall time of the whole render process
  double rmse = 0, relMse = 0;
};

struct RenderErrorResult {
  std::vector<std::string> scenes, accels;
  std::vector<RenderPoint> points;
  std::string note;  // how it was measured, or why it was not
};

RenderErrorResult measureRenderError(const RenderErrorConfig& config);

// RMSE and relMSE (mean of (a-b)^2 / (b^2 + 0.01) over pixels and RGB) of image a against reference b,
// both read with OpenImageIO in linear RGB. Throws hfe::Error if either cannot be read or sizes differ.
void imageError(const std::string& image, const std::string& reference, double* rmse, double* relMse);

}  // namespace hfe::bench
