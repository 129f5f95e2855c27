#include "bench/method_registry.hpp"

#include "bench/oq_config.hpp"
#include "reference/reference_casters.hpp"

namespace oqbench {

std::vector<std::string> method_names() {
  std::vector<std::string> names = reference_caster_names();
  names.push_back("oq");
  return names;
}

std::unique_ptr<RayCaster> make_method(const std::string& name, const BenchConfig& config) {
  if (name == "oq") return make_oq_method(config.oq);
  return make_reference_caster(name, config.reference);
}

}  // namespace oqbench
