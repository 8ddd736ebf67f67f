// The message of the hfe::Error a call throws, for tests of bad input.
#pragma once
#include <gtest/gtest.h>
#include <hfembree/hfembree.h>

#include <exception>
#include <string>

namespace hfe::test {
// The message of the hfe::Error that f throws; a test failure, and "", if it throws nothing or another type.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const hfe::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-hfe::Error: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}
}  // namespace hfe::test
