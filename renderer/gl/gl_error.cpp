#include "renderer/gl/gl_error.hpp"

#include "renderer/gl/gpu_memory.hpp"

#include <fmt/format.h>

namespace oqbench {

std::string gl_enum_name(GLenum value) {
  switch (value) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_CONTEXT_LOST: return "GL_CONTEXT_LOST";
    case GL_FRAMEBUFFER_COMPLETE: return "GL_FRAMEBUFFER_COMPLETE";
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
    case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
    default: return fmt::format("0x{:04X}", value);
  }
}

void gl_check(const char* what) {
  std::string errors;
  // A lost context can report errors forever: stop after a few.
  for (int i = 0; i < 8; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!errors.empty()) errors += ", ";
    errors += gl_enum_name(e);
  }
  if (!errors.empty()) throw GlError(fmt::format("GL error {} after {}", errors, what));
}

namespace {
thread_local bool allocating = false;
}

GlAllocationScope::GlAllocationScope() { allocating = true; }
GlAllocationScope::~GlAllocationScope() { allocating = false; }
bool gl_allocation_in_progress() { return allocating; }

void gl_check_allocation(const std::string& what, std::uint64_t bytes) {
  bool out_of_memory = false;
  std::string others;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    if (e == GL_OUT_OF_MEMORY)
      out_of_memory = true;
    else
      others += (others.empty() ? "" : ", ") + gl_enum_name(e);
  }
  if (out_of_memory) {
    const GpuBytes t = gpu_bytes();
    std::string held;
    for (std::size_t p = 0; p < kGpuPools; ++p)
      if (t.live[p])
        held += fmt::format("{}{} {:.1f} MiB", held.empty() ? "" : ", ", gpu_pool_name(GpuPool(p)),
                            double(t.live[p]) / double(1 << 20));
    throw GlError(
        fmt::format("GL out of memory: cannot allocate {} ({} bytes, {:.1f} MiB; GPU memory held by oqbench: "
                    "{:.1f} MiB{}{}); lower render.width and render.height or the scene's size",
                    what, bytes, double(bytes) / double(1 << 20), double(t.total) / double(1 << 20),
                    held.empty() ? "" : ": ", held));
  }
  if (!others.empty()) throw GlError(fmt::format("GL error {} while allocating {}", others, what));
}

}  // namespace oqbench
