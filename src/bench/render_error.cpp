#include "render_error.h"

#include <hfembree/hfembree.h>

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cstdlib>

namespace hfe::bench {
namespace {

namespace fs = std::filesystem;

std::vector<float> readRgb(const std::string& path, int* width, int* height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error("cannot read " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3) throw Error(path + ": needs RGB, has " + std::to_string(spec.nchannels) + " channel(s)");
  *width = spec.width, *height = spec.height;
  std::vector<float> rgb(size_t(spec.width) * spec.height * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, rgb.data()))
    throw Error("cannot read the pixels of " + path + ": " + in->geterror());
  return rgb;
}

fs::path findRenderer() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // hf_bench is build/src/bench/hf_bench; the tracer's executable lives elsewhere under build/src.
  for (const fs::path& candidate : {self.parent_path().parent_path() / "render" / "viewer_offline",
                                    self.parent_path().parent_path() / "viewer_offline",
                                    self.parent_path().parent_path().parent_path() / "viewer_offline"})
    if (fs::exists(candidate)) return candidate;
  return {};
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Renders scene to out with the tracer; returns the wall-clock seconds of the whole process.
double render(const fs::path& renderer, const std::string& scene, const std::string& accel, int spp,
              const fs::path& out, const fs::path& log) {
  const std::string cmd = quoted(renderer.string()) + " --accel " + accel + " --spp " + std::to_string(spp) +
                          " -o " + quoted(out.string()) + " " + quoted(scene) + " >" + quoted(log.string()) + " 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (status != 0) throw Error("renderer failed (see " + log.string() + "): " + cmd);
  return seconds;
}

}  // namespace

void imageError(const std::string& image, const std::string& reference, double* rmse, double* relMse) {
  int wa, ha, wb, hb;
  const std::vector<float> a = readRgb(image, &wa, &ha), b = readRgb(reference, &wb, &hb);
  if (wa != wb || ha != hb)
    throw Error(image + " is " + std::to_string(wa) + "x" + std::to_string(ha) + ", its reference " +
                std::to_string(wb) + "x" + std::to_string(hb));
  double se = 0, rel = 0;
  for (size_t n = 0; n < a.size(); ++n) {
    const double d = double(a[n]) - double(b[n]);
    se += d * d;
    rel += d * d / (double(b[n]) * b[n] + 0.01);
  }
  *rmse = std::sqrt(se / double(a.size()));
  *relMse = rel / double(a.size());
}

RenderErrorResult measureRenderError(const RenderErrorConfig& config) {
  RenderErrorResult result;
  result.accels = config.accels;
  const fs::path renderer = config.renderer.empty() ? findRenderer() : config.renderer;
  if (renderer.empty() || !fs::exists(renderer)) {
    result.note = "Not measured: the tracer's viewer_offline executable was not found next to hf_bench's build.";
    return result;
  }
  std::vector<std::pair<std::string, std::string>> scenes;  // (name, file)
  const fs::path cs = config.shared / "scenes" / "cs348b";
  for (const char* s : {"hftest", "landsea-0", "landsea-1", "landsea-2", "texture", "landsea-big"})
    if (fs::exists(cs / (std::string(s) + ".pbrt"))) scenes.push_back({s, (cs / (std::string(s) + ".pbrt")).string()});
  if (!config.extraScene.empty()) scenes.push_back({fs::path(config.extraScene).stem().string(), config.extraScene});
  fs::create_directories(config.workDir);
  for (const auto& [name, file] : scenes) {
    try {
      const fs::path ref = config.workDir / (name + "-ref.exr");
      config.log("  " + name + ": reference, bvh at " + std::to_string(config.referenceSpp) + " spp");
      render(renderer, file, "bvh", config.referenceSpp, ref, config.workDir / (name + "-ref.log"));
      for (const std::string& accel : config.accels)
        for (int spp : config.spp) {
          const fs::path out = config.workDir / (name + "-" + accel + "-" + std::to_string(spp) + ".exr");
          RenderPoint p{name, accel, spp, 0, 0, 0};
          p.seconds = render(renderer, file, accel, spp, out, config.workDir / (name + ".log"));
          imageError(out.string(), ref.string(), &p.rmse, &p.relMse);
          result.points.push_back(p);
          fs::remove(out);
        }
      result.scenes.push_back(name);
    } catch (const Error& e) {
      result.note += "- " + name + " not measured: " + e.what() + "\n";
      config.log(std::string("  ") + e.what());
    }
  }
  result.note = "Each point is one run of " + renderer.filename().string() + " (wall time of the process, "
                "parsing and building included) at 1, 2, 4, 8, 16, 32 and 64 spp; the reference is bvh at " +
                std::to_string(config.referenceSpp) + " spp.\n\n" + result.note;
  return result;
}

}  // namespace hfe::bench
