#include "reference/embree_device.hpp"

#include <stdexcept>

namespace oqbench {

namespace {

// Embree reports errors through this callback; the message is kept for check_embree().
thread_local std::string last_error;

void on_error(void*, RTCError, const char* message) { last_error = message ? message : "unknown error"; }

const char* error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "?";
}

}  // namespace

RTCDevice embree_device() {
  static const RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d)
      throw std::runtime_error(std::string("Embree: cannot create a device: ") +
                               error_name(rtcGetDeviceError(nullptr)));
    rtcSetDeviceErrorFunction(d, on_error, nullptr);
    return d;
  }();
  return device;
}

void check_embree(const char* what) {
  const RTCError e = rtcGetDeviceError(embree_device());
  if (e == RTC_ERROR_NONE) return;
  std::string msg = std::string("Embree: ") + what + ": " + error_name(e);
  if (!last_error.empty()) msg += " (" + last_error + ")";
  last_error.clear();
  throw std::runtime_error(msg);
}

}  // namespace oqbench
