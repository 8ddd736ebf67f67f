// What the fuzz targets share: a scratch folder of this process (files the loaders read by path), and a
// reader that turns the fuzzer's bytes into numbers, any bit pattern a float can have included. The
// targets build two ways: under libFuzzer (clang, HFE_BUILD_FUZZERS) and, for the ordinary suite, with
// replay_main.cpp, which runs every file of the corpus folders it is given through the same entry point.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace hfe::fuzz {

// A folder of this process's own, made on first use; the targets overwrite its files on every input.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("hfembree-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes the bytes to scratchDir()/name (a sub-folder made if needed) and returns the path.
inline std::string writeScratch(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratchDir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p.string();
}

// The input read front to back; past its end every read gives zeros.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t remaining() const { return size_ - pos_; }
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  template <class T>
  T raw() {
    unsigned char b[sizeof(T)] = {};
    for (size_t k = 0; k < sizeof(T); ++k) b[k] = byte();
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  // A float: one of a few chosen values (0, ±1, the grid's own scale, extremes) for a selector byte below
  // 64, else the next four bytes as they are (NaN, ±inf and denormals included).
  float number() {
    static constexpr float kChosen[] = {0.0f,  1.0f,   -1.0f,           0.5f,   2.0f,           1e-3f, 1e3f,  1e-30f,
                                        1e30f, -1e30f, 1.17549435e-38f, 1e-45f, 3.40282347e38f, 1e6f,  -0.0f, 0.1f};
    const uint8_t s = byte();
    if (s < 64) return kChosen[s % std::size(kChosen)];
    return raw<float>();
  }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

}  // namespace hfe::fuzz
