// Embree's own allocations for a device, through rtcSetDeviceMemoryMonitorFunction.
#pragma once
#include <hfembree/embree.h>

#include <atomic>
#include <cstdint>

namespace hfe::util {

// Registers itself on the device; keeps the current and the peak byte count. It can also refuse
// allocations past a limit, which makes Embree fail with RTC_ERROR_OUT_OF_MEMORY instead of the
// process being killed, when a method does not fit (8192^2 triangle meshes).
class MemoryMonitor {
 public:
  explicit MemoryMonitor(RTCDevice device);
  ~MemoryMonitor();
  MemoryMonitor(const MemoryMonitor&) = delete;
  MemoryMonitor& operator=(const MemoryMonitor&) = delete;

  int64_t current() const { return current_.load(); }
  int64_t peak() const { return peak_.load(); }
  void resetPeak() { peak_.store(current_.load()); }
  void setLimit(int64_t bytes) { limit_.store(bytes); }  // 0: no limit
  bool refused() const { return refused_.load(); }
  void clearRefused() { refused_.store(false); }

 private:
  static bool callback(void* self, ssize_t bytes, bool post);
  RTCDevice device_;
  std::atomic<int64_t> current_{0}, peak_{0}, limit_{0};
  std::atomic<bool> refused_{false};
};

}  // namespace hfe::util
