// EGL backends: Mesa's surfaceless platform and the EGL device platform (EGL_EXT_platform_device,
// NVIDIA's headless path). libEGL is opened at run time, so a machine without it still runs the
// OSMesa backend and reports why EGL failed.
#include "renderer/gl/gl_context_backend.hpp"
#include "renderer/gl/leak_sanitizer.hpp"

#include <glad/egl.h>

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace oqbench {
namespace {

using GetProcAddressFn = GLADapiproc (*)(const char*);

struct EglLibrary {
  void* handle = nullptr;
  GetProcAddressFn get_proc_address = nullptr;
  std::string error;
};

// Opened once per process and never closed (drivers do not like being unloaded).
const EglLibrary& egl_library() {
  static const EglLibrary lib = [] {
    EglLibrary l;
    for (const char* name : {"libEGL.so.1", "libEGL.so"}) {
      l.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (l.handle) break;
    }
    if (!l.handle) {
      const char* why = dlerror();
      l.error = fmt::format("cannot open libEGL.so.1 ({})", why ? why : "unknown reason");
      return l;
    }
    l.get_proc_address = reinterpret_cast<GetProcAddressFn>(dlsym(l.handle, "eglGetProcAddress"));
    if (!l.get_proc_address) l.error = "libEGL.so.1 has no eglGetProcAddress";
    return l;
  }();
  return lib;
}

// EGL functions: the library's exports first (EGL 1.4 implementations need not return core
// functions from eglGetProcAddress), then eglGetProcAddress for extensions.
GLADapiproc load_egl_function(void*, const char* name) {
  const EglLibrary& lib = egl_library();
  if (void* p = dlsym(lib.handle, name)) return reinterpret_cast<GLADapiproc>(p);
  return lib.get_proc_address(name);
}

// GL functions through eglGetProcAddress (context-independent dispatch stubs under libglvnd).
GLADapiproc load_gl_function(void*, const char* name) { return egl_library().get_proc_address(name); }

std::string egl_error_name(EGLint error) {
  switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    case 0x322B: return "EGL_BAD_DEVICE_EXT";
    default: return fmt::format("EGL error 0x{:04X}", error);
  }
}

[[noreturn]] void fail_egl(const char* call) {
  throw std::runtime_error(fmt::format("{} failed: {}", call, egl_error_name(eglGetError())));
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

// Loads the EGL client functions and extensions (no display yet).
void load_egl_client() {
  const EglLibrary& lib = egl_library();
  if (!lib.error.empty()) throw std::runtime_error(lib.error);
  if (!gladLoadEGLUserPtr(EGL_NO_DISPLAY, load_egl_function, nullptr))
    throw std::runtime_error("gladLoadEGL failed (no EGL client functions)");
}

// Displays are shared by the contexts on them (eglGetPlatformDisplay returns the same handle for
// the same platform and device) and terminated when the last one goes.
std::map<EGLDisplay, int>& display_users() {
  static std::map<EGLDisplay, int> users;
  return users;
}

EGLDisplay platform_display(EGLenum platform, void* native) {
  EGLDisplay display = EGL_NO_DISPLAY;
  if (eglGetPlatformDisplay) {
    display = eglGetPlatformDisplay(platform, native, nullptr);
  } else if (eglGetPlatformDisplayEXT) {
    display = eglGetPlatformDisplayEXT(platform, native, nullptr);
  } else {
    throw std::runtime_error("neither eglGetPlatformDisplay nor EGL_EXT_platform_base");
  }
  if (display == EGL_NO_DISPLAY) fail_egl("eglGetPlatformDisplay");
  return display;
}

class EglBackend final : public GlContext::Backend {
 public:
  EglBackend(std::string name, std::string device, EGLDisplay display, bool debug)
      : name_(std::move(name)), device_(std::move(device)), display_(display) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) fail_egl("eglInitialize");
    ++display_users()[display_];
    try {
      create_context(debug);
    } catch (...) {
      release_display();
      throw;
    }
  }
  ~EglBackend() override {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    release_display();
  }

  std::string name() const override { return name_; }
  std::string device() const override { return device_; }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) fail_egl("eglMakeCurrent");
  }
  void release_current() override { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
  GLADuserptrloadfunc gl_loader() const override { return load_gl_function; }

 private:
  void create_context(bool debug) {
    // Display extensions (glad's flags now describe this display).
    if (!gladLoadEGLUserPtr(display_, load_egl_function, nullptr))
      throw std::runtime_error("gladLoadEGL failed for the display");
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(extensions, "EGL_KHR_surfaceless_context"))
      throw std::runtime_error("display lacks EGL_KHR_surfaceless_context");
    if (!GLAD_EGL_VERSION_1_5 && !has_extension(extensions, "EGL_KHR_create_context"))
      throw std::runtime_error("display has neither EGL 1.5 nor EGL_KHR_create_context");
    if (!eglBindAPI(EGL_OPENGL_API)) fail_egl("eglBindAPI(EGL_OPENGL_API)");

    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
      const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint count = 0;
      if (!eglChooseConfig(display_, wanted, &config, 1, &count)) fail_egl("eglChooseConfig");
      if (count == 0) throw std::runtime_error("no EGLConfig with EGL_OPENGL_BIT");
    }
    std::vector<EGLint> attributes = {EGL_CONTEXT_MAJOR_VERSION,       4,
                                      EGL_CONTEXT_MINOR_VERSION,       5,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
    if (debug && GLAD_EGL_VERSION_1_5) {
      attributes.insert(attributes.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
    } else if (debug) {
      attributes.insert(attributes.end(), {EGL_CONTEXT_FLAGS_KHR, EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR});
    }
    attributes.push_back(EGL_NONE);
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, attributes.data());
    if (context_ == EGL_NO_CONTEXT) fail_egl("eglCreateContext(OpenGL 4.5 core)");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      const EGLint error = eglGetError();
      eglDestroyContext(display_, context_);
      throw std::runtime_error(fmt::format("eglMakeCurrent (surfaceless) failed: {}", egl_error_name(error)));
    }
  }

  void release_display() {
    auto& users = display_users();
    if (--users[display_] == 0) {
      users.erase(display_);
      if (!kLeakSanitizer) eglTerminate(display_);  // see leak_sanitizer.hpp
    }
  }

  std::string name_;
  std::string device_;
  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
};

// The device's extensions, for the description (software device, DRM node, CUDA device).
std::string describe_device(EGLDeviceEXT device, int index, int count) {
  std::string text = fmt::format("device {} of {}", index, count);
  const char* extensions = eglQueryDeviceStringEXT ? eglQueryDeviceStringEXT(device, EGL_EXTENSIONS) : nullptr;
  if (has_extension(extensions, "EGL_EXT_device_drm") && eglQueryDeviceStringEXT) {
    if (const char* file = eglQueryDeviceStringEXT(device, EGL_DRM_DEVICE_FILE_EXT)) text += fmt::format(" ({})", file);
  }
  if (has_extension(extensions, "EGL_MESA_device_software")) text += " (Mesa software device)";
  return text;
}

}  // namespace

std::unique_ptr<GlContext::Backend> create_egl_surfaceless_backend(bool debug) {
  load_egl_client();
  if (!GLAD_EGL_MESA_platform_surfaceless)
    throw std::runtime_error("EGL client extension EGL_MESA_platform_surfaceless missing");
  EGLDisplay display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY);
  return std::make_unique<EglBackend>("egl", "", display, debug);
}

std::unique_ptr<GlContext::Backend> create_egl_device_backend(int device_index, bool debug) {
  load_egl_client();
  if (!GLAD_EGL_EXT_platform_device) throw std::runtime_error("EGL client extension EGL_EXT_platform_device missing");
  if (!eglQueryDevicesEXT) throw std::runtime_error("EGL client extension EGL_EXT_device_enumeration missing");
  EGLint count = 0;
  if (!eglQueryDevicesEXT(0, nullptr, &count)) fail_egl("eglQueryDevicesEXT");
  if (count <= 0) throw std::runtime_error("eglQueryDevicesEXT found no EGL devices");
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  if (!eglQueryDevicesEXT(count, devices.data(), &count)) fail_egl("eglQueryDevicesEXT");
  if (device_index == kFirstHardwareDevice) {
    // libglvnd lists every vendor's devices: Mesa's software device may come before the GPU.
    for (EGLint i = 0; i < count; ++i) {
      const char* extensions =
          eglQueryDeviceStringEXT ? eglQueryDeviceStringEXT(devices[std::size_t(i)], EGL_EXTENSIONS) : nullptr;
      if (!has_extension(extensions, "EGL_MESA_device_software")) {
        device_index = i;
        break;
      }
    }
    if (device_index == kFirstHardwareDevice)
      throw std::runtime_error(fmt::format("none of the {} EGL devices is hardware", count));
  }
  if (device_index < 0 || device_index >= count)
    throw std::runtime_error(
        fmt::format("device index {} out of range (eglQueryDevicesEXT found {})", device_index, count));
  EGLDeviceEXT device = devices[static_cast<std::size_t>(device_index)];
  std::string description = describe_device(device, device_index, count);
  EGLDisplay display = platform_display(EGL_PLATFORM_DEVICE_EXT, device);
  return std::make_unique<EglBackend>("egl-device", std::move(description), display, debug);
}

}  // namespace oqbench
