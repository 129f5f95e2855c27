#pragma once
// Rays and hits as every method exchanges them.
#include <glm/glm.hpp>

#include <cstdint>
#include <limits>

namespace oqbench {

inline constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A ray is active when tfar >= tnear; inactive rays (e.g. a shadow ray of a pixel whose primary
// ray missed) have tnear = 0, tfar = -1 and must be skipped by every method.
struct Ray {
  glm::vec3 org{0.f};
  float tnear = 0.f;
  glm::vec3 dir{0.f, 0.f, -1.f};
  float tfar = kInfinity;

  bool active() const { return tfar >= tnear; }
  static Ray inactive() { return Ray{glm::vec3(0.f), 0.f, glm::vec3(0.f, 0.f, 1.f), -1.f}; }
};

// Closest hit: t along the ray (dir not necessarily unit), triangle index in the Scene, and the
// barycentrics of corners 1 and 2 (p = (1-u-v) a + u b + v c).
struct Hit {
  float t = kInfinity;
  std::uint32_t prim = kNoHit;
  float u = 0.f;
  float v = 0.f;

  bool hit() const { return prim != kNoHit; }
};

}  // namespace oqbench
