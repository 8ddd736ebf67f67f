// File names the loaders, the writers and the tools dispatch on.
#pragma once
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace hfe::io {

// The extension with its dot, lower case: "x/Y.PNG" gives ".png".
inline std::string lowerExtension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

}  // namespace hfe::io
