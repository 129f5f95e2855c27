#pragma once
// Headless OpenGL 4.5 core contexts: EGL surfaceless (Mesa), the EGL device platform (how an NVIDIA
// GPU is reached without X) and OSMesa. Rendering goes to framebuffer objects; no backend has a
// usable default framebuffer. Single-threaded: one context current at a time on the calling thread.
#include "renderer/gl/gl_debug.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

// What run.json records about the context.
struct GlContextInfo {
  std::string backend;       // the backend that was used: "egl", "egl-device" or "osmesa"
  std::string device;        // egl-device: "device 0 of 2 (/dev/dri/renderD128)"; else empty
  std::string vendor;        // GL_VENDOR
  std::string renderer;      // GL_RENDERER
  std::string version;       // GL_VERSION
  std::string glsl_version;  // GL_SHADING_LANGUAGE_VERSION
  bool software = false;     // llvmpipe, softpipe or swrast
  bool debug = false;        // created as a debug context with the KHR_debug callback installed
  // GL_TIME_ELAPSED can be trusted (false on software renderers: llvmpipe's timer queries do not
  // measure the rendering; PassClock then times with glFinish and the CPU clock).
  bool timer_queries_trustworthy = false;
};

struct GlContextOptions {
  // "auto" (egl, then egl-device, then osmesa; a software egl context yields to the first
  // hardware EGL device if there is one), "egl", "egl-device" or "osmesa".
  std::string backend = "auto";
  // egl-device: which of the devices eglQueryDevicesEXT lists; -1: the first that is not Mesa's
  // software device.
  int device_index = 0;
  // Debug context + KHR_debug callback that aborts on GL errors; unset: gl_debug_build().
  std::optional<bool> debug;
};

// The context's facts as run.json's method descriptions give them: gl_backend, gl_device,
// gl_vendor, gl_renderer, gl_version, gl_glsl_version, gl_software, gl_debug.
std::map<std::string, std::string> gl_description(const GlContextInfo& info);

// The backend names accepted by GlContextOptions::backend (for config validation and messages).
const std::vector<std::string>& gl_backend_names();
bool is_gl_backend_name(std::string_view name);

class GlContext {
 public:
  // Creates the context and makes it current. Throws oqbench::InputError for an unknown backend name and
  // std::runtime_error "no usable OpenGL 4.5 core context: egl: ...; egl-device: ...; osmesa: ..."
  // (each tried backend and why it failed, EGL errors by name) when none works.
  explicit GlContext(const GlContextOptions& options = {});
  explicit GlContext(std::string_view backend);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const GlContextInfo& info() const { return info_; }

  // Makes this context current and points glad's GL functions at it (they are reloaded only when
  // another context was current). Call it again after working with another context.
  void make_current();
  bool is_current() const;

  class Backend;  // implemented per backend (egl_context.cpp, osmesa_context.cpp)

 private:
  std::unique_ptr<Backend> backend_;
  GlContextInfo info_;
};

}  // namespace oqbench
