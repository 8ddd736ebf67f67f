// Image files as pixels, for the tracer's film and textures, the image heightfields and the Python module.
// PNG goes through libpng and EXR through OpenEXR, the libraries made for them, which start in
// milliseconds; every other format goes through OpenImageIO, which is loaded (with its ~260 shared
// libraries) only when such a file is first read or written, through a plugin of hfembree's
// (the module hfembree_oiio). Part of the io component (hfembree::io).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hfe::io {

// One type for every channel of an image. Half and double channels are read as Float (half exactly).
enum class PixelType : uint8_t { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float };

constexpr size_t pixelTypeSize(PixelType type) {
  switch (type) {
    case PixelType::UInt8:
    case PixelType::Int8: return 1;
    case PixelType::UInt16:
    case PixelType::Int16: return 2;
    default: return 4;
  }
}
const char* pixelTypeName(PixelType type);

struct ImageHeader {
  uint32_t width = 0, height = 0, channels = 0;
  PixelType type = PixelType::UInt8;
};

// Pixels interleaved by channel, row-major, row 0 at the top, in the machine's byte order. Channels are
// in OpenImageIO's order (an EXR's R, G, B, A first, then its other channels by name) so that a channel
// index means the same whichever library read the file.
struct ImageFile {
  ImageHeader header;
  std::vector<std::byte> pixels;
  // Text metadata: PNG text chunks, EXR string attributes, OpenImageIO's string attributes. Written back
  // as the same kind.
  std::vector<std::pair<std::string, std::string>> text;

  size_t sampleCount() const { return size_t(header.width) * header.height * header.channels; }
  template <typename T>
  const T* samples() const {
    return reinterpret_cast<const T*>(pixels.data());
  }
  template <typename T>
  T* samples() {
    return reinterpret_cast<T*>(pixels.data());
  }
  // The value of text entry name, or nullptr.
  const std::string* textValue(const std::string& name) const;
};

// Called with the header before any pixel is read: a caller's limits (it throws to refuse the image).
using HeaderCheck = std::function<void(const std::string& path, const ImageHeader& header)>;

// Reads the whole image, the format from the file's first bytes (PNG and EXR signatures; anything else is
// OpenImageIO's). Throws hfe::Error naming the file: missing, unreadable, truncated, a size past
// kMaxImageBytes or past what the file's bytes can decode to (4096 times its size, whatever the format;
// any file may hold 64 MiB of pixels), a format with no reader (naming it, where OpenImageIO's plugin
// cannot be loaded). Sizes are checked from the header, before any pixel is allocated.
ImageFile readImageFile(const std::string& path, const HeaderCheck& check = {});

// Writes the image, the format from the extension:
//   .png: UInt8 or UInt16 samples, 1 to 4 channels; Float samples are clamped to [0, 1] and rounded to 8
//         bits, as OpenImageIO does;
//   .exr: float channels Y, YA, RGB or RGBA; integer samples are written as their floatSamples();
//   anything else through OpenImageIO.
// Text entries are written as the format's text metadata. A failed write leaves no file.
void writeImageFile(const std::string& path, const ImageFile& image);

// Threads that may decode and encode EXR files beside the caller: OpenEXR's process-wide pool, which
// compresses blocks of rows in parallel (a 600 x 600 float film: 55 ms on one core, 30 ms on two). 0, the
// default, does it all on the calling thread. An application that renders with every core sets it to
// them: the image is read before and written after the render.
void setImageThreads(unsigned threads);

// No reader allocates more than this for one image's pixels (16 GiB).
constexpr uint64_t kMaxImageBytes = uint64_t(1) << 34;

// Sample k of the image as float the way OpenImageIO converts it: integers scaled to [0, 1] (signed to
// [-1, 1]), floats as they are. Textures and comparisons read images through this.
std::vector<float> floatSamples(const ImageFile& image);

// The image as Float RGB: 3 channels of floatSamples' values (a grey image's channel, or grey and alpha's
// first, replicated; channels past the third dropped). A Float RGB image keeps its own buffer; others get
// a new one. The text is kept.
ImageFile floatRgbImage(ImageFile image);

}  // namespace hfe::io
