#pragma once
// Internal to renderer/gl: what GlContext needs from each windowing-system backend.
#include "renderer/gl/gl_context.hpp"

#include <glad/gl.h>

#include <memory>
#include <string>

namespace oqbench {

class GlContext::Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual std::string device() const { return {}; }
  // Makes the context current on this thread / makes no context of this backend current.
  virtual void make_current() = 0;
  virtual void release_current() = 0;
  // The function that resolves GL entry points for this backend (context-independent pointers,
  // so every context of one backend can share one load of glad's GL functions).
  virtual GLADuserptrloadfunc gl_loader() const = 0;
  virtual void* gl_loader_data() const { return nullptr; }
};

// Each creates a GL 4.5 core context (a debug context when `debug`) and makes it current; on
// failure they throw std::runtime_error with the reason only (GlContext adds the backend's name).
std::unique_ptr<GlContext::Backend> create_egl_surfaceless_backend(bool debug);
// device_index kFirstHardwareDevice: the first device that is not Mesa's software device.
inline constexpr int kFirstHardwareDevice = -1;
std::unique_ptr<GlContext::Backend> create_egl_device_backend(int device_index, bool debug);
std::unique_ptr<GlContext::Backend> create_osmesa_backend(bool debug);

}  // namespace oqbench
