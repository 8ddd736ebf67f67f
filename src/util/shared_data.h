// Where the tools and the tests find ../shared, the public data the project never commits.
#pragma once
#include <filesystem>
#include <string>

namespace hfe::util {

// The folder given (an option), else HFE_SHARED_DIR from the environment, else configuredDefault (the
// build's HFE_SHARED_DIR).
std::filesystem::path sharedDir(const std::string& given, const std::filesystem::path& configuredDefault);

}  // namespace hfe::util
