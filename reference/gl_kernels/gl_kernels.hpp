#pragma once
// The GL traversal kernels by name: "gl-while-while" and "gl-speculative-while-while"
// (GlTraversalKernel).
#include "reference/gl_kernels/gl_traversal_kernel.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench::gl_kernels {

std::vector<std::string> gl_kernel_names();
bool is_gl_kernel_name(std::string_view name);
// The kernel `name` (one of gl_kernel_names(); std::invalid_argument otherwise) with `options`,
// whose traversal it sets.
std::unique_ptr<RayCaster> make_gl_kernel(std::string_view name, GlKernelOptions options);

}  // namespace oqbench::gl_kernels
