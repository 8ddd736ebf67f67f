#include "render/film.h"

#include <hfembree/hfembree.h>

#include <hfembree/image_file.h>

#include "io/file_names.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hfe::render {

namespace {

uint8_t toSrgb8(float v) {
  if (!(v > 0)) return 0;  // NaN too
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return uint8_t(std::clamp(s, 0.0f, 1.0f) * 255.0f + 0.5f);
}

}  // namespace

bool isSupportedOutput(const std::string& path) {
  const std::string e = io::lowerExtension(path);
  return e == ".exr" || e == ".png";
}

void writeImage(const std::string& path, const Image& image) {
  if (!isSupportedOutput(path)) throw Error(path + ": unsupported output format (use .exr or .png)");
  const bool png = io::lowerExtension(path) == ".png";
  io::ImageFile file;
  file.header = {uint32_t(image.width), uint32_t(image.height), 3, png ? io::PixelType::UInt8 : io::PixelType::Float};
  if (png) {
    file.pixels.resize(image.pixels.size() * 3);
    uint8_t* data = file.samples<uint8_t>();
    for (size_t i = 0; i < image.pixels.size(); ++i) {
      data[3 * i] = toSrgb8(image.pixels[i].r);
      data[3 * i + 1] = toSrgb8(image.pixels[i].g);
      data[3 * i + 2] = toSrgb8(image.pixels[i].b);
    }
  } else {
    file.pixels.resize(image.pixels.size() * sizeof(Rgb));
    std::memcpy(file.pixels.data(), image.pixels.data(), file.pixels.size());
  }
  io::writeImageFile(path, file);
}

Image readImage(const std::string& path) {
  const io::ImageFile file = io::floatRgbImage(io::readImageFile(path));
  const float* p = file.samples<float>();
  Image img{int(file.header.width), int(file.header.height), {}};
  img.pixels.resize(size_t(img.width) * size_t(img.height));
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = Rgb(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return img;
}

}  // namespace hfe::render
