// The PNG (libpng) and EXR (OpenEXR) readers and writers behind io/image_file.h, against OpenImageIO as
// the independent oracle: what they write OpenImageIO reads back bit for bit (pixels, channel names, text),
// what OpenImageIO writes (and the shared data's real files) they read as OpenImageIO does, natively and
// through floatSamples(); bad files are an hfe::Error naming the path.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPreviewImage.h>
#include <OpenEXR/ImfStringVectorAttribute.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <hfembree/image_file.h>
#include "support/error_message.h"
#include "support/shared_data.h"
#include "support/temp_dir.h"

namespace fs = std::filesystem;
using namespace hfe::io;
using hfe::test::errorOf;

namespace {

fs::path tempDir() { return hfe::test::testTempDir("test_image_files", true); }

// Deterministic samples that differ from channel to channel, so a channel out of place shows.
uint32_t nextRandom(uint32_t& state) { return state = state * 1664525u + 1013904223u; }

ImageFile makeImage(uint32_t width, uint32_t height, uint32_t channels, PixelType type, uint32_t seed = 1) {
  ImageFile image;
  image.header = {width, height, channels, type};
  image.pixels.resize(image.sampleCount() * pixelTypeSize(type));
  uint32_t state = seed;
  for (size_t k = 0; k < image.sampleCount(); ++k) {
    const uint32_t r = nextRandom(state) >> 8;
    switch (type) {
      case PixelType::UInt8: image.samples<uint8_t>()[k] = uint8_t(r); break;
      case PixelType::UInt16: image.samples<uint16_t>()[k] = uint16_t(r); break;
      default: image.samples<float>()[k] = float(r % 100000) / 1000.0f - 20.0f + float(k % channels); break;
    }
  }
  return image;
}

PixelType pixelTypeOf(OIIO::TypeDesc format) {
  if (format == OIIO::TypeDesc::UINT8) return PixelType::UInt8;
  if (format == OIIO::TypeDesc::UINT16) return PixelType::UInt16;
  if (format == OIIO::TypeDesc::UINT32) return PixelType::UInt32;
  return PixelType::Float;
}

// An image as OpenImageIO reads it, alpha unassociated (the file's own values, as ours are): its native
// samples (integers as they are, anything else as float) and the same as float.
struct OiioImage {
  OIIO::ImageSpec spec;
  std::vector<std::byte> native;
  std::vector<float> floats;
};

OiioImage readWithOiio(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error("OpenImageIO cannot open " + path + ": " + OIIO::geterror());
  OiioImage image{in->spec(), {}, {}};
  // Half and double are read as float, and so are files of mixed channel types.
  const bool integers = image.spec.channelformats.empty() && (image.spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                                                              image.spec.format.basetype == OIIO::TypeDesc::UINT16 ||
                                                              image.spec.format.basetype == OIIO::TypeDesc::UINT32);
  const OIIO::TypeDesc format = integers ? image.spec.format : OIIO::TypeDesc::FLOAT;
  const size_t samples = image.spec.image_pixels() * size_t(image.spec.nchannels);
  image.native.resize(samples * format.size());
  image.floats.resize(samples);
  if (!in->read_image(0, 0, 0, image.spec.nchannels, format, image.native.data()) ||
      !in->read_image(0, 0, 0, image.spec.nchannels, OIIO::TypeDesc::FLOAT, image.floats.data()))
    throw std::runtime_error("OpenImageIO cannot read " + path + ": " + in->geterror());
  return image;
}

void writeWithOiio(const std::string& path, OIIO::ImageSpec spec, OIIO::TypeDesc dataType, const void* data) {
  spec.attribute("oiio:UnassociatedAlpha", 1);
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(dataType, data) && out->close())
      << path << ": " << (out ? out->geterror() : OIIO::geterror());
}

// The first sample where two arrays of the same size differ, or -1.
template <typename T>
long firstDifference(const T* a, const T* b, size_t count) {
  for (size_t k = 0; k < count; ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(T)) != 0) return long(k);
  return -1;
}

// readImageFile(path) is OpenImageIO's read of path: size, channels, type, native samples and floatSamples()
// bit for bit; every text entry is a string attribute of OpenImageIO's of the same name and value.
void expectReadAsOiio(const std::string& path) {
  SCOPED_TRACE(path);
  const OiioImage oiio = readWithOiio(path);
  const ImageFile ours = readImageFile(path);
  ASSERT_EQ(ours.header.width, uint32_t(oiio.spec.width));
  ASSERT_EQ(ours.header.height, uint32_t(oiio.spec.height));
  ASSERT_EQ(ours.header.channels, uint32_t(oiio.spec.nchannels));
  ASSERT_EQ(ours.pixels.size(), oiio.native.size());
  ASSERT_EQ(ours.header.type, pixelTypeOf(oiio.spec.channelformats.empty() ? oiio.spec.format : OIIO::TypeDesc::FLOAT));
  EXPECT_EQ(firstDifference(ours.pixels.data(), oiio.native.data(), ours.pixels.size()), -1) << "native samples";
  const std::vector<float> floats = floatSamples(ours);
  ASSERT_EQ(floats.size(), oiio.floats.size());
  const long k = firstDifference(floats.data(), oiio.floats.data(), floats.size());
  EXPECT_EQ(k, -1) << "floatSamples() differs from OpenImageIO's float read at sample " << k << ": "
                   << (k >= 0 ? floats[size_t(k)] : 0) << " vs " << (k >= 0 ? oiio.floats[size_t(k)] : 0);
  for (const auto& [name, value] : ours.text)
    EXPECT_EQ(oiio.spec.get_string_attribute(name, "<absent>"), value) << "text " << name;
}

// OpenImageIO's read of what writeImageFile wrote is the image: samples (of the file's type), channel
// names, text.
void expectOiioReadsBack(const std::string& path, const ImageFile& image, const std::vector<std::string>& channels) {
  SCOPED_TRACE(path);
  const OiioImage oiio = readWithOiio(path);
  ASSERT_EQ(oiio.spec.width, int(image.header.width));
  ASSERT_EQ(oiio.spec.height, int(image.header.height));
  EXPECT_EQ(oiio.spec.channelnames, channels);
  ASSERT_EQ(pixelTypeOf(oiio.spec.format), image.header.type);
  ASSERT_EQ(oiio.native.size(), image.pixels.size());
  EXPECT_EQ(firstDifference(oiio.native.data(), image.pixels.data(), image.pixels.size()), -1);
  for (const auto& [name, value] : image.text)
    EXPECT_EQ(oiio.spec.get_string_attribute(name, "<absent>"), value) << "text " << name;
}

// What the heightfield writer records.
const std::vector<std::pair<std::string, std::string>> kHeightText = {
    {"hfembree:HeightScale", "0.0152590219"},
    {"hfembree:HeightOffset", "-12.5"},
    {"ImageDescription", "hfembree heights: height = -12.5 + 0.0152590219 * value; row 0 is north"}};

const std::vector<std::string> kPngChannelNames[4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};

void expectSameImage(const ImageFile& a, const ImageFile& b) {
  ASSERT_EQ(a.header.width, b.header.width);
  ASSERT_EQ(a.header.height, b.header.height);
  ASSERT_EQ(a.header.channels, b.header.channels);
  ASSERT_EQ(a.header.type, b.header.type);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(firstDifference(a.pixels.data(), b.pixels.data(), a.pixels.size()), -1);
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

// A PNG of any colour type and depth libpng writes (OpenImageIO writes no palettes nor sub-8-bit grey):
// rows of packed samples as the file holds them, with optional palette and tRNS.
struct PngRecipe {
  uint32_t width = 5, height = 3;
  int colorType = PNG_COLOR_TYPE_GRAY, bitDepth = 8;
  int interlace = PNG_INTERLACE_NONE;
  std::vector<png_color> palette;
  std::vector<png_byte> paletteAlpha;
  bool transparentColor = false;
  png_color_16 transparent{};
};

void writeRecipe(const std::string& path, const PngRecipe& r) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const int channels = r.colorType == PNG_COLOR_TYPE_RGB          ? 3
                       : r.colorType == PNG_COLOR_TYPE_RGB_ALPHA  ? 4
                       : r.colorType == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                                                                  : 1;
  const size_t rowBytes = (size_t(r.width) * channels * r.bitDepth + 7) / 8;
  std::vector<png_byte> data(rowBytes * r.height);
  uint32_t state = 7;
  for (png_byte& b : data) b = png_byte(nextRandom(state) >> 24);
  if (!r.palette.empty()) {
    // Indices within the palette (of 4 colours, 2 at 1 bit).
    for (png_byte& b : data) b &= png_byte(r.bitDepth == 8 ? 0x03 : r.bitDepth == 4 ? 0x33 : 0xff);
  }
  std::vector<png_bytep> rows(r.height);
  for (uint32_t y = 0; y < r.height; ++y) rows[y] = &data[y * rowBytes];
  png_init_io(png, file);
  png_set_IHDR(png, info, r.width, r.height, r.bitDepth, r.colorType, r.interlace, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!r.palette.empty()) png_set_PLTE(png, info, r.palette.data(), int(r.palette.size()));
  if (!r.paletteAlpha.empty()) png_set_tRNS(png, info, r.paletteAlpha.data(), int(r.paletteAlpha.size()), nullptr);
  if (r.transparentColor) png_set_tRNS(png, info, nullptr, 0, &r.transparent);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

// --- What we write, OpenImageIO reads ---

TEST(ImageFiles, PngWrittenIsReadByOiioBitForBit) {
  const fs::path dir = tempDir();
  for (PixelType type : {PixelType::UInt8, PixelType::UInt16})
    for (uint32_t channels = 1; channels <= 4; ++channels) {
      const std::string path = (dir / ("w" + std::to_string(channels) + pixelTypeName(type) + ".png")).string();
      ImageFile image = makeImage(37, 23, channels, type, channels);
      image.text = kHeightText;
      writeImageFile(path, image);
      expectOiioReadsBack(path, image, kPngChannelNames[channels - 1]);
      const ImageFile back = readImageFile(path);
      expectSameImage(back, image);
      EXPECT_EQ(back.text, image.text);
    }
}

TEST(ImageFiles, PngTextBeyondAsciiAndRenamedKeywords) {
  const std::string path = (tempDir() / "text.png").string();
  ImageFile image = makeImage(4, 4, 3, PixelType::UInt8);
  image.text = {{"Artist", "Zoë"}, {"DocumentName", "Mauna Kea"}, {"note", "line 1\nline 2"}};
  writeImageFile(path, image);
  expectOiioReadsBack(path, image, kPngChannelNames[2]);
  EXPECT_EQ(readImageFile(path).text, image.text);
}

// Float samples go to 8 bits as OpenImageIO converts them (write_image of FLOAT data into a UINT8 file).
TEST(ImageFiles, PngFromFloatIsOiiosEightBits) {
  const fs::path dir = tempDir();
  ImageFile image;
  std::vector<float> values = {std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(),
                               -0.0f,
                               1e-30f,
                               -1e-30f};
  for (int i = 0; i <= 255; ++i)
    for (float d : {-0.5f, -0.49999f, 0.0f, 0.49999f, 0.5f}) values.push_back((float(i) + d) / 255.0f);
  for (int i = -2000; i <= 12000; ++i) values.push_back(float(i) * 1e-4f);
  while (values.size() % 3) values.push_back(0.25f);
  image.header = {uint32_t(values.size() / 3), 1, 3, PixelType::Float};
  image.pixels.resize(values.size() * 4);
  std::memcpy(image.pixels.data(), values.data(), image.pixels.size());
  const std::string ours = (dir / "ours.png").string(), theirs = (dir / "theirs.png").string();
  writeImageFile(ours, image);
  writeWithOiio(theirs, OIIO::ImageSpec(int(image.header.width), 1, 3, OIIO::TypeDesc::UINT8), OIIO::TypeDesc::FLOAT,
                values.data());
  const OiioImage a = readWithOiio(ours), b = readWithOiio(theirs);
  ASSERT_EQ(a.spec.format, OIIO::TypeDesc::UINT8);
  ASSERT_EQ(a.native.size(), b.native.size());
  const long k = firstDifference(a.native.data(), b.native.data(), a.native.size());
  EXPECT_EQ(k, -1) << "value " << (k >= 0 ? values[size_t(k)] : 0) << ": " << (k >= 0 ? int(a.native[size_t(k)]) : 0)
                   << " vs OpenImageIO's " << (k >= 0 ? int(b.native[size_t(k)]) : 0);
}

TEST(ImageFiles, ExrWrittenIsReadByOiioBitForBit) {
  const fs::path dir = tempDir();
  const std::vector<std::string> names[4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  for (uint32_t channels = 1; channels <= 4; ++channels) {
    const std::string path = (dir / ("w" + std::to_string(channels) + ".exr")).string();
    ImageFile image = makeImage(41, 19, channels, PixelType::Float, channels);
    // Values no half holds, and the special ones.
    float* s = image.samples<float>();
    s[0] = std::numeric_limits<float>::quiet_NaN();
    s[1] = std::numeric_limits<float>::infinity();
    s[2] = std::numeric_limits<float>::denorm_min();
    s[3] = 1.0f / 3.0f;
    image.text = {{"ImageDescription", "a film"}, {"hfembree:camera", "pinhole"}, {"Copyright", "none"}};
    writeImageFile(path, image);
    expectOiioReadsBack(path, image, names[channels - 1]);
    const ImageFile back = readImageFile(path);
    expectSameImage(back, image);
    for (const auto& entry : image.text)
      EXPECT_NE(std::find(back.text.begin(), back.text.end(), entry), back.text.end()) << entry.first;
    OIIO::ImageSpec config;
    auto in = OIIO::ImageInput::open(path, &config);
    EXPECT_EQ(in->spec().get_string_attribute("compression"), "zip");
  }
}

// OpenEXR's pool compresses and decompresses blocks of rows in parallel: the same file, the same pixels.
TEST(ImageFiles, ExrThreadsWriteTheSameFileAndReadTheSamePixels) {
  const fs::path dir = tempDir();
  const ImageFile image = makeImage(300, 257, 3, PixelType::Float, 7);  // many 16-row blocks, a partial last
  const std::string one = (dir / "one.exr").string(), two = (dir / "two.exr").string();
  setImageThreads(0);
  writeImageFile(one, image);
  setImageThreads(2);
  writeImageFile(two, image);
  const ImageFile back = readImageFile(two);
  setImageThreads(0);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(one), bytes(two));
  expectSameImage(back, image);
}

// --- What OpenImageIO writes, we read as it does ---

TEST(ImageFiles, PngWrittenByOiioIsReadAsOiioReadsIt) {
  const fs::path dir = tempDir();
  for (PixelType type : {PixelType::UInt8, PixelType::UInt16})
    for (uint32_t channels = 1; channels <= 4; ++channels) {
      const std::string path = (dir / ("o" + std::to_string(channels) + pixelTypeName(type) + ".png")).string();
      const ImageFile image = makeImage(29, 31, channels, type, 10 + channels);
      const OIIO::TypeDesc format = type == PixelType::UInt8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
      OIIO::ImageSpec spec(29, 31, int(channels), format);
      spec.attribute("ImageDescription", "written by OpenImageIO");
      spec.attribute("hfembree:HeightScale", "2.5");
      writeWithOiio(path, spec, format, image.pixels.data());
      expectReadAsOiio(path);
      const ImageFile ours = readImageFile(path);
      expectSameImage(ours, image);
      ASSERT_NE(ours.textValue("ImageDescription"), nullptr);
      EXPECT_EQ(*ours.textValue("ImageDescription"), "written by OpenImageIO");
      ASSERT_NE(ours.textValue("hfembree:HeightScale"), nullptr);
      EXPECT_EQ(*ours.textValue("hfembree:HeightScale"), "2.5");
    }
}

TEST(ImageFiles, PngPaletteLowBitDepthTransparencyAndInterlace) {
  const fs::path dir = tempDir();
  const std::vector<png_color> palette = {{10, 20, 30}, {200, 100, 0}, {0, 255, 7}, {90, 90, 90}};
  std::vector<std::pair<std::string, PngRecipe>> recipes;
  for (int depth : {1, 2, 4, 8}) {
    PngRecipe grey;
    grey.bitDepth = depth;
    recipes.push_back({"grey" + std::to_string(depth), grey});
    PngRecipe indexed;
    indexed.colorType = PNG_COLOR_TYPE_PALETTE;
    indexed.bitDepth = depth;
    indexed.palette.assign(palette.begin(), palette.begin() + (depth == 1 ? 2 : 4));
    recipes.push_back({"palette" + std::to_string(depth), indexed});
    indexed.paletteAlpha = {128, 0, 255};
    indexed.paletteAlpha.resize(indexed.palette.size() - 1);
    recipes.push_back({"palette_trns" + std::to_string(depth), indexed});
  }
  PngRecipe greyKey;
  greyKey.transparentColor = true;
  greyKey.transparent.gray = 0x80;
  recipes.push_back({"grey_trns", greyKey});
  PngRecipe rgb16Key;
  rgb16Key.colorType = PNG_COLOR_TYPE_RGB;
  rgb16Key.bitDepth = 16;
  rgb16Key.transparentColor = true;
  rgb16Key.transparent.red = 0x1234;
  recipes.push_back({"rgb16_trns", rgb16Key});
  PngRecipe interlaced;
  interlaced.colorType = PNG_COLOR_TYPE_RGB_ALPHA;
  interlaced.width = 33;
  interlaced.height = 17;
  interlaced.interlace = PNG_INTERLACE_ADAM7;
  recipes.push_back({"adam7", interlaced});
  PngRecipe grey4Interlaced = recipes[0].second;
  grey4Interlaced.bitDepth = 4;
  grey4Interlaced.width = 19;
  grey4Interlaced.height = 11;
  grey4Interlaced.interlace = PNG_INTERLACE_ADAM7;
  recipes.push_back({"grey4_adam7", grey4Interlaced});
  for (const auto& [name, recipe] : recipes) {
    const std::string path = (dir / (name + ".png")).string();
    writeRecipe(path, recipe);
    expectReadAsOiio(path);
  }
  // A tRNS chunk is an alpha channel, a palette three channels.
  EXPECT_EQ(readImageFile((dir / "palette_trns4.png").string()).header.channels, 4u);
  EXPECT_EQ(readImageFile((dir / "palette4.png").string()).header.channels, 3u);
  EXPECT_EQ(readImageFile((dir / "grey_trns.png").string()).header.channels, 2u);
}

TEST(ImageFiles, ExrWrittenByOiioIsReadAsOiioReadsIt) {
  const fs::path dir = tempDir();
  struct Case {
    std::string name;
    std::vector<std::string> channels;
    OIIO::TypeDesc format;
    int tile = 0;
    int x = 0, y = 0;
  };
  const std::vector<Case> cases = {
      {"y_half", {"Y"}, OIIO::TypeDesc::HALF},
      {"rgb_float", {"R", "G", "B"}, OIIO::TypeDesc::FLOAT},
      {"rgba_half", {"R", "G", "B", "A"}, OIIO::TypeDesc::HALF},
      {"rgba_tiled", {"R", "G", "B", "A"}, OIIO::TypeDesc::FLOAT, 16},
      {"y_tiled_half", {"Y"}, OIIO::TypeDesc::HALF, 32},
      {"origin", {"R", "G", "B"}, OIIO::TypeDesc::FLOAT, 0, 7, -5},
      {"origin_tiled", {"Y", "A"}, OIIO::TypeDesc::HALF, 16, -3, 11},
      {"extra", {"Z", "B", "G", "R", "A", "alpha", "beta.x", "depth"}, OIIO::TypeDesc::FLOAT},
      {"layers", {"N.z", "N.x", "N.y", "P.Y", "P.X", "diffuse.B", "diffuse.R", "diffuse.G", "Y"}, OIIO::TypeDesc::HALF},
      {"vector", {"X", "Y", "Z"}, OIIO::TypeDesc::FLOAT},
      {"ids", {"id", "mask"}, OIIO::TypeDesc::UINT32},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / (c.name + ".exr")).string();
    const int channels = int(c.channels.size());
    OIIO::ImageSpec spec(45, 21, channels, c.format);
    spec.channelnames = c.channels;
    spec.alpha_channel = -1;
    spec.x = c.x;
    spec.y = c.y;
    if (c.tile) spec.tile_width = spec.tile_height = c.tile;
    spec.attribute("ImageDescription", "from OpenImageIO");
    spec.attribute("hfembree:note", "kept");
    const ImageFile data = makeImage(45, 21, uint32_t(channels),
                                     c.format == OIIO::TypeDesc::UINT32 ? PixelType::UInt32 : PixelType::Float, 3);
    writeWithOiio(path, spec, c.format == OIIO::TypeDesc::UINT32 ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT,
                  data.pixels.data());
    expectReadAsOiio(path);
    const ImageFile ours = readImageFile(path);
    ASSERT_NE(ours.textValue("ImageDescription"), nullptr) << c.name;
    EXPECT_EQ(*ours.textValue("ImageDescription"), "from OpenImageIO");
    ASSERT_NE(ours.textValue("hfembree:note"), nullptr);
  }
}

// TIFFs, read row by row by the plugin where they hold its type (OpenImageIO's read_image goes through 256
// rows whatever the height), by read_image where converted (half, double) or tiled: the same samples as
// OpenImageIO's own read, with an origin off 0 and many channels too.
TEST(ImageFiles, TiffIsReadAsOiioReadsIt) {
  const fs::path dir = tempDir();
  struct Case {
    std::string name;
    int width, height, channels;
    OIIO::TypeDesc format;
    int tile = 0, y = 0;
  };
  const std::vector<Case> cases = {
      {"u8", 45, 21, 1, OIIO::TypeDesc::UINT8},
      {"u16", 45, 21, 1, OIIO::TypeDesc::UINT16},
      {"u16_rgb", 33, 17, 3, OIIO::TypeDesc::UINT16},
      {"u32", 20, 9, 2, OIIO::TypeDesc::UINT32},
      {"half", 45, 21, 1, OIIO::TypeDesc::HALF},
      {"double", 19, 23, 2, OIIO::TypeDesc::DOUBLE},
      {"float_origin", 30, 12, 1, OIIO::TypeDesc::FLOAT, 0, 9},
      {"wide_35", 4000, 2, 35, OIIO::TypeDesc::UINT32},
      {"tiled", 40, 40, 1, OIIO::TypeDesc::FLOAT, 16},
  };
  for (const Case& c : cases) {
    const std::string path = (dir / (c.name + ".tif")).string();
    OIIO::ImageSpec spec(c.width, c.height, c.channels, c.format);
    spec.alpha_channel = -1;
    spec.y = c.y;
    if (c.tile) spec.tile_width = spec.tile_height = c.tile;
    const ImageFile data = makeImage(uint32_t(c.width), uint32_t(c.height), uint32_t(c.channels), PixelType::Float, 5);
    writeWithOiio(path, spec, OIIO::TypeDesc::FLOAT, data.pixels.data());
    expectReadAsOiio(path);
  }
}

// Half and uint channels in one file: Float, the uint ones scaled to [0, 1] as OpenImageIO does.
TEST(ImageFiles, ExrMixedChannelTypesAreFloat) {
  const std::string path = (tempDir() / "mixed.exr").string();
  OIIO::ImageSpec spec(13, 9, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "id", "G"};
  spec.channelformats = {OIIO::TypeDesc::HALF, OIIO::TypeDesc::UINT32, OIIO::TypeDesc::FLOAT};
  std::vector<float> data(13 * 9 * 3);
  for (size_t k = 0; k < data.size(); ++k) data[k] = float(k % 3 == 1 ? (k * 2654435761u) % 1000 / 1000.0 : k * 0.37);
  writeWithOiio(path, spec, OIIO::TypeDesc::FLOAT, data.data());
  expectReadAsOiio(path);
  EXPECT_EQ(readImageFile(path).header.type, PixelType::Float);
}

// --- The shared data's real files, both ways ---

class SharedImages : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedImages, ReadAsOiioAndWrittenBackBitForBit) {
  HFE_REQUIRE_SHARED(file, GetParam());
  expectReadAsOiio(file.string());
  const ImageFile image = readImageFile(file.string());
  if (image.header.channels > 4) GTEST_SKIP() << file << ": " << image.header.channels << " channels, not written";
  const std::string copy = (tempDir() / file.filename()).string();
  writeImageFile(copy, image);
  const std::vector<std::string> exrNames[4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  expectOiioReadsBack(
      copy, image,
      file.extension() == ".png" ? kPngChannelNames[image.header.channels - 1] : exrNames[image.header.channels - 1]);
  expectSameImage(readImageFile(copy), image);
}

INSTANTIATE_TEST_SUITE_P(
    ImageFiles, SharedImages,
    ::testing::Values("scenes/cs348b/skylight-morn.exr", "scenes/cs348b/grid.exr",
                      "scenes/cs348b/reference-renders/hftest.exr", "scenes/cs348b/reference-renders/landsea-0.exr",
                      "scenes/cs348b/reference-renders/landsea-1.exr", "scenes/cs348b/reference-renders/landsea-2.exr",
                      "scenes/cs348b/reference-renders/landsea-big.exr", "scenes/cs348b/reference-renders/texture.exr",
                      "dem/ps_height_1k.png", "dem/ps_texture_1k.png", "dem/gcanyon_height_4k2k.png"),
    [](const ::testing::TestParamInfo<const char*>& info) {
      std::string name = fs::path(info.param).stem().string();
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// --- Bad input ---

void expectErrorNamingPath(const std::string& path, const std::string& what) {
  const std::string message = errorOf([&] { readImageFile(path); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << what << ": " << message;
}

TEST(ImageFiles, BadFilesAreErrorsNamingThePath) {
  const fs::path dir = tempDir();
  const std::string png = (dir / "good.png").string(), exr = (dir / "good.exr").string();
  writeImageFile(png, makeImage(64, 64, 3, PixelType::UInt8));
  writeImageFile(exr, makeImage(64, 64, 3, PixelType::Float));
  for (const std::string& good : {png, exr}) {
    const std::string bytes = fileBytes(good);
    const std::string ext = fs::path(good).extension().string();
    const std::string half = (dir / ("half" + ext)).string(), header = (dir / ("header" + ext)).string(),
                      garbage = (dir / ("garbage" + ext)).string(), flipped = (dir / ("flipped" + ext)).string();
    writeBytes(half, bytes.substr(0, bytes.size() / 2));
    writeBytes(header, bytes.substr(0, ext == ".png" ? 8 : 4));
    writeBytes(garbage, bytes.substr(0, ext == ".png" ? 8 : 4) + std::string(3000, '\x5a'));
    std::string corrupt = bytes;
    for (size_t k = corrupt.size() / 2; k < corrupt.size(); k += 7) corrupt[k] = char(~corrupt[k]);
    writeBytes(flipped, corrupt);
    expectErrorNamingPath(half, "cut in half");
    expectErrorNamingPath(header, "signature alone");
    expectErrorNamingPath(garbage, "garbage after the signature");
    expectErrorNamingPath(flipped, "corrupt second half");
  }
  const std::string empty = (dir / "empty.png").string();
  writeBytes(empty, "");
  expectErrorNamingPath(empty, "empty file");
  expectErrorNamingPath((dir / "missing.png").string(), "missing file");
  expectErrorNamingPath((dir / "missing.exr").string(), "missing file");
}

TEST(ImageFiles, AbsurdSizesAreRefusedBeforeAllocation) {
  const fs::path dir = tempDir();
  // An IHDR of 1,000,000 x 1,000,000 RGBA16 pixels (8 TB), then a few bytes of image data.
  const std::string png = (dir / "huge.png").string();
  {
    std::FILE* file = std::fopen(png.c_str(), "wb");
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(p);
    png_set_user_limits(p, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
    png_init_io(p, file);
    png_set_IHDR(p, info, 1000000, 1000000, 16, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(p, info);
    const png_byte data[4] = {0x78, 0x9c, 0, 0};
    png_write_chunk(p, reinterpret_cast<png_const_bytep>("IDAT"), data, sizeof data);
    png_destroy_write_struct(&p, &info);
    std::fclose(file);
  }
  const std::string pngMessage = errorOf([&] { readImageFile(png); });
  EXPECT_EQ(pngMessage.rfind(png + ": ", 0), 0u) << pngMessage;
  EXPECT_NE(pngMessage.find("1000000 x 1000000"), std::string::npos) << pngMessage;

  const std::string exr = (dir / "huge.exr").string();
  {
    Imf::Header header(Imath::Box2i({0, 0}, {999999, 999999}), Imath::Box2i({0, 0}, {999999, 999999}));
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(exr.c_str(), header);
  }
  const std::string exrMessage = errorOf([&] { readImageFile(exr); });
  EXPECT_EQ(exrMessage.rfind(exr + ": ", 0), 0u) << exrMessage;
  EXPECT_NE(exrMessage.find("1000000 x 1000000"), std::string::npos) << exrMessage;
}

// OpenEXR reads a chlist by its content and a fixed-size type by its type, whatever the attribute's size
// field says: a file where the two disagree is corrupt, said before OpenEXR reads on misaligned (fuzz_image:
// 2 GB of strings from a 512-byte file). A stringvector's or a preview's OpenEXR checks itself.
TEST(ImageFiles, ExrAttributeSizesThatDisagreeWithTheirContentAreCorrupt) {
  const fs::path dir = tempDir();
  const std::string good = (dir / "good.exr").string();
  {
    Imf::Header header(2, 2);
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    header.insert("names", Imf::StringVectorAttribute({"ab", "cde"}));
    header.setPreviewImage(Imf::PreviewImage(2, 1));
    Imf::OutputFile file(good.c_str(), header);
    const float pixels[4] = {1, 2, 3, 4};
    Imf::FrameBuffer frame;
    frame.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(pixels)), 4, 8));
    file.setFrameBuffer(frame);
    file.writePixels(2);
  }
  ASSERT_EQ(readImageFile(good).header.width, 2u);
  const std::string bytes = fileBytes(good);
  // The file with the int32 at `offset` bytes after attribute `tag` (its name\0type\0) added `delta` to.
  const auto patched = [&](const std::string& tag, size_t offset, int32_t delta) {
    const size_t at = bytes.find(tag);
    EXPECT_NE(at, std::string::npos) << tag;
    std::string out = bytes;
    int32_t value;
    std::memcpy(&value, out.data() + at + tag.size() + offset, 4);
    value += delta;
    std::memcpy(out.data() + at + tag.size() + offset, &value, 4);
    const std::string path = (dir / ("patched" + std::to_string(at) + "_" + std::to_string(offset) + ".exr")).string();
    writeBytes(path, out);
    return path;
  };
  using namespace std::string_literals;
  const struct {
    std::string tag;
    size_t offset;
    int32_t delta;
    const char* says;  // "" where OpenEXR's own error is the message
  } cases[] = {
      {"channels\0chlist\0"s, 0, -4, "attribute channels of type chlist"},
      {"channels\0chlist\0"s, 0, +1, "attribute channels of type chlist"},
      {"names\0stringvector\0"s, 4, 1000000, ""},
      {"names\0stringvector\0"s, 4, -1000, ""},
      {"preview\0preview\0"s, 4, 1, ""},
      {"screenWindowCenter\0v2f\0"s, 0, -7, "attribute screenWindowCenter of type v2f"},
  };
  for (const auto& c : cases) {
    const std::string path = patched(c.tag, c.offset, c.delta);
    const std::string message = errorOf([&] { readImageFile(path); });
    EXPECT_EQ(message.rfind(path + (*c.says ? ": corrupt EXR header: "s + c.says : ": "s), 0), 0u) << message;
  }
}

// The caller's check sees the header first, and its error is the reader's.
TEST(ImageFiles, HeaderCheckRunsFirst) {
  const fs::path dir = tempDir();
  const std::string png = (dir / "c.png").string(), exr = (dir / "c.exr").string();
  writeImageFile(png, makeImage(17, 5, 2, PixelType::UInt16));
  writeImageFile(exr, makeImage(17, 5, 4, PixelType::Float));
  for (const auto& [path, expected] : {std::pair{png, ImageHeader{17, 5, 2, PixelType::UInt16}},
                                       std::pair{exr, ImageHeader{17, 5, 4, PixelType::Float}}}) {
    ImageHeader seen;
    const std::string message = errorOf([&, path = path] {
      readImageFile(path, [&](const std::string& p, const ImageHeader& h) {
        seen = h;
        throw hfe::Error(p + ": refused by the caller");
      });
    });
    EXPECT_EQ(message, path + ": refused by the caller");
    EXPECT_EQ(seen.width, expected.width);
    EXPECT_EQ(seen.height, expected.height);
    EXPECT_EQ(seen.channels, expected.channels);
    EXPECT_EQ(seen.type, expected.type);
  }
}

TEST(ImageFiles, FailedWritesLeaveNoFile) {
  const fs::path dir = tempDir();
  const std::string png = (dir / "five.png").string(), exr = (dir / "five.exr").string(),
                    text = (dir / "badkey.png").string(), nodir = (dir / "no" / "such.exr").string();
  EXPECT_EQ(errorOf([&] { writeImageFile(png, makeImage(4, 4, 5, PixelType::UInt8)); }).rfind(png + ": ", 0), 0u);
  EXPECT_EQ(errorOf([&] { writeImageFile(exr, makeImage(4, 4, 5, PixelType::Float)); }).rfind(exr + ": ", 0), 0u);
  ImageFile badKey = makeImage(4, 4, 1, PixelType::UInt8);
  badKey.text = {{std::string(80, 'k'), "too long a keyword"}};
  EXPECT_EQ(errorOf([&] { writeImageFile(text, badKey); }).rfind(text + ": ", 0), 0u);
  ImageFile badAttribute = makeImage(4, 4, 1, PixelType::Float);
  badAttribute.text = {{"channels", "not a channel list"}};
  const std::string clash = (dir / "clash.exr").string();
  EXPECT_EQ(errorOf([&] { writeImageFile(clash, badAttribute); }).rfind(clash + ": ", 0), 0u);
  EXPECT_EQ(errorOf([&] { writeImageFile(nodir, makeImage(4, 4, 1, PixelType::Float)); }).rfind(nodir + ": ", 0), 0u);
  for (const std::string& path : {png, exr, text, clash}) EXPECT_FALSE(fs::exists(path)) << path;
}

}  // namespace
