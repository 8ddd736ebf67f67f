#include "util/memory_monitor.h"

namespace hfe::util {

MemoryMonitor::MemoryMonitor(RTCDevice device) : device_(device) {
  rtcSetDeviceMemoryMonitorFunction(device_, &MemoryMonitor::callback, this);
}

MemoryMonitor::~MemoryMonitor() { rtcSetDeviceMemoryMonitorFunction(device_, nullptr, nullptr); }

bool MemoryMonitor::callback(void* self, ssize_t bytes, bool post) {
  auto* m = static_cast<MemoryMonitor*>(self);
  const int64_t limit = m->limit_.load();
  if (bytes > 0 && !post && limit > 0 && m->current_.load() + bytes > limit) {
    // Called before the allocation: refusing it means it never happens, so it is not counted.
    m->refused_.store(true);
    return false;
  }
  const int64_t now = m->current_.fetch_add(bytes) + bytes;
  for (int64_t p = m->peak_.load(); now > p && !m->peak_.compare_exchange_weak(p, now);) {
  }
  return true;
}

}  // namespace hfe::util
