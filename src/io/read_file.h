// Reading a whole file into memory, for the loaders that parse or unpack it there.
#pragma once

#include <string>

namespace hfe::io::detail {

// The file's bytes, or an hfe::Error naming it: "path: is a directory, not a file", "path: cannot open
// file", "path: cannot read file" or "path: read error".
std::string readFile(const std::string& path);

}  // namespace hfe::io::detail
