// The OpenImageIO plugin (the module hfembree_oiio): every image format but PNG and EXR, for hfembree_io,
// which loads this module on first use (image_plugin.cpp). The only code that links OpenImageIO.
#include "io/image_plugin.h"

#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

using hfe::io::ImageFile;
using hfe::io::ImageHeader;
using hfe::io::PixelType;

bool pixelTypeOf(OIIO::TypeDesc t, PixelType* type) {
  switch (t.basetype) {
    case OIIO::TypeDesc::UINT8: *type = PixelType::UInt8; return true;
    case OIIO::TypeDesc::INT8: *type = PixelType::Int8; return true;
    case OIIO::TypeDesc::UINT16: *type = PixelType::UInt16; return true;
    case OIIO::TypeDesc::INT16: *type = PixelType::Int16; return true;
    case OIIO::TypeDesc::UINT32: *type = PixelType::UInt32; return true;
    case OIIO::TypeDesc::INT32: *type = PixelType::Int32; return true;
    case OIIO::TypeDesc::HALF:
    case OIIO::TypeDesc::FLOAT:
    case OIIO::TypeDesc::DOUBLE: *type = PixelType::Float; return true;
    default: return false;
  }
}

OIIO::TypeDesc typeDescOf(PixelType type) {
  switch (type) {
    case PixelType::UInt8: return OIIO::TypeDesc::UINT8;
    case PixelType::Int8: return OIIO::TypeDesc::INT8;
    case PixelType::UInt16: return OIIO::TypeDesc::UINT16;
    case PixelType::Int16: return OIIO::TypeDesc::INT16;
    case PixelType::UInt32: return OIIO::TypeDesc::UINT32;
    case PixelType::Int32: return OIIO::TypeDesc::INT32;
    case PixelType::Float: return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

// Nothing may throw across the plugin's boundary: what OpenImageIO or an allocation throws becomes the error.
template <typename F>
auto guarded(std::string* error, F body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::exception& e) {
    *error = e.what();
  } catch (...) {
    *error = "unknown error";
  }
  return {};
}

void* openImageUnguarded(const char* path, ImageHeader* header, std::string* error) {
  // Alpha as stored, as the PNG and EXR readers give it: OpenImageIO would premultiply colour by it.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    *error = "cannot read as an image: " + OIIO::geterror();
    return nullptr;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.depth > 1 || spec.deep) {
    *error = "volume and deep images are not supported";
    return nullptr;
  }
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) {
    *error = "has no pixels (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", " +
             std::to_string(spec.nchannels) + " channels)";
    return nullptr;
  }
  // One type for all channels: the file's own where they share it, else float.
  OIIO::TypeDesc common = spec.channelformat(0);
  for (int c = 1; c < spec.nchannels; ++c)
    if (spec.channelformat(c) != common) common = OIIO::TypeDesc::FLOAT;
  if (!pixelTypeOf(common, &header->type)) {
    *error = "unsupported sample type " + std::string(common.c_str());
    return nullptr;
  }
  header->width = uint32_t(spec.width);
  header->height = uint32_t(spec.height);
  header->channels = uint32_t(spec.nchannels);
  return in.release();
}

bool readImageUnguarded(void* handle, ImageFile* image, std::string* error) {
  auto& in = *static_cast<OIIO::ImageInput*>(handle);
  const ImageHeader& h = image->header;
  const OIIO::TypeDesc type = typeDescOf(h.type);
  const size_t rowValues = size_t(h.width) * h.channels;
  image->pixels.resize(rowValues * h.height * type.size());
  const OIIO::ImageSpec& spec = in.spec();
  bool ok = true;
  if (spec.tile_width == 0 && spec.channelformats.empty() && int(h.channels) == spec.nchannels && spec.format == type) {
    // A scanline file of our type row by row, as it is: read_image goes through a buffer of 256 rows
    // (OpenImageIO 2.4's read chunk) whatever the image's height, and a 484-byte TIFF of 65296 x 2 pixels of
    // 35 uint32 channels asked for 2.3 GB (fuzz_image).
    for (int y = 0; ok && y < int(h.height); ++y)
      ok = in.read_native_scanlines(0, 0, spec.y + y, spec.y + y + 1, 0, 0, spec.nchannels,
                                    image->pixels.data() + y * rowValues * type.size());
  } else {
    ok = in.read_image(0, 0, 0, int(h.channels), type, image->pixels.data());
  }
  if (!ok) {
    *error = "cannot read image data: " + in.geterror();
    return false;
  }
  for (const OIIO::ParamValue& p : in.spec().extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING) image->text.emplace_back(p.name().string(), p.get_string());
  return true;
}

void closeImage(void* handle) {
  std::unique_ptr<OIIO::ImageInput> in(static_cast<OIIO::ImageInput*>(handle));
  in->close();
}

bool writeImageUnguarded(const char* path, const ImageFile* image, std::string* error) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    *error = "cannot write images of this type: " + OIIO::geterror();
    return false;
  }
  const ImageHeader& h = image->header;
  const OIIO::TypeDesc type = typeDescOf(h.type);
  OIIO::ImageSpec spec(int(h.width), int(h.height), int(h.channels), type);
  for (const auto& [key, value] : image->text) spec.attribute(key, value);
  if (!out->open(path, spec) || !out->write_image(type, image->pixels.data()) || !out->close()) {
    *error = "cannot write image: " + out->geterror();
    out.reset();
    std::remove(path);  // no partial file left behind
    return false;
  }
  return true;
}

void* openImage(const char* path, ImageHeader* header, std::string* error) {
  return guarded(error, [&]() -> void* { return openImageUnguarded(path, header, error); });
}

bool readImage(void* handle, ImageFile* image, std::string* error) {
  return guarded(error, [&] { return readImageUnguarded(handle, image, error); });
}

bool writeImage(const char* path, const ImageFile* image, std::string* error) {
  return guarded(error, [&] { return writeImageUnguarded(path, image, error); });
}

constexpr hfe::io::detail::ImagePluginApi kApi{hfe::io::detail::kImagePluginVersion, openImage, readImage, closeImage,
                                               writeImage};

}  // namespace

extern "C" __attribute__((visibility("default"))) const hfe::io::detail::ImagePluginApi* hfe_image_plugin_api() {
  return &kApi;
}
