#pragma once
// KHR_debug output. In debug builds (NDEBUG undefined) every GlContext installs a synchronous
// callback: a GL error (GL_DEBUG_TYPE_ERROR) prints the driver's message and aborts in the call that
// caused it, so a debugger or the core dump shows the offending GL call. Other high-severity
// messages are printed to stderr; notifications are switched off.
namespace oqbench {

// Whether oq_gl itself was built without NDEBUG (decided in the library, so that code built with
// other flags gets the same default).
bool gl_debug_build();

// Installs the callback on the current context (GL_DEBUG_OUTPUT + GL_DEBUG_OUTPUT_SYNCHRONOUS).
// Returns false when the context lacks KHR_debug (GL 4.3+ always has it).
bool install_gl_debug_output();

}  // namespace oqbench
