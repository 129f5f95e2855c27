#include "renderer/gl/gl_debug.hpp"

#include "renderer/gl/gl.hpp"
#include "renderer/gl/gl_error.hpp"

#include <cstdio>
#include <cstdlib>

namespace oqbench {
namespace {

const char* source_name(GLenum source) {
  switch (source) {
    case GL_DEBUG_SOURCE_API: return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM: return "window system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER: return "shader compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY: return "third party";
    case GL_DEBUG_SOURCE_APPLICATION: return "application";
    default: return "other";
  }
}

// Aborting (rather than throwing) because the callback runs inside the driver: unwinding through
// driver frames is undefined and would leave its locks and state half-updated. The synchronous
// mode keeps the failing GL call on the stack for the debugger / core dump.
void GLAD_API_PTR on_debug_message(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                                   const GLchar* message, const void*) {
  const int n = length < 0 ? -1 : static_cast<int>(length);
  // Mesa also reports compile failures as errors of the shader compiler; those are not failed GL
  // calls and reach the caller as GlError from GlShaderProgram, with the shader's name.
  if (type == GL_DEBUG_TYPE_ERROR && source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
  // Inside an allocation the error reaches the caller by name (gl_check_allocation).
  if (type == GL_DEBUG_TYPE_ERROR && gl_allocation_in_progress()) return;
  if (type == GL_DEBUG_TYPE_ERROR) {
    std::fprintf(stderr, "GL error (KHR_debug, %s, id %u): %.*s\n", source_name(source), id, n < 0 ? 4096 : n, message);
    std::fflush(stderr);
    std::abort();
  }
  if (severity == GL_DEBUG_SEVERITY_HIGH) {
    std::fprintf(stderr, "GL warning (KHR_debug, %s, id %u): %.*s\n", source_name(source), id, n < 0 ? 4096 : n,
                 message);
  }
}

}  // namespace

bool gl_debug_build() {
#ifdef NDEBUG
  return false;
#else
  return true;
#endif
}

bool install_gl_debug_output() {
  if (!GLAD_GL_KHR_debug && !GLAD_GL_VERSION_4_3) return false;
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(on_debug_message, nullptr);
  // Notifications (buffer placement hints and the like) are noise here.
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr, GL_FALSE);
  return true;
}

}  // namespace oqbench
