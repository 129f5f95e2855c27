#pragma once
// The shading parameters every image is shaded with, the CPU Whitted tracer's and the OQ method's
// GPU frame path's alike ([shading], bench/whitted_config.hpp): one type, so the two cannot drift.
#include <glm/glm.hpp>

namespace oqbench {

inline constexpr float kAmbient = 0.1f;                   // ambient intensity Ia (scene constant)
inline const glm::vec3 kBackground{0.05f, 0.05f, 0.08f};  // colour of rays that miss

struct ShadingParams {
  float ambient = kAmbient;             // ambient intensity
  glm::vec3 background = kBackground;   // colour of primary rays that miss
  glm::vec3 environment = kBackground;  // colour of secondary rays that leave the scene ([shading] environment)
  float min_throughput = 1e-3f;         // reflection/refraction rays whose weight falls below this in every
                                        // channel are not cast ([shading] min_throughput)
  float ray_offset_scale = 1.f;         // multiplies the offset rule of secondary ray origins
                                        // (renderer/core/secondary_rays.hpp; [render] ray_offset_scale)
  bool refract_exits = true;            // refract rays leaving an object too (exact); false: they pass the
                                        // back face straight and unreflected, the thesis's front-face-only
                                        // refraction ([shading] refraction = "front_only", an approximation)
};

}  // namespace oqbench
