#include "reference/reference_casters.hpp"

#include "reference/embree_caster.hpp"
#include "reference/embree_device.hpp"
#include "reference/truth_caster.hpp"
#include "renderer/core/errors.hpp"

namespace oqbench {

std::vector<std::string> reference_caster_names() {
  return {"embree-single", "embree-packet4", "embree-packet8", "embree-packet16", "truth"};
}

std::unique_ptr<RayCaster> make_reference_caster(std::string_view name, const ReferenceOptions& options) {
  const bool robust = options.embree_robust;
  const std::string& isa = options.embree_isa;
  if (name == "embree-single") return std::make_unique<EmbreeCaster>(1, robust, isa);
  if (name == "embree-packet4") return std::make_unique<EmbreeCaster>(4, robust, isa);
  if (name == "embree-packet8") return std::make_unique<EmbreeCaster>(8, robust, isa);
  if (name == "embree-packet16") return std::make_unique<EmbreeCaster>(16, robust, isa);
  if (name == "truth") return std::make_unique<TruthCaster>(options.truth_bvh);
  std::string known;
  for (const auto& n : reference_caster_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown reference method '" + std::string(name) + "' (known: " + known + ")");
}

std::string embree_version() {
  const auto v = rtcGetDeviceProperty(embree_device(), RTC_DEVICE_PROPERTY_VERSION);  // e.g. 31305
  return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
}

}  // namespace oqbench
