#include "bench/machine.h"

#include <fmt/format.h>

#include <sys/utsname.h>

#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

namespace hfe::bench {
namespace {

// The value after "key<spaces>:" on the first line of a /proc file that starts with key.
std::string procField(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      const size_t start = line.find_first_not_of(" \t", colon + 1);
      return start == std::string::npos ? "" : line.substr(start);
    }
  return "unknown";
}

}  // namespace

Machine describeMachine(RTCDevice device) {
  Machine m;
  m.cpuModel = procField("/proc/cpuinfo", "model name");
  m.cores = int(std::thread::hardware_concurrency());
  std::istringstream kb(procField("/proc/meminfo", "MemTotal"));
  double kib = 0;
  if (kb >> kib) {
    m.memory = fmt::format("{:.3g} GiB", kib / (1024.0 * 1024.0));
  }
  if (utsname u; uname(&u) == 0) m.os = std::string(u.sysname) + " " + u.release;
#if defined(__clang__)
  m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  m.compiler = "g++ " __VERSION__;
#else
  m.compiler = "unknown";
#endif
  const ssize_t v = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION);
  m.embreeVersion = std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
  if (m.embreeVersion != RTC_VERSION_STRING) m.embreeVersion += " (headers " RTC_VERSION_STRING ")";
  if (std::ifstream load("/proc/loadavg"); load) {
    std::string one, five, fifteen;
    load >> one >> five >> fifteen;
    m.loadAverage = one + " " + five + " " + fifteen;
  }
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  m.date = date;
  return m;
}

}  // namespace hfe::bench
