#include "bench/method_registry.hpp"

#include "bench/oq_config.hpp"
#include "reference/gl_kernels/gl_kernels.hpp"
#include "reference/reference_casters.hpp"

namespace oqbench {

namespace {
// The kernels run on the OQ method's GL device ([gl]) over the same binned-SAH builder.
gl_kernels::GlKernelOptions gl_kernel_options(const BenchConfig& config) {
  gl_kernels::GlKernelOptions o;
  const ReferenceOptions& r = config.reference;
  o.bvh.max_leaf_triangles = r.gl_max_leaf_triangles > 0 ? r.gl_max_leaf_triangles : config.oq.max_leaf_triangles;
  o.bvh.bins = config.oq.bvh_bins;
  o.count_work = r.gl_count_work;
  o.context.backend = config.oq.gl_backend;
  o.context.device_index = config.oq.gl_device;
  o.context.debug = config.oq.gl_debug;
  return o;
}
}  // namespace

std::vector<std::string> method_names() {
  std::vector<std::string> names = reference_caster_names();
  for (const std::string& n : gl_kernels::gl_kernel_names()) names.push_back(n);
  names.push_back("oq");
  return names;
}

std::unique_ptr<RayCaster> make_method(const std::string& name, const BenchConfig& config) {
  if (name == "oq") return make_oq_method(config.oq);
  if (gl_kernels::is_gl_kernel_name(name)) return gl_kernels::make_gl_kernel(name, gl_kernel_options(config));
  return make_reference_caster(name, config.reference);
}

}  // namespace oqbench
