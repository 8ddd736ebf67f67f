// splitmix64: the project's one seeded generator. Its stream is the same on every platform and standard
// library, so seeded rays, pixel jitter and terrains are reproducible everywhere.
#pragma once
#include <cstdint>

namespace hfe::util {

// The splitmix64 finaliser: a fast, well-mixed 64-bit hash of z.
constexpr uint64_t splitMix64Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The generator's increment (the golden ratio in 64 bits), also a good multiplier for seeding.
constexpr uint64_t kSplitMix64Gamma = 0x9e3779b97f4a7c15ull;

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() { return splitMix64Mix(state_ += kSplitMix64Gamma); }
  // [0, 1) from the top 53 bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  // [0, 1) from the top 24 bits.
  float uniformFloat() { return float(next() >> 40) * 0x1.0p-24f; }

 private:
  uint64_t state_;
};

}  // namespace hfe::util
