#include "reference/gl_kernels/gl_kernels.hpp"

#include "renderer/core/contains.hpp"

#include <stdexcept>

namespace oqbench::gl_kernels {

std::vector<std::string> gl_kernel_names() { return {"gl-while-while", "gl-speculative-while-while"}; }

bool is_gl_kernel_name(std::string_view name) { return contains(gl_kernel_names(), name); }

std::unique_ptr<RayCaster> make_gl_kernel(std::string_view name, GlKernelOptions options) {
  if (!is_gl_kernel_name(name)) throw std::invalid_argument("unknown GL kernel '" + std::string(name) + "'");
  options.traversal = name == "gl-while-while" ? Traversal::while_while : Traversal::speculative_while_while;
  return std::make_unique<GlTraversalKernel>(options);
}

}  // namespace oqbench::gl_kernels
