// OSMesa backend: Mesa's off-screen library (llvmpipe), linked directly. Its context needs a colour
// buffer to become current; a 1x1 one suffices because all rendering goes to framebuffer objects.
#include "renderer/gl/gl_context_backend.hpp"

#include <GL/osmesa.h>

#include <array>
#include <cstdint>
#include <stdexcept>

namespace oqbench {
namespace {

GLADapiproc load_gl_function(void*, const char* name) {
  return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

class OsMesaBackend final : public GlContext::Backend {
 public:
  explicit OsMesaBackend(bool /*debug: OSMesa has no debug-context attribute; the KHR_debug
                                 callback is installed on the context all the same*/) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              4,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              5,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw std::runtime_error("OSMesaCreateContextAttribs(OpenGL 4.5 core) returned no context");
    try {
      make_current();
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }
  ~OsMesaBackend() override {
    if (OSMesaGetCurrentContext() == context_) release_current();
    OSMesaDestroyContext(context_);
  }

  std::string name() const override { return "osmesa"; }
  void make_current() override {
    if (!OSMesaMakeCurrent(context_, pixel_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  void release_current() override { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  GLADuserptrloadfunc gl_loader() const override { return load_gl_function; }

 private:
  OSMesaContext context_ = nullptr;
  std::array<std::uint8_t, 4> pixel_{};  // the 1x1 default framebuffer
};

}  // namespace

std::unique_ptr<GlContext::Backend> create_osmesa_backend(bool debug) { return std::make_unique<OsMesaBackend>(debug); }

}  // namespace oqbench
