// Embree's error codes by name, for messages.
#pragma once
#include <hfembree/embree.h>

#include <string>

namespace hfe::util {

// "out of memory" and so on; "error N" for a code Embree 3 does not define.
std::string embreeErrorName(RTCError e);

}  // namespace hfe::util
