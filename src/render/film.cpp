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
  const io::ImageFile file = io::readImageFile(path);
  const std::vector<float> data = io::floatSamples(file);
  const size_t nc = file.header.channels;
  Image img{int(file.header.width), int(file.header.height),
            std::vector<Rgb>(size_t(file.header.width) * file.header.height)};
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const float* p = &data[i * nc];
    img.pixels[i] = nc >= 3 ? Rgb(p[0], p[1], p[2]) : Rgb(p[0]);
  }
  return img;
}

}  // namespace hfe::render
