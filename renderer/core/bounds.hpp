#pragma once
// Axis-aligned bounding box.
#include <glm/glm.hpp>

#include <algorithm>
#include <limits>

namespace oqbench {

struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Bounds& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  glm::vec3 extent() const { return empty() ? glm::vec3(0.f) : hi - lo; }
  glm::vec3 center() const { return 0.5f * (lo + hi); }
  float diagonal() const { return glm::length(extent()); }
  // Surface area; 0 for an empty box.
  float area() const {
    const glm::vec3 e = extent();
    return 2.f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  bool contains(const glm::vec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  bool contains(const Bounds& b) const { return b.empty() || (contains(b.lo) && contains(b.hi)); }
  int largest_axis() const {
    const glm::vec3 e = extent();
    return (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
  }
};

}  // namespace oqbench
