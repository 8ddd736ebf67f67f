#include "io/read_file.h"

#include <hfembree/hfembree.h>

#include <filesystem>
#include <fstream>

namespace hfe::io::detail {

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path + ": cannot read file");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw Error(path + ": read error");
  return bytes;
}

}  // namespace hfe::io::detail
