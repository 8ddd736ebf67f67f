#include "render/film.h"

#include <hfembree/hfembree.h>

#include <OpenImageIO/imageio.h>

#include "util/file_names.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace hfe::render {

namespace {

uint8_t toSrgb8(float v) {
  if (!(v > 0)) return 0;  // NaN too
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return uint8_t(std::clamp(s, 0.0f, 1.0f) * 255.0f + 0.5f);
}

}  // namespace

bool isSupportedOutput(const std::string& path) {
  const std::string e = util::lowerExtension(path);
  return e == ".exr" || e == ".png";
}

void writeImage(const std::string& path, const Image& image) {
  const bool png = util::lowerExtension(path) == ".png";
  if (!isSupportedOutput(path)) throw Error(path + ": unsupported output format (use .exr or .png)");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write: " + OIIO::geterror());
  OIIO::ImageSpec spec(image.width, image.height, 3, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (!out->open(path, spec)) throw Error(path + ": cannot write: " + out->geterror());
  bool ok;
  if (png) {
    std::vector<uint8_t> data(image.pixels.size() * 3);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
      data[3 * i] = toSrgb8(image.pixels[i].r);
      data[3 * i + 1] = toSrgb8(image.pixels[i].g);
      data[3 * i + 2] = toSrgb8(image.pixels[i].b);
    }
    ok = out->write_image(OIIO::TypeDesc::UINT8, data.data());
  } else {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
  }
  if (!ok || !out->close()) throw Error(path + ": cannot write: " + out->geterror());
}

Image readImage(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int nc = spec.nchannels;
  std::vector<float> data(size_t(spec.width) * size_t(spec.height) * size_t(nc));
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, data.data()))
    throw Error(path + ": cannot read image: " + in->geterror());
  Image img{spec.width, spec.height, std::vector<Rgb>(size_t(spec.width) * size_t(spec.height))};
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const float* p = &data[i * size_t(nc)];
    img.pixels[i] = nc >= 3 ? Rgb(p[0], p[1], p[2]) : Rgb(p[0]);
  }
  return img;
}

}  // namespace hfe::render
