#include "reference/embree_device.hpp"

#include "renderer/core/contains.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>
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

// What Embree 3's kernels of each ISA need of the CPU (its isa.h: SSE2 .. AVX512SKX).
bool cpu_has(std::string_view isa) {
  __builtin_cpu_init();
  if (isa == "sse2") return __builtin_cpu_supports("sse2");
  if (isa == "sse4.2") return __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
  if (isa == "avx") return cpu_has("sse4.2") && __builtin_cpu_supports("avx");
  if (isa == "avx2")
    return cpu_has("avx") && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
           __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  if (isa == "avx512")
    return cpu_has("avx2") && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  return false;
}

std::string known_names() {
  std::string s;
  for (const auto& n : embree_isa_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& embree_isa_names() {
  static const std::vector<std::string> names = {"auto", "sse2", "sse4.2", "avx", "avx2", "avx512"};
  return names;
}

bool is_embree_isa_name(std::string_view isa) { return contains(embree_isa_names(), isa); }

std::string cpu_embree_isa() {
  const auto& names = embree_isa_names();
  for (auto it = names.rbegin(); it != names.rend(); ++it)
    if (*it != "auto" && cpu_has(*it)) return *it;
  return "sse2";
}

std::string resolved_embree_isa(std::string_view isa) { return isa == "auto" ? cpu_embree_isa() : std::string(isa); }

bool cpu_supports_embree_isa(std::string_view isa) { return isa == "auto" || cpu_has(isa); }

RTCDevice embree_device(std::string_view isa) {
  if (!is_embree_isa_name(isa))
    throw InputError(fmt::format("unknown Embree ISA '{}' (known: {})", isa, known_names()));
  if (!cpu_supports_embree_isa(isa))
    throw InputError(
        fmt::format("Embree ISA '{}' is not supported by this CPU (it runs up to '{}')", isa, cpu_embree_isa()));
  static std::mutex mutex;
  static std::map<std::string, RTCDevice, std::less<>> devices;
  const std::lock_guard lock(mutex);
  if (auto it = devices.find(isa); it != devices.end()) return it->second;
  const std::string config = isa == "auto" ? std::string() : "isa=" + std::string(isa);
  RTCDevice d = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!d)
    throw std::runtime_error(fmt::format("Embree: cannot create a device ({}): {}", config.empty() ? "auto" : config,
                                         error_name(rtcGetDeviceError(nullptr))));
  rtcSetDeviceErrorFunction(d, on_error, nullptr);
  devices.emplace(std::string(isa), d);
  return d;
}

bool embree_native_width(RTCDevice device, int width) {
  switch (width) {
    case 1: return true;
    case 4: return rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED) != 0;
    case 8: return rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) != 0;
    case 16: return rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
    default: return false;
  }
}

int embree_kernel_width(RTCDevice device, int width) {
  for (int w : {16, 8, 4})
    if (w <= width && embree_native_width(device, w)) return w;
  return 1;
}

void check_embree(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e == RTC_ERROR_NONE) return;
  std::string msg = std::string("Embree: ") + what + ": " + error_name(e);
  if (!last_error.empty()) msg += " (" + last_error + ")";
  last_error.clear();
  throw std::runtime_error(msg);
}

}  // namespace oqbench
