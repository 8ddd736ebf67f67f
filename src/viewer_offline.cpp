// viewer_offline: renders a pbrt-v2 scene (the CS348B heightfield scenes unchanged) with each heightfield
// as an hfembree DDA geometry or, with --accel bvh, as the reference Embree triangle mesh.
//
//   viewer_offline SCENE.pbrt [-o OUT] [-I DIR]... [--accel dda|bvh] [--spp N] [--threads N]
//                  [--shading auto|flat|smooth] [--quiet] [--compare-accel]
#include "render/film.h"
#include "render/image_metrics.h"
#include "render/render_scene.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"

#include <fmt/format.h>
#include <hfembree/image_file.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <CLI/CLI.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>

namespace fs = std::filesystem;
using namespace hfe::render;

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::string formatBytes(double bytes) {
  if (bytes < 1024.0 * 1024.0) return fmt::format("{:.1f} KiB", bytes / 1024.0);
  if (bytes < 1024.0 * 1024.0 * 1024.0) return fmt::format("{:.2f} MiB", bytes / (1024.0 * 1024.0));
  return fmt::format("{:.2f} GiB", bytes / (1024.0 * 1024.0 * 1024.0));
}

// Where the image goes: -o as given, or into -o when it names a folder, else the Film filename in the
// current folder (as pbrt).
fs::path outputPath(const std::string& option, const std::string& filmName) {
  if (option.empty()) return filmName;
  const fs::path o(option);
  if (fs::is_directory(o) || option.back() == '/') return o / fs::path(filmName).filename();
  return o;
}

// A one-line bar on stderr, redrawn when the percentage changes.
class ProgressBar {
 public:
  void operator()(int done, int total) {
    const int percent = int(100LL * done / total);
    std::lock_guard<std::mutex> lock(mutex_);
    if (percent <= last_) return;  // tiles finish out of order across threads
    last_ = percent;
    const int width = 40, filled = width * percent / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), percent);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  int last_ = -1;
};

struct Timed {
  RenderResult result;
  double buildSeconds = 0, renderSeconds = 0;
  BuildStats stats;
};

Timed buildAndRender(const SceneDesc& scene, const BuildOptions& options, const RenderSettings& settings) {
  Timed t;
  const auto t0 = Clock::now();
  RenderScene rs(scene, options);
  const auto t1 = Clock::now();
  t.result = renderImage(rs, settings);
  const auto t2 = Clock::now();
  t.buildSeconds = seconds(t0, t1);
  t.renderSeconds = seconds(t1, t2);
  t.stats = rs.stats();
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Renders a pbrt-v2 scene with its heightfields traced by hfembree's 2D-DDA (or a BVH)."};
  std::string scenePath, output, accel = "dda", shading = "auto";
  std::vector<std::string> includeDirs;
  int spp = 0, threads = 0;
  bool quiet = false, compareAccel = false;
  app.add_option("scene", scenePath, "the pbrt scene file")->required();
  app.add_option("-o", output,
                 "output image, .exr (linear float) or .png (sRGB 8-bit), or a folder for it;"
                 " default: the scene's Film filename");
  app.add_option("-I", includeDirs,
                 "folder searched for Include and texture files after the scene's own"
                 " (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--accel", accel, "heightfield representation")->check(CLI::IsMember({"dda", "bvh"}));
  app.add_option("--spp", spp, "samples per pixel (default: the scene's sampler)")->check(CLI::Range(1, 4096));
  app.add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_option("--shading", shading, "heightfield normals: auto = flat for heightfield, smooth for heightfield2")
      ->check(CLI::IsMember({"auto", "flat", "smooth"}));
  app.add_flag("--quiet", quiet, "no progress bar");
  app.add_flag("--compare-accel", compareAccel, "also render with the other accelerator and count differing pixels");
  CLI11_PARSE(app, argc, argv);

  try {
    const int cores = tbb::info::default_concurrency();
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    size_t(threads > 0 ? threads : cores));
    // The textures are read before the render and the image written after it: OpenEXR may use its cores.
    hfe::io::setImageThreads(unsigned(threads > 0 ? threads : cores));
    const auto t0 = Clock::now();
    std::vector<fs::path> dirs(includeDirs.begin(), includeDirs.end());
    const SceneDesc scene = parseScene(scenePath, dirs);
    const double parseSeconds = seconds(t0, Clock::now());

    const fs::path out = outputPath(output, scene.film.filename);
    if (!isSupportedOutput(out.string()))
      throw hfe::Error(out.string() + ": unsupported output format (use .exr or .png)");
    if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
      throw hfe::Error(out.string() + ": no such folder " + out.parent_path().string());

    BuildOptions options;
    options.accel = accel == "bvh" ? Accel::Bvh : Accel::Dda;
    options.shading = shading == "flat"     ? ShadingMode::Flat
                      : shading == "smooth" ? ShadingMode::Smooth
                                            : ShadingMode::Auto;
    RenderSettings settings;
    settings.samplesPerPixel = spp;
    ProgressBar bar;
    if (!quiet && isatty(STDERR_FILENO)) settings.progress = [&bar](int d, int n) { bar(d, n); };
    const Timed main = buildAndRender(scene, options, settings);

    std::optional<size_t> differing;
    if (compareAccel) {
      BuildOptions other = options;
      other.accel = options.accel == Accel::Dda ? Accel::Bvh : Accel::Dda;
      const Timed alt = buildAndRender(scene, other, settings);
      differing = countDifferingPixels(main.result.image, alt.result.image);
    }
    const auto tWrite = Clock::now();
    writeImage(out.string(), main.result.image);
    const double writeSeconds = seconds(tWrite, Clock::now());

    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const BuildStats& s = main.stats;
    const double total = parseSeconds + main.buildSeconds + main.renderSeconds + writeSeconds;
    const int pixelSamples = spp > 0 ? spp : scene.sampler.samplesPerPixel();
    std::printf("scene    %s: %dx%d, %d spp, %zu shapes (%d heightfields, %llu samples), %zu lights\n",
                scenePath.c_str(), scene.film.xResolution, scene.film.yResolution, pixelSamples, scene.shapes.size(),
                s.heightfields, (unsigned long long)s.heightfieldSamples, scene.lights.size());
    std::printf("accel    %s, shading %s, %d threads\n", accel.c_str(), shading.c_str(), threads > 0 ? threads : cores);
    std::printf("time     %.3f s: parse %.3f s (heightfield files %.3f s), build %.3f s, render %.3f s, write %.3f s\n",
                total, parseSeconds, scene.heightfieldFileSeconds, main.buildSeconds, main.renderSeconds, writeSeconds);
    std::printf("rays     %llu, %.2f M rays/s\n", (unsigned long long)main.result.rays,
                main.result.rays / std::max(main.renderSeconds, 1e-9) * 1e-6);
    std::printf(
        "memory   peak %s (process, getrusage); heightfields %s (hfembree %s = %.2f B/sample, normals %s, "
        "Embree %s)\n",
        formatBytes(double(usage.ru_maxrss) * 1024).c_str(),
        formatBytes(double(s.hfeBytes + s.normalsBytes) + double(s.embreeHeightfieldBytes)).c_str(),
        formatBytes(double(s.hfeBytes)).c_str(),
        s.heightfieldSamples ? double(s.hfeBytes) / double(s.heightfieldSamples) : 0.0,
        formatBytes(double(s.normalsBytes)).c_str(), formatBytes(double(s.embreeHeightfieldBytes)).c_str());
    if (differing)
      std::printf("compare  dda vs bvh: %zu of %zu pixels differ\n", *differing, main.result.image.pixels.size());
    std::printf("wrote    %s\n", out.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viewer_offline: %s\n", e.what());
    return 1;
  }
}
