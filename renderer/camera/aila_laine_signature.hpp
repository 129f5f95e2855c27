#pragma once
// Camera signatures of NVIDIA's "Fast GPU Ray Traversal" framework (Aila & Laine, HPG 2009), the
// strings its benchmark scripts name views with (CameraControls::encodeSignature). Layout:
//   position.x .y .z   3 floats
//   forward, up        2 directions
//   speed fov near far 4 floats
//   keepAligned        1 digit
// A digit is one character: '/'..':' = 0..11, 'A'..'Z' = 12..37, 'a'..'z' = 38..63. A float is its
// IEEE-754 bit pattern as six 6-bit digits, least significant first (the sixth holds bits 30-31,
// so it is at most 3). A direction is one "face" digit (value bits 1|2: major axis x/y/z, 4: major
// component negative, 8: axis-aligned, no floats follow), else two floats, the minor components
// divided by |major|; the vector (+-1, a, b) is normalised and rotated so the major component lands
// on x (a, b -> y, z), y (a, b -> z, x) or z (a, b -> x, y).
// fov is the vertical field of view in degrees (the framework fits a square view into the 4:3
// window: 73.74 degrees vertical is 90 degrees horizontal at 1024x768).
// The values are in the coordinate frame of the framework's own copy of the scene (see
// frame_mapping.hpp to bring them into ours).
#include <glm/glm.hpp>

#include <string>
#include <string_view>

namespace oqbench {

struct AilaLaineView {
  glm::vec3 position{0.f};
  glm::vec3 forward{0.f, 0.f, -1.f};  // unit
  glm::vec3 up{0.f, 1.f, 0.f};        // unit
  float speed = 0.f;                  // navigation speed of the viewer (units/s); unused here
  float fov = 70.f;                   // vertical, degrees
  float near = 0.001f;
  float far = 3.f;
  bool keep_aligned = false;  // viewer kept up fixed; unused here
};

// Accepts the string with surrounding white space, quotes and a trailing comma, as the framework's
// scripts write it ("...",). Throws InputError naming the bad character and its position (1-based)
// and the field it belongs to, for an unknown digit, a truncated or over-long signature, an
// out-of-range digit (sixth digit of a float > 3, an invalid face) or a non-finite value.
AilaLaineView decode_aila_laine_signature(std::string_view signature);

// The inverse (what the framework would print, without quotes): for writing a view of ours.
std::string encode_aila_laine_signature(const AilaLaineView& view);

}  // namespace oqbench
