#pragma once
// Whether this build runs under LeakSanitizer (the asan preset: ASan includes it), for the one
// place where the GL code works around what LeakSanitizer cannot attribute (egl_context.cpp):
// on Mesa's EGL, llvmpipe's JIT-compiled shaders allocate two 56-byte blocks that only the EGL
// display holds; eglTerminate drops them, and the allocating code (unmapped JIT memory, no frame
// pointers) leaves a stack of "<unknown module>" that no suppression by library name
// (tests/lsan.supp) can match. So under the sanitizer the displays stay initialized until the
// process ends, which keeps those blocks reachable; every other build terminates a display when its
// last context goes.

// gcc defines __SANITIZE_ADDRESS__; clang answers __has_feature (LeakSanitizer alone included).
#if defined(__SANITIZE_ADDRESS__)
#define OQ_LEAK_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(leak_sanitizer)
#define OQ_LEAK_SANITIZER 1
#endif
#endif

namespace oqbench {

#ifdef OQ_LEAK_SANITIZER
inline constexpr bool kLeakSanitizer = true;
#else
inline constexpr bool kLeakSanitizer = false;
#endif

}  // namespace oqbench
