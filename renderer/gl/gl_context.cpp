#include "renderer/gl/gl_context.hpp"

#include "renderer/core/errors.hpp"
#include "renderer/gl/gl_context_backend.hpp"
#include "renderer/gl/gl_debug.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace oqbench {
namespace {

// The one context current on this (single) thread and the loader glad's GL pointers came from.
GlContext::Backend* g_current = nullptr;
GLADuserptrloadfunc g_loaded_from = nullptr;

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

bool is_software_renderer(const std::string& renderer) {
  for (const char* marker : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"})
    if (renderer.find(marker) != std::string::npos) return true;
  return false;
}

// Points glad at `backend`'s GL entry points (only when they came from another loader) and checks
// that they describe a 4.5 core context.
void load_gl(GlContext::Backend& backend) {
  if (g_loaded_from == backend.gl_loader()) return;
  g_loaded_from = nullptr;
  const int version = gladLoadGLUserPtr(backend.gl_loader(), backend.gl_loader_data());
  if (version == 0) throw std::runtime_error("gladLoadGL found no OpenGL functions");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
    throw std::runtime_error(fmt::format("context is OpenGL {}.{} (\"{}\"), 4.5 core needed",
                                         GLAD_VERSION_MAJOR(version), GLAD_VERSION_MINOR(version),
                                         gl_string(GL_VERSION)));
  g_loaded_from = backend.gl_loader();
}

// Makes `backend` current, first releasing a context of another backend (EGL and OSMesa keep
// separate notions of "current").
void activate(GlContext::Backend& backend) {
  if (g_current && g_current != &backend) g_current->release_current();
  g_current = nullptr;
  backend.make_current();
  g_current = &backend;
  load_gl(backend);
}

void release_any_current() {
  if (g_current) g_current->release_current();
  g_current = nullptr;
}

GlContextInfo read_info(const GlContext::Backend& backend) {
  GlContextInfo info;
  info.backend = backend.name();
  info.device = backend.device();
  info.vendor = gl_string(GL_VENDOR);
  info.renderer = gl_string(GL_RENDERER);
  info.version = gl_string(GL_VERSION);
  info.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
  info.software = is_software_renderer(info.renderer);
  GLint timer_bits = 0;
  glGetQueryiv(GL_TIME_ELAPSED, GL_QUERY_COUNTER_BITS, &timer_bits);
  info.timer_queries_trustworthy = !info.software && timer_bits > 0;
  return info;
}

// Creates backend `name`, makes it current and reads its description. On failure nothing of it is
// left current (the backend's destructor releases its context).
std::unique_ptr<GlContext::Backend> open_backend(const std::string& name, const GlContextOptions& options,
                                                 GlContextInfo& info, int device_index) {
  release_any_current();
  const bool debug = options.debug.value_or(gl_debug_build());
  std::unique_ptr<GlContext::Backend> backend;
  if (name == "egl") {
    backend = create_egl_surfaceless_backend(debug);
  } else if (name == "egl-device") {
    backend = create_egl_device_backend(device_index, debug);
  } else {
    backend = create_osmesa_backend(debug);
  }
  try {
    activate(*backend);
    info = read_info(*backend);
    if (debug) info.debug = install_gl_debug_output();
  } catch (...) {
    if (g_current == backend.get()) g_current = nullptr;
    throw;
  }
  return backend;
}

}  // namespace

std::map<std::string, std::string> gl_description(const GlContextInfo& i) {
  return {{"gl_backend", i.backend},
          {"gl_device", i.device},
          {"gl_vendor", i.vendor},
          {"gl_renderer", i.renderer},
          {"gl_version", i.version},
          {"gl_glsl_version", i.glsl_version},
          {"gl_software", i.software ? "true" : "false"},
          {"gl_debug", i.debug ? "true" : "false"}};
}

const std::vector<std::string>& gl_backend_names() {
  static const std::vector<std::string> names = {"auto", "egl", "egl-device", "osmesa"};
  return names;
}

bool is_gl_backend_name(std::string_view name) {
  const auto& names = gl_backend_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

GlContext::GlContext(std::string_view backend) : GlContext(GlContextOptions{std::string(backend)}) {}

GlContext::GlContext(const GlContextOptions& options) {
  if (!is_gl_backend_name(options.backend))
    throw InputError(
        fmt::format("unknown GL backend '{}' (expected auto, egl, egl-device or osmesa)", options.backend));
  const std::vector<std::string> order = options.backend == "auto"
                                             ? std::vector<std::string>{"egl", "egl-device", "osmesa"}
                                             : std::vector<std::string>{options.backend};
  std::vector<std::string> failures;
  for (const std::string& name : order) {
    try {
      backend_ = open_backend(name, options, info_, options.device_index);
    } catch (const std::exception& e) {
      failures.push_back(fmt::format("{}: {}", name, e.what()));
      continue;
    }
    // "auto": a software surfaceless context (Mesa's llvmpipe, e.g. on an NVIDIA machine that also
    // has Mesa installed) yields to the first hardware EGL device when there is one.
    if (options.backend == "auto" && name == "egl" && info_.software) {
      try {
        GlContextInfo device_info;
        std::unique_ptr<Backend> device = open_backend("egl-device", options, device_info, kFirstHardwareDevice);
        if (!device_info.software) {
          backend_ = std::move(device);  // the software context goes
          info_ = std::move(device_info);
        } else {
          activate(*backend_);  // before `device` goes, so that it is not current then
        }
      } catch (const std::exception&) {
        // No usable device: stay with the software context.
      }
      activate(*backend_);
    }
    return;
  }
  std::string message = "no usable OpenGL 4.5 core context: ";
  for (std::size_t i = 0; i < failures.size(); ++i) message += (i ? "; " : "") + failures[i];
  throw std::runtime_error(message);
}

GlContext::~GlContext() {
  if (!backend_) return;
  if (g_current == backend_.get()) {
    backend_->release_current();
    g_current = nullptr;
  }
  backend_.reset();
}

void GlContext::make_current() { activate(*backend_); }

bool GlContext::is_current() const { return backend_ && g_current == backend_.get(); }

}  // namespace oqbench
