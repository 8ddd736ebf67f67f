#include "bench/render_error.h"

#include <hfembree/hfembree.h>
#include <hfembree/io.h>

#include "render/image_metrics.h"
#include "render/render_scene.h"
#include "render/scene_parser.h"
#include "render/tile_renderer.h"
#include "terrain/fbm.h"
#include "terrain/presets.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One build and render, timed apart (the parse is the same for every accel and is left out).
RenderPoint renderOnce(const render::SceneDesc& scene, const std::string& name, const std::string& accel, int spp,
                       render::Image* image) {
  render::BuildOptions options;
  options.accel = accel == "bvh" ? render::Accel::Bvh : render::Accel::Dda;
  RenderPoint p;
  p.scene = name, p.accel = accel, p.spp = spp;
  const auto t0 = Clock::now();
  const render::RenderScene rs(scene, options);  // dda16: scene has 16-bit heights (sixteenBitScene)
  p.buildSeconds = since(t0);
  render::RenderSettings settings;
  settings.samplesPerPixel = spp;
  const auto t1 = Clock::now();
  const render::RenderResult result = render::renderImage(rs, settings);
  p.renderSeconds = since(t1);
  *image = result.image;
  return p;
}

// The scene with 16-bit heights: each float heightfield quantized on purpose (a 16-bit one is kept).
render::SceneDesc sixteenBitScene(const render::SceneDesc& scene, double* maxError, double* relief) {
  render::SceneDesc out = scene;
  *maxError = 0, *relief = 0;
  for (render::ShapeDesc& s : out.shapes) {
    if (s.kind != render::ShapeKind::Heightfield || !s.heightfield) continue;
    *relief = std::max(*relief, double(s.heightfield->maxHeight()) - double(s.heightfield->minHeight()));
    if (s.heightfield->isQuantized()) continue;
    float error = 0;
    s.heightfield = std::make_shared<const Heightfield>(quantizeHeightsLossy(*s.heightfield, &error));
    *maxError = std::max(*maxError, double(error));
  }
  return out;
}

}  // namespace

fs::path ensureSeaStandIn(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path sea = dir / "sea-l.pbrt";
  if (fs::exists(sea)) return dir;
  const terrain::Preset* preset = terrain::findPreset("sea-l");
  io::HeightGrid grid;
  grid.nx = preset->params.nx;
  grid.ny = preset->params.ny;
  grid.heights = terrain::fbm(preset->params);
  grid.placement = io::unitSquarePlacement(grid.nx, grid.ny);
  try {
    io::writePbrtHeightfield(sea.string(), grid, "hfe_terrain preset sea-l (hf_terrain --preset sea-l)");
  } catch (const Error& e) {
    throw Error(std::string("the sea-l stand-in for landsea-big could not be made: ") + e.what());
  }
  return dir;
}

RenderErrorResult measureRenderError(const RenderErrorConfig& config) {
  RenderErrorResult result;
  result.accels = {"dda", "dda16", "bvh"};
  const int threads = config.threads > 0 ? config.threads : tbb::info::default_concurrency();
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
  fs::create_directories(config.workDir);

  try {
    ensureSeaStandIn(config.workDir);
  } catch (const Error& e) {
    result.note += std::string("- ") + e.what() + "\n";
  }
  std::vector<std::pair<std::string, fs::path>> scenes;
  const fs::path cs = config.shared / "scenes" / "cs348b";
  for (const char* s : {"hftest", "landsea-0", "landsea-1", "landsea-2", "texture", "landsea-big"}) {
    const fs::path f = cs / (std::string(s) + ".pbrt");
    if (fs::exists(f))
      scenes.push_back({s, f});
    else
      result.note += "- " + std::string(s) + ": absent (" + f.string() + ")\n";
  }
  if (!config.extraScene.empty()) scenes.push_back({fs::path(config.extraScene).stem().string(), config.extraScene});

  for (const auto& [name, file] : scenes) {
    try {
      const render::SceneDesc scene = render::parseScene(file, {config.workDir});
      config.log("  " + name + ": reference, bvh at " + std::to_string(config.referenceSpp) + " spp");
      double maxHeightError = 0, relief = 0;
      const render::SceneDesc scene16 = sixteenBitScene(scene, &maxHeightError, &relief);
      render::Image reference, image, floatImage;
      renderOnce(scene, name, "bvh", config.referenceSpp, &reference);
      std::vector<RenderPoint> points;
      // By spp, dda first: dda16's image is compared with dda's at the same spp as it is made.
      for (int spp : config.spp)
        for (const std::string& accel : result.accels) {
          RenderPoint p = renderOnce(accel == "dda16" ? scene16 : scene, name, accel, spp, &image);
          const render::ImageError e = render::imageError(image, reference);
          p.rmse = e.rmse, p.relMse = e.relMse;
          points.push_back(p);
          if (accel == "dda") floatImage = image;
          if (accel != "dda16") continue;
          const render::ImageError f = render::imageError(image, floatImage);
          result.sixteenBit.push_back({name, spp, maxHeightError, relief, f.rmse, f.relMse,
                                       render::countDifferingPixels(image, floatImage),
                                       size_t(image.width) * size_t(image.height)});
        }
      // The table and the plots read the points by accel.
      for (const std::string& accel : result.accels)
        for (const RenderPoint& p : points)
          if (p.accel == accel) result.points.push_back(p);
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
                "% of the MSE, if both are noise-limited). Build includes loading the scene's textures.\n\n" +
                result.note;
  return result;
}

}  // namespace hfe::bench
