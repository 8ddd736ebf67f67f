// The process's own memory, from /proc/self/status and /proc/meminfo: what hf_bench reports as the peak
// per terrain and checks a method's estimate against before building it.
#pragma once
#include <cstdint>

namespace hfe::bench {

// Resident set size now (VmRSS), in bytes; 0 if it cannot be read.
int64_t residentBytes();
// The highest resident set size since the last resetPeakResident() (VmHWM), or since the start of the
// process if that failed; in bytes.
int64_t peakResidentBytes();
// Starts a new peak (writes 5 to /proc/self/clear_refs). False if the kernel refuses: the peak then
// counts from the start of the process.
bool resetPeakResident();
// Memory the system could still give without swapping (MemAvailable), in bytes; 0 if unknown.
int64_t availableBytes();

}  // namespace hfe::bench
