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

ImageFile readExrFile(const std::string& path, const HeaderCheck& check) {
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
