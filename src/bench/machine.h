// The machine a benchmark ran on, written next to every set of figures.
#pragma once
#include <hfembree/embree.h>

#include <string>

namespace hfe::bench {

struct Machine {
  std::string cpuModel;  // /proc/cpuinfo "model name"
  int cores = 0;         // hardware threads the process may use
  std::string memory;    // /proc/meminfo MemTotal, in GiB
  std::string os;        // uname: system, release
  std::string compiler;
  std::string embreeVersion;  // the library's at run time (and the header's, if they differ)
  std::string date;           // UTC, ISO 8601
  std::string loadAverage;    // /proc/loadavg's 1, 5 and 15 minute figures when described: other work
                              // on the machine slows every figure down
};

Machine describeMachine(RTCDevice device);

}  // namespace hfe::bench
