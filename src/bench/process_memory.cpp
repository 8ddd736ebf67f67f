#include "bench/process_memory.h"

#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace hfe::bench {
namespace {

// The "key:   N kB" line of a /proc file, in bytes; -1 if absent.
int64_t procKiB(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream value(line.substr(key.size() + 1));
      int64_t kib = 0;
      if (value >> kib) return kib * 1024;
    }
  return -1;
}

}  // namespace

int64_t residentBytes() { return std::max<int64_t>(0, procKiB("/proc/self/status", "VmRSS")); }

int64_t peakResidentBytes() {
  if (const int64_t hwm = procKiB("/proc/self/status", "VmHWM"); hwm >= 0) return hwm;
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? int64_t(u.ru_maxrss) * 1024 : 0;  // ru_maxrss is in KiB on Linux
}

bool resetPeakResident() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return bool(clear);
}

int64_t availableBytes() { return std::max<int64_t>(0, procKiB("/proc/meminfo", "MemAvailable")); }

}  // namespace hfe::bench
