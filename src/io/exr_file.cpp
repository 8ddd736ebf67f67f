// EXR files through OpenEXR's C++ API, every channel through a FLOAT (or UINT) slice, so half samples
// reach us exactly and float ones untouched (RgbaInputFile would round them to half). OpenEXR's global
// thread count is left as the application set it (by default none: the calling thread does the work):
// it is the whole process's, and the tracer's cores are TBB's.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <hfembree/hfembree.h>
#include <strings.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "io/image_codecs.h"

namespace hfe::io::detail {
namespace {

// OpenImageIO's names for the EXR string attributes it renames (the rest keep theirs), both ways.
struct AttributeName {
  const char* exr;
  const char* text;
};
constexpr AttributeName kAttributeNames[] = {
    {"comments", "ImageDescription"}, {"owner", "Copyright"}, {"capDate", "DateTime"}};

std::string textOfAttribute(const std::string& name) {
  for (const AttributeName& a : kAttributeNames)
    if (name == a.exr) return a.text;
  return name;
}

std::string attributeOfText(const std::string& name) {
  for (const AttributeName& a : kAttributeNames)
    if (name == a.text) return a.exr;
  return name;
}

// A channel where OpenImageIO puts it: by layer (the name up to its last dot), then R, G, B, (Y,) A, Z and
// their kin in that order, then by name. A layer with X and Y or Z is a vector: X, Y, Z after R, G, B.
struct ChannelPlace {
  std::string name, layer, suffix;
  Imf::PixelType type;
  int rank = 0;
};

constexpr const char* kChannelRanks[] = {"R",     "Red", "G",  "Green", "B",  "Blue", "Y",  "real", "imag",  "A",
                                         "Alpha", "AR",  "RA", "AG",    "GA", "AB",   "BA", "Z",    "Depth", "Zback"};
constexpr const char* kVectorChannelRanks[] = {"R",  "Red", "G",    "Green", "B",  "Blue",  "X",
                                               "Y",  "Z",   "real", "imag",  "A",  "Alpha", "AR",
                                               "RA", "AG",  "GA",   "AB",    "BA", "Depth", "Zback"};

template <size_t N>
int channelRank(const std::string& suffix, const char* const (&ranks)[N]) {
  for (size_t i = 0; i < N; ++i)
    if (strcasecmp(suffix.c_str(), ranks[i]) == 0) return int(i);
  return int(N);
}

std::vector<ChannelPlace> channelsInOrder(const Imf::ChannelList& list) {
  std::vector<ChannelPlace> channels;
  for (auto it = list.begin(); it != list.end(); ++it) {
    const std::string name = it.name();
    const size_t dot = name.rfind('.');
    const size_t split = dot == std::string::npos ? 0 : dot + 1;
    channels.push_back({name, name.substr(0, split), name.substr(split), it.channel().type});
  }
  std::stable_sort(channels.begin(), channels.end(),
                   [](const ChannelPlace& a, const ChannelPlace& b) { return a.layer < b.layer; });
  for (auto begin = channels.begin(); begin != channels.end();) {
    const auto end =
        std::find_if(begin, channels.end(), [&](const ChannelPlace& c) { return c.layer != begin->layer; });
    const auto has = [&](const char* suffix) {
      return std::any_of(begin, end, [&](const ChannelPlace& c) { return strcasecmp(c.suffix.c_str(), suffix) == 0; });
    };
    const bool vector = has("X") && (has("Y") || has("Z"));
    for (auto c = begin; c != end; ++c)
      c->rank = vector ? channelRank(c->suffix, kVectorChannelRanks) : channelRank(c->suffix, kChannelRanks);
    std::sort(begin, end, [](const ChannelPlace& a, const ChannelPlace& b) {
      return a.rank != b.rank ? a.rank < b.rank : a.suffix < b.suffix;
    });
    begin = end;
  }
  return channels;
}

// OpenImageIO's uint32 to float, for a uint channel among float ones: scaled to [0, 1].
float uintToFloat(uint32_t value) { return float(value) * (1.0f / 4294967295.0f); }

// OpenEXR reads a chlist by its content, whatever its size field says (a preview and a stringvector it
// checks against theirs): where the two disagree, every attribute after it is misaligned (a chlist of 19
// bytes holding 23 led to 55 strings of 36 MB: fuzz_image). A chlist is channels of name\0, int32 type,
// 4 bytes of pLinear and reserved, int32 x and y sampling, then \0: its `size` bytes must hold exactly that.
bool chlistFillsItsSize(const unsigned char* value, int32_t size) {
  int32_t at = 0;
  while (at < size && value[at] != 0) {
    const size_t name = strnlen(reinterpret_cast<const char*>(value + at), size_t(size - at));
    if (name > 255) return false;
    at += int32_t(name) + 1 + 16;
  }
  return at == size - 1;
}

// The header's attributes (EXR's layout: magic, version, then name\0 type\0 int32 size and size bytes of
// value, a header ended by an empty name; a multi-part file has several, ended by an empty one), each
// size checked against the bytes left in the file. OpenEXR 3.1 sizes a string attribute's buffer from its
// claimed size before reading it: a 506-byte file claimed 1.9 GB (fuzz_image). Refused here first.
void checkExrAttributeSizes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open");
  const int64_t fileBytes = int64_t(in.tellg());
  in.seekg(0);
  auto corrupt = [&](const std::string& what) { return Error(path + ": corrupt EXR header: " + what); };
  unsigned char start[8];
  if (!in.read(reinterpret_cast<char*>(start), 8)) throw corrupt("shorter than its 8-byte start");
  const bool multiPart = start[5] & 0x10;  // version flags, bit 12
  const auto readName = [&](std::string& name) {
    name.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (name.size() >= 255) throw corrupt("an attribute name or type longer than 255 bytes");
      name += c;
    }
    throw corrupt("ends inside an attribute name");
  };
  const auto int32At = [](const unsigned char* b) {
    return int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24);
  };
  std::string name, type;
  for (int headers = 0;; ++headers) {
    bool empty = true;
    // What the first part's chunk table needs: its data window, compression and tile size.
    int64_t width = 0, height = 0, tileX = 0, tileY = 0;
    int compression = 0;
    while (readName(name) && !name.empty()) {
      empty = false;
      readName(type);
      unsigned char b[4];
      if (!in.read(reinterpret_cast<char*>(b), 4)) throw corrupt("ends inside attribute " + name + "'s size");
      const int32_t size = int32At(b);
      const int64_t left = fileBytes - int64_t(in.tellg());
      if (size < 0 || size > left)
        throw corrupt("attribute " + name + " claims " + std::to_string(size) + " bytes, the file has " +
                      std::to_string(left) + " left");
      // OpenEXR reads a value of a fixed-size type by its type, whatever its size field says: a wrong one
      // misaligns every attribute after it (a v2f of 1 byte led to a string of 2 GB: fuzz_image).
      static const std::pair<const char*, int32_t> kFixedSizes[] = {{"box2i", 16},
                                                                    {"box2f", 16},
                                                                    {"v2i", 8},
                                                                    {"v2f", 8},
                                                                    {"v3i", 12},
                                                                    {"v3f", 12},
                                                                    {"int", 4},
                                                                    {"float", 4},
                                                                    {"double", 8},
                                                                    {"compression", 1},
                                                                    {"lineOrder", 1},
                                                                    {"envmap", 1},
                                                                    {"m33f", 36},
                                                                    {"m44f", 64},
                                                                    {"tiledesc", 9},
                                                                    {"rational", 8},
                                                                    {"timecode", 8},
                                                                    {"keycode", 28},
                                                                    {"chromaticities", 32},
                                                                    {"deepImageState", 1}};
      for (const auto& [fixedType, fixedSize] : kFixedSizes)
        if (type == fixedType && size != fixedSize)
          throw corrupt("attribute " + name + " of type " + type + " has " + std::to_string(size) + " bytes, not " +
                        std::to_string(fixedSize));
      const auto at = in.tellg();
      if (type == "chlist") {
        std::vector<unsigned char> value(static_cast<size_t>(size));
        in.read(reinterpret_cast<char*>(value.data()), size);
        if (!chlistFillsItsSize(value.data(), size))
          throw corrupt("attribute " + name + " of type chlist holds other than its " + std::to_string(size) +
                        " bytes");
      }
      unsigned char v[16] = {};
      in.seekg(at);
      if (size <= 16) in.read(reinterpret_cast<char*>(v), size);
      if (name == "dataWindow" && type == "box2i" && size == 16) {
        width = int64_t(int32At(v + 8)) - int32At(v) + 1;
        height = int64_t(int32At(v + 12)) - int32At(v + 4) + 1;
      } else if (name == "compression" && size == 1) {
        compression = v[0];
      } else if (name == "tiles" && type == "tiledesc" && size == 9) {
        tileX = int32At(v), tileY = int32At(v + 4);
      }
      in.seekg(at + std::streamoff(size));
    }
    // OpenEXR reads the table of chunk offsets (8 bytes a chunk) into memory before any pixel: a file
    // shorter than its table is refused before it is allocated. Rows a chunk by compression (OpenEXR's
    // layout): 1 for none, RLE and ZIPS; 16 for ZIP and PXR24; 32 for PIZ, B44, B44A and DWAA; 256 for DWAB.
    if (headers == 0 && width > 0 && height > 0) {
      static constexpr int64_t kRows[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
      const int64_t rows = compression < 10 ? kRows[compression] : 1;
      const int64_t chunks = tileX > 0 && tileY > 0 ? ((width + tileX - 1) / tileX) * ((height + tileY - 1) / tileY)
                                                    : (height + rows - 1) / rows;
      if (chunks > fileBytes / 8)
        throw corrupt(std::to_string(width) + " x " + std::to_string(height) + " pixels need " +
                      std::to_string(chunks) + " chunks, more than its " + std::to_string(fileBytes) + " bytes hold");
    }
    if (!multiPart || empty) return;
  }
}

ImageFile readExrFile(const std::string& path, const HeaderCheck& check) {
  checkExrAttributeSizes(path);
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i window = header.dataWindow();
  const int64_t width = int64_t(window.max.x) - window.min.x + 1;
  const int64_t height = int64_t(window.max.y) - window.min.y + 1;
  if (width < 1 || height < 1 || width > UINT32_MAX || height > UINT32_MAX)
    throw Error(path + ": corrupt EXR: data window of " + std::to_string(width) + " x " + std::to_string(height) +
                " pixels");
  const std::vector<ChannelPlace> channels = channelsInOrder(header.channels());
  if (channels.empty()) throw Error(path + ": EXR without channels");
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
      throw Error(path + ": EXR channel " + it.name() + " is subsampled, which is not supported");
  const bool allUint =
      std::all_of(channels.begin(), channels.end(), [](const ChannelPlace& c) { return c.type == Imf::UINT; });

  ImageFile image;
  image.header = {uint32_t(width), uint32_t(height), uint32_t(channels.size()),
                  allUint ? PixelType::UInt32 : PixelType::Float};
  const uint64_t bytes = uint64_t(width) * uint64_t(height) * channels.size() * 4;
  if (bytes / 4 / channels.size() / uint64_t(height) != uint64_t(width) || bytes > kMaxImageBytes)
    throw Error(path + ": " + std::to_string(width) + " x " + std::to_string(height) + " pixels of " +
                std::to_string(channels.size()) + " channels is more than the 16 GiB an image may take");
  if (check) check(path, image.header);

  resizePixels(image, bytes);
  const size_t pixelBytes = channels.size() * 4;
  Imf::FrameBuffer frame;
  for (size_t c = 0; c < channels.size(); ++c)
    frame.insert(channels[c].name, Imf::Slice::Make(channels[c].type == Imf::UINT ? Imf::UINT : Imf::FLOAT,
                                                    image.pixels.data() + c * 4, window, pixelBytes));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  if (!allUint) {
    for (size_t c = 0; c < channels.size(); ++c) {
      if (channels[c].type != Imf::UINT) continue;
      for (std::byte* p = image.pixels.data() + c * 4; p < image.pixels.data() + bytes; p += pixelBytes) {
        uint32_t value;
        std::memcpy(&value, p, 4);
        const float converted = uintToFloat(value);
        std::memcpy(p, &converted, 4);
      }
    }
  }

  for (auto it = header.begin(); it != header.end(); ++it)
    if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
      if (std::strcmp(it.name(), "type") != 0) image.text.emplace_back(textOfAttribute(it.name()), text->value());
  return image;
}

// ZIP (zlib on blocks of 16 rows, OpenEXR's level 4), OpenImageIO's default: the same files as before.
// On a rendered 600x600 RGB float film no compression writes 16 % more bytes, ZIPS 7 % more; PIZ 4 % fewer
// in 1.5 times as long. ZIP's cost (0.1 s of one core for that film) is paid once a render.
constexpr Imf::Compression kExrCompression = Imf::ZIP_COMPRESSION;

void writeExrFile(const std::string& path, const ImageFile& image, std::ofstream& stream) {
  static constexpr const char* kChannelNames[4][4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  const ImageHeader& h = image.header;
  Imf::Header header(int(h.width), int(h.height));
  header.compression() = kExrCompression;
  for (const auto& [name, value] : image.text) header.insert(attributeOfText(name), Imf::StringAttribute(value));
  const size_t pixelBytes = size_t(h.channels) * 4;
  Imf::FrameBuffer frame;
  for (uint32_t c = 0; c < h.channels; ++c) {
    header.channels().insert(kChannelNames[h.channels - 1][c], Imf::Channel(Imf::FLOAT));
    frame.insert(kChannelNames[h.channels - 1][c],
                 Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()) + c * 4),
                            pixelBytes, pixelBytes * h.width));
  }
  Imf::StdOFStream out(stream, path.c_str());
  Imf::OutputFile file(out, header);
  file.setFrameBuffer(frame);
  file.writePixels(int(h.height));
}

[[noreturn]] void failWrite(const std::string& path, const std::string& why) {
  std::remove(path.c_str());
  throw Error(path + ": cannot write EXR: " + why);
}

}  // namespace

ImageFile readExr(const std::string& path, const HeaderCheck& check) {
  try {
    return readExrFile(path, check);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // OpenEXR's messages name the file already, mostly; ours starts with it whatever they say.
    throw Error(path + ": cannot read EXR: " + e.what());
  }
}

void writeExr(const std::string& path, const ImageFile& image) {
  const ImageHeader& h = image.header;
  if (h.width == 0 || h.height == 0 || h.width > INT32_MAX || h.height > INT32_MAX)
    throw Error(path + ": cannot write a " + std::to_string(h.width) + " x " + std::to_string(h.height) + " EXR");
  if (h.channels < 1 || h.channels > 4)
    throw Error(path + ": EXR images are written with 1 to 4 channels (Y, YA, RGB, RGBA), not " +
                std::to_string(h.channels));
  if (h.type != PixelType::Float)
    throw Error(path + ": EXR images are written from float samples, not " + std::string(pixelTypeName(h.type)));
  if (image.pixels.size() != image.sampleCount() * 4)
    throw Error(path + ": the image has " + std::to_string(image.pixels.size()) + " bytes of pixels, not the " +
                std::to_string(image.sampleCount() * 4) + " its header says");
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  if (!stream) throw Error(path + ": cannot write EXR: cannot create the file");
  try {
    writeExrFile(path, image, stream);
  } catch (const std::exception& e) {
    failWrite(path, e.what());
  }
  // The line offsets are written as the OutputFile closes, which reports no error: the stream does.
  stream.close();
  if (!stream) failWrite(path, "write error (disk full?)");
}

void setExrThreads(unsigned threads) { Imf::setGlobalThreadCount(int(std::min(threads, 256u))); }

}  // namespace hfe::io::detail
