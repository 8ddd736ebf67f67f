// Arrays of many samples, asked for transparent huge pages (Linux madvise: a hint the kernel may ignore).
// On a VM the first touch of every 4 KiB page is a fault and a nested page walk: copying 16385^2 floats
// into a Heightfield took 7-9 s with small pages and 0.3-3 s with huge ones on the 2-core test VM, and
// building the geometry's block ranges 0.7-0.9 s against 0.27 s. Header-only: the core and hfembree_io
// both use it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hfe::detail {

constexpr size_t kHugePageBytes = size_t(2) << 20;

// Advises the whole huge pages within [p, p + bytes).
inline void adviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHugePageBytes - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

// n default-initialised elements (uninitialised for float and integers); from a whole number of huge
// pages, aligned to them, once the array fills one.
template <class T>
std::shared_ptr<T[]> newLargeArray(size_t n) {
  static_assert(std::is_trivial_v<T>, "the huge-page path neither constructs nor destroys elements");
  const size_t bytes = n * sizeof(T);
  if (bytes < kHugePageBytes) return std::shared_ptr<T[]>(new T[n]);
  const size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = std::aligned_alloc(kHugePageBytes, rounded);
  if (!p) throw std::bad_alloc();
  adviseHugePages(p, rounded);
  return std::shared_ptr<T[]>(static_cast<T*>(p), [](T* q) { std::free(q); });
}

}  // namespace hfe::detail
