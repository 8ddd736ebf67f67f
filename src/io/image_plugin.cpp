// Loads the OpenImageIO plugin (hfembree_oiio) on the first image that is neither PNG nor EXR, and reads
// and writes through it. Why a plugin and not a lazily-bound link: the dynamic loader maps every library
// a program links, and their ~260 dependencies, before main, however late their first call is.
#include "io/image_plugin.h"
#include "io/image_codecs.h"

#include <hfembree/hfembree.h>

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/file_names.h"

namespace hfe::io::detail {

namespace {

// The plugin, or why it could not be loaded. Loaded once a process and never unloaded: OpenImageIO keeps
// threads and caches that outlive any one call.
struct LoadedPlugin {
  const ImagePluginApi* api = nullptr;
  std::string failure;
};

// $HFEMBREE_OIIO_PLUGIN alone when set (a test or a relocated install names it); else this build's own
// plugin, then the installed one.
std::vector<std::string> pluginCandidates() {
  if (const char* env = std::getenv("HFEMBREE_OIIO_PLUGIN"); env && *env) return {env};
  return {HFE_OIIO_PLUGIN_BUILD_PATH, HFE_OIIO_PLUGIN_INSTALL_PATH};
}

LoadedPlugin loadPlugin() {
  LoadedPlugin loaded;
  for (const std::string& path : pluginCandidates()) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      loaded.failure += "\n  " + (why ? std::string(why) : path + ": cannot be loaded");
      continue;
    }
    using Entry = const ImagePluginApi* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "hfe_image_plugin_api"));
    const ImagePluginApi* api = entry ? entry() : nullptr;
    if (api && api->version == kImagePluginVersion) {
      loaded.api = api;
      return loaded;
    }
    loaded.failure += "\n  " + path + ": not a plugin of this hfembree build (version " +
                      (api ? std::to_string(api->version) : std::string("none")) + ", expected " +
                      std::to_string(kImagePluginVersion) + ")";
    dlclose(handle);
  }
  return loaded;
}

// The format's usual name, for the message of a program that has no plugin: by signature where it is one
// OpenImageIO reads, else by extension.
std::string formatName(const std::string& path, bool reading) {
  if (reading) {
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
      unsigned char h[10] = {};
      const size_t n = std::fread(h, 1, sizeof h, f);
      std::fclose(f);
      if (n >= 4 && (std::memcmp(h, "II*\0", 4) == 0 || std::memcmp(h, "MM\0*", 4) == 0)) return "TIFF";
      if (n >= 3 && h[0] == 0xff && h[1] == 0xd8 && h[2] == 0xff) return "JPEG";
      if (n >= 10 && (std::memcmp(h, "#?RADIANCE", 10) == 0)) return "HDR (Radiance)";
      if (n >= 2 && h[0] == 'B' && h[1] == 'M') return "BMP";
    }
  }
  const std::string e = lowerExtension(path);
  if (e == ".tif" || e == ".tiff") return "TIFF";
  if (e == ".jpg" || e == ".jpeg") return "JPEG";
  if (e == ".hdr") return "HDR (Radiance)";
  if (e == ".tga") return "TGA";
  if (e.empty()) return "this format";
  std::string upper = e.substr(1);
  for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

const ImagePluginApi& plugin(const std::string& path, bool reading) {
  static const LoadedPlugin loaded = loadPlugin();  // thread-safe, once
  if (!loaded.api)
    throw Error(path + ": " + (reading ? "reading " : "writing ") + formatName(path, reading) +
                " images needs OpenImageIO, through hfembree's plugin, which could not be loaded:" + loaded.failure +
                "\n(PNG and EXR need no plugin; set HFEMBREE_OIIO_PLUGIN to the plugin's path if it was moved)");
  return *loaded.api;
}

}  // namespace

ImageFile readWithOpenImageIO(const std::string& path, const HeaderCheck& check) {
  const ImagePluginApi& api = plugin(path, true);
  ImageFile image;
  std::string error;
  void* handle = api.open(path.c_str(), &image.header, &error);
  if (!handle) throw Error(path + ": " + error);
  struct Closer {
    const ImagePluginApi& api;
    void* handle;
    ~Closer() { api.close(handle); }
  } closer{api, handle};
  const ImageHeader& h = image.header;
  if (uint64_t(h.width) * h.height * h.channels * pixelTypeSize(h.type) > kMaxImageBytes)
    throw Error(path + ": " + std::to_string(h.width) + "x" + std::to_string(h.height) + "x" +
                std::to_string(h.channels) + " is too large an image");
  if (check) check(path, h);
  if (!api.read(handle, &image, &error)) throw Error(path + ": " + error);
  return image;
}

void writeWithOpenImageIO(const std::string& path, const ImageFile& image) {
  const ImagePluginApi& api = plugin(path, false);
  std::string error;
  if (!api.write(path.c_str(), &image, &error)) throw Error(path + ": " + error);
}

}  // namespace hfe::io::detail
