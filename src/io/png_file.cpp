// PNG files through libpng's full API (the simplified png_image API applies gamma to 16-bit samples and
// drops text chunks). libpng reports errors by longjmp, so every libpng call is made from a guarded
// function below that holds no C++ object with a destructor: a longjmp past one would skip it.
#include <hfembree/hfembree.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <strings.h>

#include "io/image_codecs.h"

namespace hfe::io::detail {
namespace {

// What libpng's error callback saw; owned by the caller of the guarded functions, outside their frames.
struct PngErrorState {
  char message[256] = "";
};

[[noreturn]] void recordPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

// Warnings (an sRGB profile libpng dislikes, a bad ancillary chunk's CRC) change nothing we return.
void ignorePngWarning(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

bool littleEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// OpenImageIO's names for the PNG keywords it renames (the rest keep theirs), both ways.
struct KeywordName {
  const char* png;
  const char* attribute;
};
constexpr KeywordName kKeywordNames[] = {
    {"Description", "ImageDescription"}, {"Author", "Artist"}, {"Title", "DocumentName"}};

std::string attributeOfKeyword(const char* keyword) {
  for (const KeywordName& k : kKeywordNames)
    if (strcasecmp(keyword, k.png) == 0) return k.attribute;
  return keyword;
}

const char* keywordOfAttribute(const std::string& name) {
  for (const KeywordName& k : kKeywordNames)
    if (strcasecmp(name.c_str(), k.attribute) == 0) return k.png;
  return name.c_str();
}

// --- Reading ---

struct PngReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngReadStructs() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
};

struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, channels = 0;
};

// The header, with the transforms OpenImageIO asks for: palette to RGB, grey below 8 bits to 8 bits, tRNS
// to an alpha channel, and 16-bit samples in the machine's byte order.
// Every chunk's length against the bytes left in the file, before libpng reads any: libpng 1.6.39 allocates
// what a chunk's length field claims before reading it, and its own check of that length is a benign error,
// a warning when reading (a 480-byte file's tEXt claimed 1.9 GB: fuzz_image). The file is left at the
// first chunk, where libpng starts after the signature.
void checkPngChunkLengths(const std::string& path, std::FILE* file) {
  const long start = std::ftell(file);
  std::fseek(file, 0, SEEK_END);
  const int64_t fileBytes = std::ftell(file);
  int64_t pos = start;
  while (pos + 8 <= fileBytes) {
    std::fseek(file, long(pos), SEEK_SET);
    unsigned char h[8];
    if (std::fread(h, 1, 8, file) != 8) break;
    const int64_t length = int64_t(png_get_uint_32(h));
    if (length > fileBytes - pos - 12)
      throw Error(path + ": corrupt PNG: chunk " + std::string(reinterpret_cast<const char*>(h + 4), 4) + " claims " +
                  std::to_string(length) + " bytes, the file has " +
                  std::to_string(std::max<int64_t>(0, fileBytes - pos - 12)) + " left");
    if (std::memcmp(h + 4, "IEND", 4) == 0) break;
    pos += 12 + length;
  }
  std::fseek(file, start, SEEK_SET);
}

bool readPngLayout(png_structp png, png_infop info, std::FILE* file, PngLayout* layout) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  // PNG's own limit (2^31 - 1 a side) instead of libpng's default 1,000,000: the caller's check and
  // kMaxImageBytes decide what is too big, before any pixel is allocated.
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  png_read_info(png, info);
  png_set_expand(png);
  if (png_get_bit_depth(png, info) == 16 && littleEndian()) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  layout->width = png_get_image_width(png, info);
  layout->height = png_get_image_height(png, info);
  layout->bitDepth = png_get_bit_depth(png, info);
  layout->channels = png_get_channels(png, info);
  return true;
}

// The pixels, then the chunks after them (text may follow the image data).
bool readPngRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

// --- Writing ---

struct PngWriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriteStructs() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

// zlib level 4 with libpng's adaptive filters, against OpenImageIO's writer (level 6): a 600x600 RGB film
// in 0.4 of its time for 11 % more bytes, a 1025^2 16-bit DEM in 0.84 of its time and 3 % fewer bytes.
// Level 3 (zlib's fast mode) writes bigger films in more time; 6 takes twice as long.
constexpr int kPngCompressionLevel = 4;

bool writePngFile(png_structp png, png_infop info, std::FILE* file, const ImageHeader& header, int bitDepth,
                  png_textp text, int textCount, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
  png_init_io(png, file);
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  png_set_compression_level(png, kPngCompressionLevel);
  png_set_IHDR(png, info, header.width, header.height, bitDepth, kColorTypes[header.channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (textCount > 0) png_set_text(png, info, text, textCount);
  png_write_info(png, info);
  if (bitDepth == 16 && littleEndian()) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// OpenImageIO's float to 8 bits: scaled by 255, rounded half away from zero, clamped (NaN to 0).
uint8_t floatTo8Bits(float value) {
  if (std::isnan(value)) return 0;
  const float scaled = value * 255.0f;
  return uint8_t(std::clamp(scaled + (scaled < 0 ? -0.5f : 0.5f), 0.0f, 255.0f));
}

[[noreturn]] void failWrite(const std::string& path, const std::string& why) {
  std::remove(path.c_str());
  throw Error(path + ": cannot write PNG: " + why);
}

}  // namespace

ImageFile readPng(const std::string& path, const HeaderCheck& check) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw Error(path + ": cannot open file: " + std::strerror(errno));
  png_byte signature[8];
  if (std::fread(signature, 1, sizeof signature, file.get()) != sizeof signature ||
      png_sig_cmp(signature, 0, sizeof signature) != 0)
    throw Error(path + ": not a PNG file (no PNG signature)");
  checkPngChunkLengths(path, file.get());

  PngErrorState error;
  PngReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, recordPngError, ignorePngWarning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) throw Error(path + ": cannot read PNG: out of memory");
  PngLayout layout;
  if (!readPngLayout(s.png, s.info, file.get(), &layout))
    throw Error(path + ": corrupt or truncated PNG: " + error.message);

  ImageFile image;
  image.header = {layout.width, layout.height, uint32_t(layout.channels),
                  layout.bitDepth == 16 ? PixelType::UInt16 : PixelType::UInt8};
  const uint64_t rowBytes = uint64_t(layout.width) * layout.channels * (layout.bitDepth / 8);
  if (rowBytes * layout.height > kMaxImageBytes)
    throw Error(path + ": " + std::to_string(layout.width) + " x " + std::to_string(layout.height) + " pixels of " +
                std::to_string(layout.channels * layout.bitDepth / 8) +
                " bytes is more than the 16 GiB an image may take");
  if (check) check(path, image.header);

  resizePixels(image, rowBytes * layout.height);
  std::vector<png_bytep> rows(layout.height);
  for (png_uint_32 y = 0; y < layout.height; ++y)
    rows[y] = reinterpret_cast<png_bytep>(image.pixels.data()) + y * rowBytes;
  if (!readPngRows(s.png, s.info, rows.data())) throw Error(path + ": corrupt or truncated PNG: " + error.message);

  png_textp text = nullptr;
  const int textCount = png_get_text(s.png, s.info, &text, nullptr);
  for (int i = 0; i < textCount; ++i)
    image.text.emplace_back(
        attributeOfKeyword(text[i].key),
        std::string(text[i].text,
                    text[i].compression >= PNG_ITXT_COMPRESSION_NONE ? text[i].itxt_length : text[i].text_length));
  return image;
}

void writePng(const std::string& path, const ImageFile& image) {
  const ImageHeader& h = image.header;
  if (h.width == 0 || h.height == 0 || h.width > PNG_UINT_31_MAX || h.height > PNG_UINT_31_MAX)
    throw Error(path + ": cannot write a " + std::to_string(h.width) + " x " + std::to_string(h.height) + " PNG");
  if (h.channels < 1 || h.channels > 4)
    throw Error(path + ": PNG has 1 to 4 channels, not " + std::to_string(h.channels));
  if (h.type != PixelType::UInt8 && h.type != PixelType::UInt16 && h.type != PixelType::Float)
    throw Error(path + ": PNG samples are uint8 or uint16 (or float, written as uint8), not " + pixelTypeName(h.type));
  if (image.pixels.size() != image.sampleCount() * pixelTypeSize(h.type))
    throw Error(path + ": the image has " + std::to_string(image.pixels.size()) + " bytes of pixels, not the " +
                std::to_string(image.sampleCount() * pixelTypeSize(h.type)) + " its header says");
  std::vector<png_text> text(image.text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const auto& [name, value] = image.text[i];
    const char* keyword = keywordOfAttribute(name);
    if (std::strlen(keyword) < 1 || std::strlen(keyword) > 79 || name.find('\0') != std::string::npos ||
        value.find('\0') != std::string::npos)
      throw Error(path + ": \"" + name + "\" cannot be a PNG text entry (a keyword has 1 to 79 characters)");
    // tEXt is Latin-1: text beyond ASCII is taken as UTF-8, which only iTXt holds.
    const bool ascii = std::all_of(value.begin(), value.end(), [](char c) { return uint8_t(c) < 0x80; });
    text[i].compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
    text[i].key = const_cast<char*>(keyword);
    text[i].text = const_cast<char*>(value.c_str());
    text[i].text_length = value.size();
  }

  std::vector<uint8_t> converted;
  const auto* samples = reinterpret_cast<const png_byte*>(image.pixels.data());
  if (h.type == PixelType::Float) {
    converted.resize(image.sampleCount());
    std::transform(image.samples<float>(), image.samples<float>() + converted.size(), converted.begin(), floatTo8Bits);
    samples = converted.data();
  }
  const int bitDepth = h.type == PixelType::UInt16 ? 16 : 8;
  const size_t rowBytes = size_t(h.width) * h.channels * (bitDepth / 8);
  std::vector<png_bytep> rows(h.height);
  for (uint32_t y = 0; y < h.height; ++y) rows[y] = const_cast<png_bytep>(samples + y * rowBytes);

  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw Error(path + ": cannot write PNG: " + std::strerror(errno));
  PngErrorState error;
  {
    PngWriteStructs s;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, recordPngError, ignorePngWarning);
    if (s.png) s.info = png_create_info_struct(s.png);
    if (!s.info) failWrite(path, "out of memory");
    if (!writePngFile(s.png, s.info, file.get(), h, bitDepth, text.data(), int(text.size()), rows.data()))
      failWrite(path, error.message);
  }
  const bool written = std::fflush(file.get()) == 0 && !std::ferror(file.get());
  const int closeResult = std::fclose(file.release());
  if (!written || closeResult != 0) failWrite(path, std::strerror(errno));
}

}  // namespace hfe::io::detail
