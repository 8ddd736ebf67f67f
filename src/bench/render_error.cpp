#include "render_error.h"

#include <hfembree/hfembree.h>

#include "render/render_scene.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

RgbImage toRgb(const render::Image& image) {
  RgbImage out{image.width, image.height, {}};
  out.rgb.reserve(image.pixels.size() * 3);
  for (const render::Rgb& p : image.pixels) out.rgb.insert(out.rgb.end(), {p.r, p.g, p.b});
  return out;
}

// One build and render, timed apart (the parse is the same for every accel and is left out).
RenderPoint renderOnce(const render::SceneDesc& scene, const std::string& name, const std::string& accel, int spp,
                       RgbImage* image) {
  render::BuildOptions options;
  options.accel = accel == "bvh" ? render::Accel::Bvh : render::Accel::Dda;
  RenderPoint p;
  p.scene = name, p.accel = accel, p.spp = spp;
  const auto t0 = Clock::now();
  const render::RenderScene rs(scene, options);
  p.buildSeconds = since(t0);
  render::RenderSettings settings;
  settings.samplesPerPixel = spp;
  const auto t1 = Clock::now();
  const render::RenderResult result = render::renderImage(rs, settings);
  p.renderSeconds = since(t1);
  *image = toRgb(result.image);
  return p;
}

}  // namespace

fs::path ensureSeaStandIn(const fs::path& dir, const fs::path& generator) {
  fs::create_directories(dir);
  const fs::path sea = dir / "sea-l.pbrt";
  if (fs::exists(sea)) return dir;
  const std::string cmd = "'" + generator.string() + "' --preset sea-l -o '" + sea.string() + "' >'" +
                          (dir / "sea-l.log").string() + "' 2>&1";
  if (generator.empty() || std::system(cmd.c_str()) != 0)
    throw Error("the sea-l stand-in for landsea-big could not be made: " + cmd);
  return dir;
}

ImageError imageError(const RgbImage& a, const RgbImage& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size())
    throw Error("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                std::to_string(b.width) + "x" + std::to_string(b.height));
  if (a.rgb.empty()) throw Error("empty image");
  double se = 0, rel = 0;
  for (size_t n = 0; n < a.rgb.size(); ++n) {
    const double d = double(a.rgb[n]) - double(b.rgb[n]);
    se += d * d;
    rel += d * d / (double(b.rgb[n]) * b.rgb[n] + 0.01);
  }
  return {std::sqrt(se / double(a.rgb.size())), rel / double(a.rgb.size())};
}

RenderErrorResult measureRenderError(const RenderErrorConfig& config) {
  RenderErrorResult result;
  result.accels = {"dda", "bvh"};
  const int threads = config.threads > 0 ? config.threads : tbb::info::default_concurrency();
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
  fs::create_directories(config.workDir);

  try {
    ensureSeaStandIn(config.workDir, config.seaGenerator);
  } catch (const Error& e) {
    result.note += std::string("- ") + e.what() + "\n";
  }
  std::vector<std::pair<std::string, fs::path>> scenes;
  const fs::path cs = config.shared / "scenes" / "cs348b";
  for (const char* s : {"hftest", "landsea-0", "landsea-1", "landsea-2", "texture", "landsea-big"}) {
    const fs::path f = cs / (std::string(s) + ".pbrt");
    if (fs::exists(f)) scenes.push_back({s, f});
    else result.note += "- " + std::string(s) + ": absent (" + f.string() + ")\n";
  }
  if (!config.extraScene.empty()) scenes.push_back({fs::path(config.extraScene).stem().string(), config.extraScene});

  for (const auto& [name, file] : scenes) {
    try {
      const render::SceneDesc scene = render::parseScene(file, {config.workDir});
      config.log("  " + name + ": reference, bvh at " + std::to_string(config.referenceSpp) + " spp");
      RgbImage reference, image;
      renderOnce(scene, name, "bvh", config.referenceSpp, &reference);
      for (const std::string& accel : result.accels)
        for (int spp : config.spp) {
          RenderPoint p = renderOnce(scene, name, accel, spp, &image);
          const ImageError e = imageError(image, reference);
          p.rmse = e.rmse, p.relMse = e.relMse;
          result.points.push_back(p);
        }
      result.scenes.push_back(name);
    } catch (const Error& e) {
      result.note += "- " + name + " not measured: " + e.what() + "\n";
      config.log(std::string("  ") + e.what());
    }
  }
  result.note = "The tracer (hfembree_render) in process on " + std::to_string(threads) +
                " threads; each point is one build plus render (the parse, the same for both, is left out) at " +
                "that many samples per pixel; the reference is bvh at " + std::to_string(config.referenceSpp) +
                " spp, so part of the error at the highest spp is the reference's own noise (at " +
                std::to_string(config.spp.back()) + " spp about " +
                std::to_string(int(std::lround(100.0 * config.spp.back() / config.referenceSpp))) +
                "% of the MSE, if both are noise-limited). Build includes loading the scene's textures.\n\n" + result.note;
  return result;
}

}  // namespace hfe::bench
