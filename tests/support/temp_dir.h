// A scratch folder per test, so that tests running in parallel (ctest -j) never share files.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace hfe::test {

// <tmp>/hfe_<prefix>_<pid>_<test name>, created; emptied first if asked.
inline std::filesystem::path testTempDir(const std::string& prefix, bool emptied = false) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("hfe_" + prefix + "_" + std::to_string(::getpid()) + "_" + info->name());
  if (emptied) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace hfe::test
