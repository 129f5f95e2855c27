#pragma once
// "Model only what the scene needs": from the scene's materials (those some triangle uses), its
// point light, the requested ray types, the recursion depth and the sample counts, which ray types a run casts, which
// G-buffer channels and passes they need, and why each other ray type does not run.
#include "renderer/core/gbuffer_channel.hpp"
#include "renderer/core/ray_type.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/plan/render_pass.hpp"
#include "renderer/shading/optical_properties.hpp"

#include <glm/glm.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace oqbench {

struct RayTypePlan {
  RayType type = RayType::primary;
  bool requested = false;   // asked for (in run.ray_types, or by the default list)
  bool producible = false;  // the scene can produce rays of this type at this depth
  bool run = false;         // requested && producible
  // Bounce levels cast when run (RaySet's numbering: the level of the hits a
  // ray starts from): primary 0..0, shadow 0..max_depth, reflection/refraction 0..max_depth-1,
  // ao and diffuse 0..0 (from the primary hits).
  int first_bounce = 0, last_bounce = 0;
  int samples = 0;                   // ao and diffuse: sets cast when run, one per sample index (else 0)
  std::string reason;                // why it does not run; empty when it runs
  std::vector<std::string> sources;  // what produces the rays (material names, "camera", "light")
};

struct RayPlan {
  int max_depth = 0;
  std::array<RayTypePlan, kAllRayTypes.size()> types;  // in kAllRayTypes order
  // G-buffer channels a rasterizing method needs: depth, normal, diffuse, specular, shininess
  // always (Phong), mirror with reflection rays, transparency and ior with refraction rays.
  std::vector<GBufferChannel> gbuffer_channels;
  // Passes: gbuffer, shading; ray_init with any secondary ray type; composite with reflection or
  // refraction rays.
  std::vector<RenderPass> passes;
  // One line per ray type asked for explicitly that the scene cannot produce; its rows are to
  // show 0 rays.
  std::vector<std::string> warnings;

  const RayTypePlan& at(RayType t) const { return types[std::size_t(t)]; }
  bool runs(RayType t) const { return at(t).run; }
  // Requested but not run: rows with zero rays.
  bool zero_rows(RayType t) const { return at(t).requested && !at(t).run; }
};

// The samples per pixel of the sampled ray types ([render] ao_samples, diffuse_samples).
struct SampleCounts {
  int ao = 0, diffuse = 0;
};

// `optics`: one per scene material (same index). `requested`: run.ray_types.
// `explicit_request`: the types come from the user (run.ray_types was set), so types the scene
// cannot produce are warned about. `light`: nullopt when the scene has no point light.
RayPlan make_ray_plan(const Scene& scene, std::span<const OpticalProperties> optics,
                      const std::optional<glm::vec3>& light, std::span<const RayType> requested, bool explicit_request,
                      int max_depth, const SampleCounts& samples = {});

}  // namespace oqbench
