// The readers and writers behind <hfembree/image_file.h>, one per library: PNG (libpng, png_file.cpp), EXR
// (OpenEXR, exr_file.cpp) and everything else (OpenImageIO, loaded on first use: image_plugin.cpp).
// Each reads the header, calls check (which may throw) and only then allocates and reads the pixels;
// each throws hfe::Error starting with the path, and a failed write removes what it wrote.
#pragma once

#include <hfembree/image_file.h>

#include <string>

namespace hfe::io::detail {

// image.pixels resized to bytes, on huge pages where large: a 2048 x 1024 float RGB sky is 25 MB, whose
// 6,000 small-page faults cost more than its decoding on a VM.
void resizePixels(ImageFile& image, size_t bytes);

// PNG: 1 to 4 channels (grey, grey + alpha, RGB, RGBA) of 8 or 16 bits; palette and sub-8-bit images are
// expanded to 8 bits, a tRNS chunk to an alpha channel, as OpenImageIO reads them. tEXt, zTXt and iTXt
// chunks become the text entries.
ImageFile readPng(const std::string& path, const HeaderCheck& check);
void writePng(const std::string& path, const ImageFile& image);

// EXR (scanline or tiled, the first part of a multi-part file): every channel, half and float as Float,
// all-uint images as UInt32; the data window's size, row 0 at its top. String attributes become the
// text entries.
ImageFile readExr(const std::string& path, const HeaderCheck& check);
void writeExr(const std::string& path, const ImageFile& image);
void setExrThreads(unsigned threads);

// Any format OpenImageIO has, through the plugin; "path: <what> needs OpenImageIO ..." naming the format
// where the plugin cannot be loaded.
ImageFile readWithOpenImageIO(const std::string& path, const HeaderCheck& check);
void writeWithOpenImageIO(const std::string& path, const ImageFile& image);

}  // namespace hfe::io::detail
