#pragma once
// GL failures: errors reported by the driver, incomplete framebuffers, shader compile/link failures.
// These are programming or driver errors, not user input errors (those are oqbench::InputError).
#include "renderer/gl/gl.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace oqbench {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The name of a GL enum for messages: "GL_INVALID_OPERATION", "GL_FRAMEBUFFER_INCOMPLETE_..."; an
// unknown value comes back as hex ("0x1234").
std::string gl_enum_name(GLenum value);

// Checks glGetError() at a pass boundary (cheap enough for release builds): throws GlError
// "GL error GL_INVALID_VALUE after <what>" listing every pending error; no-op when there is none.
void gl_check(const char* what);

// Around one GL call that allocates storage (glNamedBufferData, glTextureStorage2D): while the
// scope lives, the KHR_debug callback of debug builds reports GL errors instead of aborting, so
// that gl_check_allocation can name what was being allocated. Not reentrant.
class GlAllocationScope {
 public:
  GlAllocationScope();
  ~GlAllocationScope();
  GlAllocationScope(const GlAllocationScope&) = delete;
  GlAllocationScope& operator=(const GlAllocationScope&) = delete;
};
// Whether a GlAllocationScope is open on this thread (for the KHR_debug callback).
bool gl_allocation_in_progress();

// After an allocating GL call: throws GlError "GL out of memory: cannot allocate <what> (<bytes>
// bytes; GPU memory held by oqbench: <pools>)" on GL_OUT_OF_MEMORY, or "GL error <names> while
// allocating <what>" on any other error; `what` names the buffer or texture.
void gl_check_allocation(const std::string& what, std::uint64_t bytes);

}  // namespace oqbench
