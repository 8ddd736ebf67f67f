#include "render/textures.h"

#include <hfembree/image_file.h>

#include <cmath>

namespace hfe::render {

namespace {

struct UvMapping {
  float su, sv, du, dv;
  void map(float u, float v, float* s, float* t) const { *s = su * u + du, *t = sv * v + dv; }
};

class ConstantTexture final : public Texture {
 public:
  explicit ConstantTexture(Rgb value) : value_(value) {}
  Rgb evaluate(float, float) const override { return value_; }

 private:
  Rgb value_;
};

class CheckerboardTexture final : public Texture {
 public:
  CheckerboardTexture(UvMapping mapping, const TextureSet& set, TextureRef tex1, TextureRef tex2)
      : mapping_(mapping), set_(set), tex1_(tex1), tex2_(tex2) {}
  Rgb evaluate(float u, float v) const override {
    float s, t;
    mapping_.map(u, v, &s, &t);
    // pbrt-v2's test, C++ remainder included (odd negative sums land on tex2 too).
    const bool even = (int(std::floor(s)) + int(std::floor(t))) % 2 == 0;
    return set_.evaluate(even ? tex1_ : tex2_, u, v);
  }

 private:
  UvMapping mapping_;
  const TextureSet& set_;
  TextureRef tex1_, tex2_;
};

class ImageTexture final : public Texture {
 public:
  // image: Float RGB (io::floatRgbImage), kept as read: a 2048 x 1024 sky is 25 MB, whose copy into
  // memory of small pages cost more than reading it.
  ImageTexture(UvMapping mapping, TextureWrap wrap, io::ImageFile image)
      : mapping_(mapping),
        wrap_(wrap),
        width_(int(image.header.width)),
        height_(int(image.header.height)),
        image_(std::move(image)),
        texels_(image_.samples<float>()) {}
  ImageTexture(const ImageTexture&) = delete;  // texels_ points into image_
  ImageTexture& operator=(const ImageTexture&) = delete;

  Rgb evaluate(float u, float v) const override {
    float s, t;
    mapping_.map(u, v, &s, &t);
    // pbrt-v2 MIPMap::triangle at level 0: texel centres at half-integers.
    s = s * float(width_) - 0.5f;
    t = t * float(height_) - 0.5f;
    const float fs = std::floor(s), ft = std::floor(t);
    if (!std::isfinite(fs) || !std::isfinite(ft) || std::fabs(fs) > 1e9f || std::fabs(ft) > 1e9f) return Rgb(0);
    const int s0 = int(fs), t0 = int(ft);
    const float ds = s - fs, dt = t - ft;
    // Inside the image no texel needs its wrap mode, whose integer divisions were most of a lookup; the
    // same sum of the same four texels.
    if (s0 >= 0 && t0 >= 0 && s0 < width_ - 1 && t0 < height_ - 1) {
      const float* row0 = &texels_[3 * (size_t(t0) * size_t(width_) + size_t(s0))];
      const float* row1 = row0 + 3 * size_t(width_);
      return (1 - ds) * (1 - dt) * rgbAt(row0) + (1 - ds) * dt * rgbAt(row1) + ds * (1 - dt) * rgbAt(row0 + 3) +
             ds * dt * rgbAt(row1 + 3);
    }
    return (1 - ds) * (1 - dt) * texel(s0, t0) + (1 - ds) * dt * texel(s0, t0 + 1) + ds * (1 - dt) * texel(s0 + 1, t0) +
           ds * dt * texel(s0 + 1, t0 + 1);
  }

 private:
  Rgb texel(int s, int t) const {
    switch (wrap_) {
      case TextureWrap::Repeat:
        s = ((s % width_) + width_) % width_;
        t = ((t % height_) + height_) % height_;
        break;
      case TextureWrap::Clamp:
        s = std::clamp(s, 0, width_ - 1);
        t = std::clamp(t, 0, height_ - 1);
        break;
      case TextureWrap::Black:
        if (s < 0 || s >= width_ || t < 0 || t >= height_) return Rgb(0);
        break;
    }
    return rgbAt(&texels_[3 * (size_t(t) * size_t(width_) + size_t(s))]);
  }
  static Rgb rgbAt(const float* p) { return Rgb(p[0], p[1], p[2]); }

  UvMapping mapping_;
  TextureWrap wrap_;
  int width_, height_;
  io::ImageFile image_;
  const float* texels_;  // image_'s
};

[[noreturn]] void fail(const TextureDesc& d, const std::string& what) {
  throw Error(d.location.str() + ": Texture \"" + d.name + "\": " + what);
}

std::unique_ptr<Texture> loadImage(const TextureDesc& d, size_t* bytes) {
  io::ImageFile file;
  try {
    file = io::readImageFile(d.path, [](const std::string& path, const io::ImageHeader& h) {
      if (int64_t(h.width) * h.height > (int64_t(1) << 28))
        throw Error(path + ": " + std::to_string(h.width) + "x" + std::to_string(h.height) + " is too large a texture");
    });
  } catch (const Error& e) {
    fail(d, std::string("cannot read image: ") + e.what());
  }
  io::ImageFile rgb = io::floatRgbImage(std::move(file));
  float* texels = rgb.samples<float>();
  const size_t n = size_t(rgb.header.width) * rgb.header.height;
  for (size_t i = 0; i < n; ++i) {
    float* p = &texels[3 * i];
    Rgb c(p[0], p[1], p[2]);
    if (d.gamma) c = {std::pow(c.r, 2.2f), std::pow(c.g, 2.2f), std::pow(c.b, 2.2f)};
    c = c * d.scale;
    // A float texture holds the image's luminance, as pbrt-v2 converts it.
    if (d.isFloat) c = Rgb(c.luminance());
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  *bytes += n * sizeof(Rgb);
  return std::make_unique<ImageTexture>(UvMapping{d.su, d.sv, d.du, d.dv}, d.wrap, std::move(rgb));
}

}  // namespace

TextureSet::TextureSet(const std::vector<TextureDesc>& descs) {
  for (const TextureDesc& d : descs) {
    const UvMapping mapping{d.su, d.sv, d.du, d.dv};
    switch (d.kind) {
      case TextureKind::Constant: textures_.push_back(std::make_unique<ConstantTexture>(d.value)); break;
      case TextureKind::Checkerboard:
        textures_.push_back(std::make_unique<CheckerboardTexture>(mapping, *this, d.tex1, d.tex2));
        break;
      case TextureKind::Imagemap: textures_.push_back(loadImage(d, &imageBytes_)); break;
    }
  }
}

}  // namespace hfe::render
