#pragma once
// A recursive Whitted ray tracer built only on the RayCaster interface: it makes the rays of each
// bounce from the hits of the previous one, and composites the image from any method's answers on
// those rays. Whose hits feed the next bounce is the caller's choice (renderer/whitted/whitted_render.hpp:
// one shared set of rays per frame from a setup caster, or a method's own rays).
//
// Per hit (renderer/shading/scatter.hpp): reflection ray with origin pushed to the incident side,
// refraction ray with origin pushed to the transmitted side (the offset rule of
// renderer/core/secondary_rays.hpp), each carrying throughput = parent throughput x its weight
// (Fresnel-weighted where the material says so); a ray is cast only while some channel of its
// throughput is >= min_throughput and its bounce < max_depth. Shadow rays at every hit whose
// material takes direct light, with make_shadow_rays' rule (from the ray's origin as the eye).
// Colour: sum over the tree of throughput x clamp(Phong, 0, 1) x direct weight; a ray that misses
// adds throughput x background (primary rays) or x environment (secondary rays); the sum is
// clamped to [0, 1].
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/sampled_rays.hpp"
#include "renderer/core/scene.hpp"
#include "renderer/shading/optical_properties.hpp"
#include "renderer/whitted/direct_shading.hpp"
#include "renderer/whitted/ray_tree.hpp"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace oqbench {

// The ray tree's own settings, on top of the shading parameters the GPU frame path shares.
struct WhittedParams : ShadingParams {
  int max_depth = 3;       // [render] max_depth: hit levels after the primary one, i.e.
                           // reflection/refraction rays of bounces 0 .. max_depth - 1
  bool shadows = true;     // cast shadow rays (else a surface facing the light is lit)
  bool reflection = true;  // cast reflection rays
  bool refraction = true;  // cast refraction rays
  // The ao and diffuse sets added after the Whitted ones (renderer/whitted/sampled_sets.hpp); none
  // by default.
  SampledRayParams sampled;
};

class WhittedTracer {
 public:
  // `optics`: one per scene material. The scene must outlive the tracer.
  WhittedTracer(const Scene& scene, std::vector<OpticalProperties> optics, const glm::vec3& light,
                const WhittedParams& params);

  const WhittedParams& params() const { return params_; }
  const Scene& scene() const { return *scene_; }
  const std::vector<OpticalProperties>& optics() const { return optics_; }

  // A new tree whose only set is bounce 0's closest-hit set: the camera's rays (cast by methods
  // with trace_primary), or arbitrary rays (cast with trace_closest; e.g. tests).
  RayTree begin(const PinholeCamera& camera) const;
  RayTree begin(const RayImage& rays) const;

  // The frame's ray tree grown from `tree` (begin()), one bounce at a time: the closest-hit sets
  // whose hits are at hit level `level` are answered by `setup`, the shadow set of those hits is
  // added (and cast by `setup` when `setup_results` is given, which then receives every answer),
  // then the reflection and refraction sets of the next bounce, until none is added; last, the ao
  // and diffuse sets of params().sampled from the primary hits (not cast by `setup`: nothing
  // grows from them; `setup_results` gets empty answers for them).
  RayTree trace(RayCaster& setup, const PinholeCamera& camera, RayTree tree,
                RayTreeResults* setup_results = nullptr) const;

  // The steps of one bounce. Adds the shadow set of bounce `level`: shadow rays from `feed`'s hits at hit level `level`
  // (the closest-hit sets whose hit_level() is `level`), stacked in set order. No-op when shadows
  // are off. Returns its index, or -1.
  int add_shadow_set(RayTree& tree, int level, const RayTreeResults& feed) const;
  // Adds the reflection and refraction sets of bounce `level` (those the params cast) from
  // `feed`'s hits at hit level `level`; none once level >= max_depth. Returns how many it added.
  int add_next_bounce(RayTree& tree, int level, const RayTreeResults& feed) const;

  // The image from `results` (one method's answers on `tree`'s rays; every set answered).
  RgbImage composite(const RayTree& tree, const RayTreeResults& results) const;

 private:
  struct Children;
  // add_next_bounce's two halves: the reflected and refracted child of every ray whose hit is at
  // the level (in node order), then one type's children stacked into a set by their rank among
  // the pixel's children (its layer).
  Children scatter_children(const RayTree& tree, const std::vector<std::size_t>& sources,
                            const RayTreeResults& feed) const;
  RayTreeSet stack_by_layer(const RayTree& tree, const std::vector<std::size_t>& sources, RayType type, int level,
                            const std::vector<Ray>& kid_ray, const std::vector<glm::vec3>& kid_weight) const;

  const Scene* scene_;
  std::vector<OpticalProperties> optics_;
  glm::vec3 light_;
  WhittedParams params_;
  float diagonal_;
};

}  // namespace oqbench
