// An Embree device for the tests that records every error Embree reports, and the fixture that fails a
// test on any of them.
#pragma once
#include <gtest/gtest.h>
#include <hfembree/embree.h>

#include <string>
#include <vector>

namespace hfe::test {

// An Embree device that records every error it reports.
class Device {
 public:
  Device();
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  RTCDevice get() const { return device_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  static void onError(void* self, RTCError code, const char* message);
  RTCDevice device_;
  std::vector<std::string> errors_;
};

// A test fixture with its own Device; each error Embree reported during the test fails it.
class DeviceTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& e : device_.errors()) ADD_FAILURE() << e;
  }
  Device device_;
};

}  // namespace hfe::test
