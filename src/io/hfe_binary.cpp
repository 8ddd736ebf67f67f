// hfembree's binary grid, .hfe: a 64-byte little-endian header and the samples in the grid's own order,
// read with one fread into the grid (layout in io.h).
#include <hfembree/io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "io/float_text.h"
#include "io/raster_grid.h"

namespace hfe::io {

namespace {

constexpr char kMagic[8] = {'H', 'F', 'E', 'G', 'R', 'I', 'D', '\0'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kFloat32 = 1, kUint16 = 2;
constexpr size_t kHeaderBytes = 64;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

bool hostIsLittleEndian() {
  const uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// Byte order swaps of n elements of size bytes, in place (only on a big-endian host).
void swapBytes(void* data, size_t n, size_t size) {
  auto* p = static_cast<unsigned char*>(data);
  for (size_t k = 0; k < n; ++k, p += size) std::reverse(p, p + size);
}

uint32_t getU32(const unsigned char* b) {
  return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
}
uint64_t getU64(const unsigned char* b) { return uint64_t(getU32(b)) | uint64_t(getU32(b + 4)) << 32; }
float getF32(const unsigned char* b) {
  const uint32_t bits = getU32(b);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}
void putU32(unsigned char* b, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[k] = static_cast<unsigned char>(v >> (8 * k));
}
void putU64(unsigned char* b, uint64_t v) {
  putU32(b, uint32_t(v));
  putU32(b + 4, uint32_t(v >> 32));
}
void putF32(unsigned char* b, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  putU32(b, bits);
}

std::string sampleAt(size_t k, uint32_t nx) { return "i=" + std::to_string(k % nx) + ", j=" + std::to_string(k / nx); }

void checkPlacement(const std::string& path, const Placement& p) {
  if (!(std::isfinite(p.x0) && std::isfinite(p.y0) && std::isfinite(p.dx) && std::isfinite(p.dy) && p.dx > 0 &&
        p.dy > 0))
    throw Error(path + ": placement x0 " + detail::floatText(p.x0) + ", y0 " + detail::floatText(p.y0) + ", dx " +
                detail::floatText(p.dx) + ", dy " + detail::floatText(p.dy) + " is not finite with positive spacings");
}

void checkQuantization(const std::string& path, const Quantization& q) {
  // The core's condition (hfembree.h): offset + scale * 65535 finite, scale > 0.
  if (!(std::isfinite(q.offset) && std::isfinite(q.scale) && q.scale > 0 &&
        std::isfinite(q.offset + q.scale * 65535.0f)))
    throw Error(path + ": 16-bit quantization offset " + detail::floatText(q.offset) + ", scale " +
                detail::floatText(q.scale) + " is not finite with a positive scale (offset + scale * 65535 finite)");
}

// Reads n little-endian elements of size bytes straight into data, 64 MiB a call.
bool readAll(std::FILE* f, void* data, size_t n, size_t size) {
  auto* p = static_cast<unsigned char*>(data);
  const size_t chunk = size_t(64) << 20;
  for (size_t left = n * size; left > 0;) {
    const size_t part = std::min(left, chunk);
    if (std::fread(p, 1, part, f) != part) return false;
    p += part, left -= part;
  }
  if (!hostIsLittleEndian()) swapBytes(data, n, size);
  return true;
}

bool writeAll(std::FILE* f, const void* data, size_t n, size_t size) {
  if (hostIsLittleEndian()) return std::fwrite(data, size, n, f) == n;
  std::vector<unsigned char> buf;
  const auto* p = static_cast<const unsigned char*>(data);
  const size_t chunk = size_t(1) << 16;
  for (size_t k = 0; k < n; k += chunk) {
    const size_t m = std::min(chunk, n - k);
    buf.assign(p + k * size, p + (k + m) * size);
    swapBytes(buf.data(), m, size);
    if (std::fwrite(buf.data(), size, m, f) != m) return false;
  }
  return true;
}

}  // namespace

HeightGrid loadHfe(const std::string& path, const RasterOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a file");
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw Error(path + ": cannot open file");
  const uint64_t fileBytes = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read file");
  unsigned char h[kHeaderBytes];
  if (fileBytes < kHeaderBytes || std::fread(h, 1, kHeaderBytes, f.get()) != kHeaderBytes)
    throw Error(path + ": " + std::to_string(fileBytes) + " bytes, shorter than an .hfe header (" +
                std::to_string(kHeaderBytes) + ")");
  if (std::memcmp(h, kMagic, sizeof kMagic) != 0) throw Error(path + ": not an .hfe file (no \"HFEGRID\" magic)");
  const uint32_t version = getU32(h + 8), type = getU32(h + 12);
  if (version != kVersion)
    throw Error(path + ": .hfe version " + std::to_string(version) + " is not supported (this reader knows " +
                std::to_string(kVersion) + ")");
  if (type != kFloat32 && type != kUint16)
    throw Error(path + ": unknown sample type " + std::to_string(type) + " (1 = float32, 2 = uint16)");
  HeightGrid grid;
  grid.nx = getU32(h + 16);
  grid.ny = getU32(h + 20);
  detail::checkRasterSize(path, grid.nx, grid.ny);
  const uint64_t recorded = getU64(h + 24);
  grid.placement = {getF32(h + 32), getF32(h + 36), getF32(h + 40), getF32(h + 44)};
  const Quantization q{getF32(h + 48), getF32(h + 52)};
  for (size_t k = 56; k < kHeaderBytes; ++k)
    if (h[k]) throw Error(path + ": reserved header bytes are not zero (a newer or damaged file)");
  const size_t n = size_t(grid.nx) * grid.ny, sampleBytes = type == kFloat32 ? 4 : 2;
  const uint64_t expected = kHeaderBytes + uint64_t(n) * sampleBytes;
  if (recorded != expected)
    throw Error(path + ": the header records " + std::to_string(recorded) + " bytes, but " + std::to_string(grid.nx) +
                "x" + std::to_string(grid.ny) + (type == kFloat32 ? " float32" : " uint16") + " samples take " +
                std::to_string(expected));
  if (fileBytes != expected)
    throw Error(path + ": " + std::to_string(fileBytes) + " bytes, but its header says " + std::to_string(expected) +
                (fileBytes < expected ? " (truncated)" : " (trailing bytes)"));
  checkPlacement(path, grid.placement);

  if (type == kFloat32) {
    if (q.offset != 0 || q.scale != 1) throw Error(path + ": a float32 file must record offset 0 and scale 1");
    detail::resizeSamples(grid.heights, n);
    if (!readAll(f.get(), grid.heights.data(), n, 4)) throw Error(path + ": read error");
    const auto bad = std::find_if(grid.heights.begin(), grid.heights.end(), [](float v) { return !std::isfinite(v); });
    if (bad != grid.heights.end())
      throw Error(path + ": the height at " + sampleAt(size_t(bad - grid.heights.begin()), grid.nx) + " is " +
                  (std::isnan(*bad) ? "NaN" : "infinite"));
    return grid;
  }
  checkQuantization(path, q);
  grid.quantization = q;
  detail::resizeSamples(grid.samples16, n);
  if (!readAll(f.get(), grid.samples16.data(), n, 2)) throw Error(path + ": read error");
  if (options.floatHeights) {
    detail::resizeSamples(grid.heights, n);
    for (size_t k = 0; k < n; ++k) grid.heights[k] = q.offset + q.scale * float(grid.samples16[k]);
  }
  return grid;
}

void writeHfe(const std::string& path, const HeightGrid& grid) {
  const size_t n = size_t(grid.nx) * grid.ny;
  const bool is16 = grid.is16Bit();
  if (grid.nx < 2 || grid.ny < 2 || (is16 ? grid.samples16.size() : grid.heights.size()) != n ||
      (is16 && !grid.heights.empty() && grid.heights.size() != n))
    throw Error(path + ": cannot write a " + std::to_string(grid.nx) + "x" + std::to_string(grid.ny) + " grid of " +
                std::to_string(is16 ? grid.samples16.size() : grid.heights.size()) + " samples");
  detail::checkRasterSize(path, grid.nx, grid.ny);
  checkPlacement(path, grid.placement);
  if (is16) {
    checkQuantization(path, grid.quantization);
  } else {
    const auto bad = std::find_if(grid.heights.begin(), grid.heights.end(), [](float v) { return !std::isfinite(v); });
    if (bad != grid.heights.end())
      throw Error(path + ": height at " + sampleAt(size_t(bad - grid.heights.begin()), grid.nx) + " is not finite");
  }
  unsigned char h[kHeaderBytes] = {};
  std::memcpy(h, kMagic, sizeof kMagic);
  putU32(h + 8, kVersion);
  putU32(h + 12, is16 ? kUint16 : kFloat32);
  putU32(h + 16, grid.nx);
  putU32(h + 20, grid.ny);
  putU64(h + 24, kHeaderBytes + uint64_t(n) * (is16 ? 2 : 4));
  putF32(h + 32, grid.placement.x0);
  putF32(h + 36, grid.placement.y0);
  putF32(h + 40, grid.placement.dx);
  putF32(h + 44, grid.placement.dy);
  putF32(h + 48, is16 ? grid.quantization.offset : 0.0f);
  putF32(h + 52, is16 ? grid.quantization.scale : 1.0f);

  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw Error(path + ": cannot create file");
  bool ok = std::fwrite(h, 1, kHeaderBytes, f.get()) == kHeaderBytes;
  ok = ok && (is16 ? writeAll(f.get(), grid.samples16.data(), n, 2) : writeAll(f.get(), grid.heights.data(), n, 4));
  ok = std::fclose(f.release()) == 0 && ok;
  if (!ok) {
    std::remove(path.c_str());  // no partial file left behind
    throw Error(path + ": write error");
  }
}

}  // namespace hfe::io
