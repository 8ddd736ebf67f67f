// The samples in tiles, for the wide walk (WalkConfig::tiledSamples): tiles of 4x4 samples (16 values,
// row-major inside), 8x8 tiles to a super-tile of 32x32 samples in Morton order (x in the low bit), the
// super-tiles row-major. A float tile is one 64-byte line, a 16-bit one half of one (Morton pairs it with
// its right neighbour: 8x4 samples a line). A leaf of the wide tree (4x4 cells, 5x5 samples) is then its
// own tile plus the first column of the one to its right, the first row of the one below and the corner
// of the diagonal one: 4 lines (float) or 2-4 (16-bit), where row-major rows take 5 to 10 lines on 5
// pages. A float super-tile is one 4 KiB page. Tiles past the grid's edge repeat the edge's samples.
// Heights are the row-major ones copied: bit-identical.
#pragma once

#include "core/base.h"
#include "core/large_array.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>

namespace hfe::detail {

struct TileLayout {
  static constexpr uint32_t kTile = 4, kSuper = 32;  // samples a side
  uint32_t superX = 0, superY = 0;                   // super-tiles a side

  static TileLayout of(uint32_t nx, uint32_t ny) { return {(nx + kSuper - 1) / kSuper, (ny + kSuper - 1) / kSuper}; }
  size_t count() const { return size_t(superX) * superY * kSuper * kSuper; }
  // x's three bits spread to the even bits of six.
  static HFE_INLINE uint32_t spread3(uint32_t x) { return (x & 1u) | ((x & 2u) << 1) | ((x & 4u) << 2); }
  // The inverse: the even bits of six gathered to three.
  static HFE_INLINE uint32_t unspread3(uint32_t m) { return (m & 1u) | ((m >> 1) & 2u) | ((m >> 2) & 4u); }
  // Sample (i, j)'s place.
  HFE_INLINE size_t index(uint32_t i, uint32_t j) const {
    const size_t super = size_t(j >> 5) * superX + (i >> 5);
    const uint32_t tile = spread3((i >> 2) & 7u) | (spread3((j >> 2) & 7u) << 1);
    return (super << 10) | (tile << 4) | ((j & 3u) << 2) | (i & 3u);
  }
};

// The walk's view of tiled samples, float or 16-bit (decoded as FloatSamples and Uint16Samples decode).
struct TiledFloatSamples {
  const float* p;
  TileLayout layout;
  HFE_INLINE float at(uint32_t i, uint32_t j) const { return p[layout.index(i, j)]; }
  HFE_INLINE const float* tile(uint32_t i, uint32_t j) const { return p + layout.index(i, j); }
  HFE_INLINE void prefetch(uint32_t i, uint32_t j) const { __builtin_prefetch(tile(i, j)); }
  // The 4x4 tiles from sample (i, j), i and j multiples of 16: 16 consecutive tiles, 1 KiB.
  HFE_INLINE void prefetchBlock(uint32_t i, uint32_t j) const {
    const float* b = tile(i, j);
    for (int k = 0; k < 256; k += 16) __builtin_prefetch(b + k);
  }
};
struct TiledUint16Samples {
  const uint16_t* p;
  TileLayout layout;
  float offset, scale;
  HFE_INLINE float decode(uint16_t q) const { return offset + scale * float(q); }
  HFE_INLINE float at(uint32_t i, uint32_t j) const { return decode(p[layout.index(i, j)]); }
  HFE_INLINE const uint16_t* tile(uint32_t i, uint32_t j) const { return p + layout.index(i, j); }
  HFE_INLINE void prefetch(uint32_t i, uint32_t j) const { __builtin_prefetch(tile(i, j)); }
  // As TiledFloatSamples::prefetchBlock: 512 bytes.
  HFE_INLINE void prefetchBlock(uint32_t i, uint32_t j) const {
    const uint16_t* b = tile(i, j);
    for (int k = 0; k < 256; k += 32) __builtin_prefetch(b + k);
  }
};

template <class Samples>
constexpr bool kTiledSamples =
    std::is_same_v<Samples, TiledFloatSamples> || std::is_same_v<Samples, TiledUint16Samples>;

// The nx x ny row-major samples in tiles; the array is 64-byte aligned (every tile row a 16-byte load).
template <class T>
std::shared_ptr<T[]> tileSamples(const T* rowMajor, uint32_t nx, uint32_t ny, const TileLayout& layout) {
  const size_t n = layout.count();
  std::shared_ptr<T[]> out;
  if (n * sizeof(T) >= kHugePageBytes) {
    out = newLargeArray<T>(n);  // aligned to its huge pages
  } else {
    void* p = std::aligned_alloc(64, (n * sizeof(T) + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    out = std::shared_ptr<T[]>(static_cast<T*>(p), [](T* q) { std::free(q); });
  }
  // Written in order, a super-tile at a time, its tiles in Morton order: the source's rows are read 16
  // bytes at a time, 32 rows at once.
  T* o = out.get();
  for (uint32_t sy = 0; sy < layout.superY; ++sy)
    for (uint32_t sx = 0; sx < layout.superX; ++sx)
      for (uint32_t t = 0; t < 64; ++t) {
        const uint32_t i = sx * TileLayout::kSuper + 4 * TileLayout::unspread3(t),
                       j0 = sy * TileLayout::kSuper + 4 * TileLayout::unspread3(t >> 1);
        for (uint32_t r = 0; r < TileLayout::kTile; ++r, o += TileLayout::kTile) {
          const T* row = rowMajor + size_t(j0 + r < ny ? j0 + r : ny - 1) * nx;
          if (i + TileLayout::kTile <= nx) {
            std::memcpy(o, row + i, TileLayout::kTile * sizeof(T));
          } else {
            for (uint32_t c = 0; c < TileLayout::kTile; ++c) o[c] = row[i + c < nx ? i + c : nx - 1];
          }
        }
      }
  return out;
}

}  // namespace hfe::detail
