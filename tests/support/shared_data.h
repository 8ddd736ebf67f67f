// Where the tests find ../shared (public data the project never commits).
#pragma once
#include "util/shared_data.h"

#include <filesystem>
#include <string>

namespace hfe::test {
// HFE_SHARED_DIR in the environment wins over the path configured at build time.
inline std::filesystem::path sharedDir() { return util::sharedDir("", HFE_SHARED_DIR_DEFAULT); }
// The path of a file under shared/, or empty when it is absent.
inline std::filesystem::path sharedFile(const std::string& relative) {
  const auto p = sharedDir() / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}
}  // namespace hfe::test

// Skips the current test, with the path it looked for, when a shared file is absent.
#define HFE_REQUIRE_SHARED(var, relative)                                                    \
  const std::filesystem::path var = ::hfe::test::sharedFile(relative);                       \
  if (var.empty())                                                                           \
  GTEST_SKIP() << "shared data absent: " << (::hfe::test::sharedDir() / (relative)).string() \
               << " (set HFE_SHARED_DIR or -DHFE_SHARED_DIR to the shared/ folder)"
