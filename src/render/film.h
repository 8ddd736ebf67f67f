// The image: pbrt's box filter of width 0.5 (each pixel the mean of its own samples) and the output file,
// chosen by extension: .exr linear float RGB (OpenEXR), .png sRGB 8-bit (libpng).
#pragma once

#include "render/spectrum.h"

#include <string>
#include <vector>

namespace hfe::render {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "Image pixels are written as packed float RGB");

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // row-major, row 0 at the top
  Rgb& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
  const Rgb& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
};

// True for the extensions writeImage supports (.exr, .png; any case).
bool isSupportedOutput(const std::string& path);
// Throws hfe::Error if the file cannot be written.
void writeImage(const std::string& path, const Image& image);
// Reads an image's first three channels as float, values as stored (for tests and comparisons).
Image readImage(const std::string& path);

}  // namespace hfe::render
