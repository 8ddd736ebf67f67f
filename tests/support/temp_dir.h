// A scratch folder per test, so that tests running in parallel (ctest -j) never share files.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace hfe::test {

// <tmp>/hfe_<prefix>_<pid>_<test name>, created; emptied first if asked. Called from SetUpTestSuite,
// where no test is running yet, the suite's name stands for the test's.
inline std::filesystem::path testTempDir(const std::string& prefix, bool emptied = false) {
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  const std::string name =
      unit.current_test_info() ? unit.current_test_info()->name() : unit.current_test_suite()->name();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hfe_" + prefix + "_" + std::to_string(::getpid()) + "_" + name);
  if (emptied) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace hfe::test
