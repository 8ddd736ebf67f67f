// The boundary between hfembree_io and its OpenImageIO plugin (the module hfembree_oiio, oiio_plugin.cpp),
// which image_plugin.cpp loads with dlopen on the first image that is neither PNG nor EXR. Both sides are
// built from this header in one build; the version tells a plugin of another build apart. Nothing throws
// across it: errors come back as text.
#pragma once

#include <hfembree/image_file.h>

#include <string>

namespace hfe::io::detail {

constexpr int kImagePluginVersion = 1;

struct ImagePluginApi {
  int version;  // kImagePluginVersion of the plugin's build
  // Opens path and reads its header: a handle for read and close, or nullptr with *error set.
  void* (*open)(const char* path, ImageHeader* header, std::string* error);
  // The pixels (header.type for every channel) and the string attributes, into *image.
  bool (*read)(void* handle, ImageFile* image, std::string* error);
  void (*close)(void* handle);
  // The format by the path's extension; false with *error set (and no file left) where it fails.
  bool (*write)(const char* path, const ImageFile* image, std::string* error);
};

}  // namespace hfe::io::detail

// The plugin's one exported symbol.
extern "C" const hfe::io::detail::ImagePluginApi* hfe_image_plugin_api();
