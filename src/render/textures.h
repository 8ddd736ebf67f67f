// Textures evaluated at a surface's (u, v): constant, 2D checkerboard and imagemap (read by
// <hfembree/image_file.h>, bilinear lookups with pbrt-v2's texel centres and wrap modes; t = 0 is the image's top row,
// as pbrt-v2 stores it).
#pragma once

#include "render/scene.h"

#include <memory>
#include <vector>

namespace hfe::render {

class Texture {
 public:
  virtual ~Texture() = default;
  virtual Rgb evaluate(float u, float v) const = 0;
};

// All of a scene's textures, built (images loaded) once.
class TextureSet {
 public:
  // Throws hfe::Error "file:line: Texture "name": ..." when an image cannot be read.
  explicit TextureSet(const std::vector<TextureDesc>& descs);
  TextureSet(const TextureSet&) = delete;  // checkerboards refer back to the set
  TextureSet& operator=(const TextureSet&) = delete;
  Rgb evaluate(const TextureRef& ref, float u, float v) const {
    return ref.texture < 0 ? ref.value : textures_[size_t(ref.texture)]->evaluate(u, v);
  }
  size_t imageBytes() const { return imageBytes_; }

 private:
  std::vector<std::unique_ptr<Texture>> textures_;
  size_t imageBytes_ = 0;
};

}  // namespace hfe::render
