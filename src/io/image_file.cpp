// Which library reads or writes an image file, and the conversions every caller shares.
#include <hfembree/image_file.h>

#include <hfembree/hfembree.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <type_traits>

#include "core/large_array.h"
#include "io/file_names.h"
#include "io/image_codecs.h"

namespace hfe::io {

namespace {

enum class Format { Png, Exr, Other };

// By signature: a PNG or EXR with another extension is still read by its own library.
Format formatOfFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error(path + ": cannot open file");
  unsigned char head[8] = {};
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kExr[4] = {0x76, 0x2f, 0x31, 0x01};
  if (n == 0) throw Error(path + ": is empty");
  if (n >= 8 && std::memcmp(head, kPng, 8) == 0) return Format::Png;
  if (n >= 4 && std::memcmp(head, kExr, 4) == 0) return Format::Exr;
  return Format::Other;
}

template <typename T>
void appendAsFloat(const ImageFile& image, std::vector<float>& out) {
  const T* s = image.samples<T>();
  const size_t n = image.sampleCount();
  if constexpr (std::is_floating_point_v<T>) {
    out.assign(s, s + n);
  } else {
    // OpenImageIO's conversion: the integer times the float nearest 1/max (signed types to [-1, 1], the
    // most negative value clamped), so that a texture reads the same texels whichever library loaded it.
    constexpr float kScale = 1.0f / float(std::numeric_limits<T>::max());
    out.resize(n);
    for (size_t k = 0; k < n; ++k) out[k] = std::max(float(s[k]) * kScale, std::is_signed_v<T> ? -1.0f : 0.0f);
  }
}

}  // namespace

namespace detail {

void resizePixels(ImageFile& image, size_t bytes) {
  image.pixels.reserve(bytes);
  hfe::detail::adviseHugePages(image.pixels.data(), bytes);  // before the first touch
  image.pixels.resize(bytes);
}

}  // namespace detail

const char* pixelTypeName(PixelType type) {
  switch (type) {
    case PixelType::UInt8: return "uint8";
    case PixelType::Int8: return "int8";
    case PixelType::UInt16: return "uint16";
    case PixelType::Int16: return "int16";
    case PixelType::UInt32: return "uint32";
    case PixelType::Int32: return "int32";
    case PixelType::Float: return "float";
  }
  return "unknown";
}

const std::string* ImageFile::textValue(const std::string& name) const {
  for (const auto& [key, value] : text)
    if (key == name) return &value;
  return nullptr;
}

namespace {
// No file decodes to more than kMaxExpansion times its own bytes: deflate (PNG, EXR's ZIP, TIFF's) expands at
// most about 1032 times, LZW about 2730, RLE and PackBits 128. An image whose header claims more is corrupt
// or hostile (a 506-byte EXR claimed 1.9 GB of pixels: fuzz_image), and is refused before its pixels are
// allocated; a file of any size may claim up to kAnyFileBytes.
constexpr uint64_t kMaxExpansion = 4096;
constexpr uint64_t kAnyFileBytes = uint64_t(64) << 20;

void checkPlausibleSize(const std::string& path, const ImageHeader& h, uint64_t fileBytes) {
  const uint64_t pixelBytes = uint64_t(h.width) * h.height * h.channels * pixelTypeSize(h.type);
  if (pixelBytes > std::max(kAnyFileBytes, fileBytes * kMaxExpansion))
    throw Error(path + ": corrupt image: its header claims " + std::to_string(h.width) + " x " +
                std::to_string(h.height) + " pixels of " + std::to_string(h.channels) + " channels (" +
                std::to_string(pixelBytes) + " bytes), more than its " + std::to_string(fileBytes) + " bytes can hold");
}
}  // namespace

ImageFile readImageFile(const std::string& path, const HeaderCheck& check) {
  std::error_code ec;
  const uint64_t fileBytes = std::filesystem::file_size(path, ec);
  const HeaderCheck checks = [&](const std::string& p, const ImageHeader& h) {
    if (!ec) checkPlausibleSize(p, h, fileBytes);
    if (check) check(p, h);
  };
  switch (formatOfFile(path)) {
    case Format::Png: return detail::readPng(path, checks);
    case Format::Exr: return detail::readExr(path, checks);
    case Format::Other: break;
  }
  return detail::readWithOpenImageIO(path, checks);
}

void writeImageFile(const std::string& path, const ImageFile& image) {
  const ImageHeader& h = image.header;
  if (h.width < 1 || h.height < 1 || h.channels < 1 ||
      image.pixels.size() != image.sampleCount() * pixelTypeSize(h.type))
    throw Error(path + ": cannot write a " + std::to_string(h.width) + "x" + std::to_string(h.height) + "x" +
                std::to_string(h.channels) + " image from " + std::to_string(image.pixels.size()) + " bytes of " +
                pixelTypeName(h.type));
  const std::string e = lowerExtension(path);
  if (e == ".png") return detail::writePng(path, image);
  if (e == ".exr") {
    if (h.type == PixelType::Float) return detail::writeExr(path, image);
    // EXR keeps floats: integers go as their [0, 1] values, as they read.
    ImageFile asFloat{{h.width, h.height, h.channels, PixelType::Float}, {}, image.text};
    const std::vector<float> values = floatSamples(image);
    asFloat.pixels.resize(values.size() * sizeof(float));
    std::memcpy(asFloat.pixels.data(), values.data(), asFloat.pixels.size());
    return detail::writeExr(path, asFloat);
  }
  detail::writeWithOpenImageIO(path, image);
}

void setImageThreads(unsigned threads) { detail::setExrThreads(threads); }

std::vector<float> floatSamples(const ImageFile& image) {
  std::vector<float> out;
  switch (image.header.type) {
    case PixelType::UInt8: appendAsFloat<uint8_t>(image, out); break;
    case PixelType::Int8: appendAsFloat<int8_t>(image, out); break;
    case PixelType::UInt16: appendAsFloat<uint16_t>(image, out); break;
    case PixelType::Int16: appendAsFloat<int16_t>(image, out); break;
    case PixelType::UInt32: appendAsFloat<uint32_t>(image, out); break;
    case PixelType::Int32: appendAsFloat<int32_t>(image, out); break;
    case PixelType::Float: appendAsFloat<float>(image, out); break;
  }
  return out;
}

ImageFile floatRgbImage(ImageFile image) {
  const ImageHeader h = image.header;
  if (h.type == PixelType::Float && h.channels == 3) return image;
  const std::vector<float> values = floatSamples(image);
  ImageFile rgb{{h.width, h.height, 3, PixelType::Float}, {}, std::move(image.text)};
  image.pixels = {};  // the source's memory back before the copy's is touched
  const size_t n = size_t(h.width) * h.height;
  detail::resizePixels(rgb, n * 3 * sizeof(float));
  float* out = rgb.samples<float>();
  for (size_t i = 0; i < n; ++i) {
    const float* p = &values[i * h.channels];
    for (int c = 0; c < 3; ++c) out[3 * i + c] = h.channels >= 3 ? p[c] : p[0];
  }
  return rgb;
}

}  // namespace hfe::io
