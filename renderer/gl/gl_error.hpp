#pragma once
// GL failures: errors reported by the driver, incomplete framebuffers, shader compile/link failures.
// These are programming or driver errors, not user input errors (those are oqbench::InputError).
#include "renderer/gl/gl.hpp"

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

}  // namespace oqbench
