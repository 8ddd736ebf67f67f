#include "util/shared_data.h"

#include <cstdlib>

namespace hfe::util {

std::filesystem::path sharedDir(const std::string& given, const std::filesystem::path& configuredDefault) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("HFE_SHARED_DIR"); env && *env) return env;
  return configuredDefault;
}

}  // namespace hfe::util
