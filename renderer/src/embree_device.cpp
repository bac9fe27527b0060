#include "geoloc/renderer/embree_device.h"

#include <embree3/rtcore.h>

#include <cstdio>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "none";
    case RTC_ERROR_UNKNOWN:
      return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised";
}

// Exceptions must not cross Embree's frames: report here, and let callers
// check rtcGetDeviceError() where an operation can fail.
void ErrorCallback(void* /*user*/, RTCError code, const char* message) {
  std::fprintf(stderr, "Embree error (%s): %s\n", ErrorName(code), message ? message : "");
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config) {
  device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!device_) {
    throw std::runtime_error(std::string("cannot create the Embree device: ") +
                             ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_, ErrorCallback, nullptr);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

std::string EmbreeDevice::Version() {
  return std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
         std::to_string(RTC_VERSION_PATCH);
}

}  // namespace geoloc::renderer
