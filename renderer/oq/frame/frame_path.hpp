#pragma once
// The full frame of the thesis on top of the pairing, in three parts:
//  1. the G-buffer (renderer/oq/frame/frame_gbuffer.hpp: the surface each pixel shows, exact by default);
//  2. its full-screen passes (renderer/oq/frame/frame_pass.hpp): Phong shading of that surface
//     (frame_common.glsl), shadow-ray initialisation into RGBA32F origin/direction textures
//     (RGB32F is not a colour-renderable format GL requires; the 4th channel carries tnear /
//     tfar), the shadow rays cast through the pairing straight from those textures
//     (RaySetPairings, their own QPH: RaySetKey::frame_shadows(0)), and the composite;
//  3. the bounce loop of mirror reflections, below.
//
// Mirror reflections (OqParams::frame_reflections bounces, only when a material of the scene
// reflects): per bounce k, reflection rays initialised on the GPU (k = 0 from the G-buffer, k > 0
// from bounce k - 1's hits) into ping-pong textures (the pair of parity k & 1, so bounce
// k + 1's rays are written while bounce k's are read), cast through the pairing with their own QPH
// (RaySetKey::frame_reflections(k)), shadow rays at their hits (frame_shadows(k + 1)), and their light added
// into an accumulation texture. Rays without mirror weight are inactive, and patches without a
// live ray are never queried (their live mask comes from the GPU: GpuLivePatches). Refraction is
// not part of the frame path (the CPU Whitted tracer casts it through trace_closest).
#include "renderer/core/rgb_image.hpp"
#include "renderer/core/shading_params.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/oq/frame/frame_gbuffer.hpp"
#include "renderer/oq/frame/frame_pass.hpp"
#include "renderer/oq/oq_params.hpp"
#include "renderer/oq/passes/gpu_live_patches.hpp"
#include "renderer/oq/passes/ray_textures.hpp"
#include "renderer/oq/ray_set_pairings.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace oqbench::oq {

class OqFramePath {
 public:
  // Casts through `pairings` (the OQ method's ray sets); built for width x height. optical: the
  // G-buffer's optical-properties channel (the ray plan has mirror or glass channels). Every
  // reference outlives the frame path. Its targets count in GpuPool::frame, its G-buffer in
  // GpuPool::gbuffer, its ray textures in GpuPool::rays.
  OqFramePath(const OqParams& params, const Scene& scene, RaySetPairings& pairings, int width, int height,
              bool optical);
  ~OqFramePath();
  OqFramePath(const OqFramePath&) = delete;
  OqFramePath& operator=(const OqFramePath&) = delete;

  RgbImage render(const PinholeCamera& camera, const glm::vec3& light, FrameStats& stats, const ShadingParams& shading);

  int width() const { return width_; }
  int height() const { return height_; }
  // The optical-properties format actually used (RGB16F, or RGBA16F where RGB16F is not
  // renderable on the driver).
  TextureFormat optical_format() const { return gbuffer_.optical_format(); }
  const FrameGBuffer& gbuffer() const { return gbuffer_; }
  // Reflection bounces this frame path casts (0 without mirrors or with frame_reflections = 0).
  int reflection_bounces() const { return reflections_; }
  // Bounces of the last frame that had a live reflection ray (later ones were not cast).
  int reflection_bounces_cast() const { return bounces_cast_; }

  // Read-backs of the last frame, for tests: the reflection rays of a bounce and their hits, the
  // shadow rays of a bounce (0: from the primary surfaces, k + 1: at reflection bounce k's hits).
  // Rays are held for the last bounce written into each ping-pong pair; others throw
  // std::out_of_range.
  RayImage read_reflection_rays(int bounce) const;
  std::vector<Hit> read_reflection_hits(int bounce) const;
  RayImage read_shadow_rays(int bounce) const;
  // The pairing's answers for those shadow rays (1: occluded; 0 also for inactive rays).
  std::vector<std::uint8_t> read_shadow_occluded(int bounce) const;
  // The live mask the pairing used for the shadow rays of bounce 0 (GpuLivePatches).
  const std::vector<std::uint8_t>& shadow_live_mask() const { return shadow_live_; }

 private:
  // Construction: the render targets of the passes, their programs.
  void create_targets();
  void create_programs();

  // The passes of one frame, in order.
  void shade_direct();
  void init_primary_shadow_rays(const PinholeCamera& camera);
  CastSet& cast_primary_shadow_rays();
  void cast_reflections(const ShadingParams& shading);  // the bounce loop
  void composite(const CastSet& shadows, const ShadingParams& shading);
  RgbImage read_color();
  void report(FrameStats& stats);

  // One reflection bounce k: its rays (from the G-buffer, or bounce k - 1's hits), the shadow rays
  // at its hits, and their light added into the accumulation texture.
  void init_reflection_rays(int k, const CastSet* previous, const ShadingParams& shading);
  void init_reflection_shadow_rays(int k, const CastSet& reflections);
  void shade_reflection(int k, const CastSet& reflections, const CastSet& shadows, const ShadingParams& shading);

  // The live patches of GPU-built rays (timed as "upload").
  std::vector<std::uint8_t> live_mask(const RayTextures& rays);
  // Casts one GPU-built ray set through its own QPH.
  CastSet& cast_gpu_rays(const RaySetKey& key, const RayTextures& rays, float depth_scale,
                         std::vector<std::uint8_t> live);
  // The rays of `set` in `textures` (nullptr: none), if `written` says they hold its bounce.
  RayImage read_rays(const RaySetKey& set, const RayTextures* textures, const std::array<int, 2>& written) const;
  // The textures and framebuffer of the shadow rays of a bounce (0: the primary surface's, kept
  // for the composite; k > 0: the ping-pong pair of parity k & 1).
  RayTextures& shadow_textures(int bounce);
  // The textures of the reflection rays of bounce k: the ping-pong pair of parity k & 1.
  RayTextures& reflection_textures(int bounce) { return reflection_rays_[std::size_t(bounce & 1)]; }
  const RayTextures& reflection_textures(int bounce) const { return reflection_rays_[std::size_t(bounce & 1)]; }
  GlFramebuffer& shadow_fbo(int bounce);

  const OqParams& params_;
  const Scene& scene_;
  RaySetPairings& pairings_;
  int width_, height_;
  int reflections_ = 0;
  int bounces_cast_ = 0;
  ScreenPatchHierarchy sph_;  // the same as every frame set's (same resolution and parameters)
  GpuLivePatches live_;
  FrameGBuffer gbuffer_;
  FrameView view_;  // this frame's
  // The textures of its GPU-built rays (screen-sized): the shadow rays of the primary surface (kept
  // for the composite), and per bounce parity the reflection rays and the shadow rays at their hits.
  RayTextures primary_shadow_rays_;
  std::array<RayTextures, 2> reflection_rays_, bounce_shadow_rays_;
  GlTexture2D direct_, color_, reflected_;
  std::array<GlTexture2D, 2> throughput_;  // reflection weights, per bounce parity
  GlFramebuffer shading_fbo_{"oq-shading"}, composite_fbo_{"oq-composite"}, reflected_fbo_{"oq-reflected"};
  std::array<GlFramebuffer, 3> shadow_fbo_;   // bounce 0, then the bounces k > 0 by parity
  std::array<GlFramebuffer, 2> reflect_fbo_;  // per bounce parity
  GlShaderProgram shading_, ray_init_, reflect_init_, reflect_shadow_, reflect_shade_, composite_;
  std::vector<std::uint8_t> shadow_live_;
  std::vector<CastSet*> cast_sets_;  // this frame's, in cast order (their counters go into its row)
  // The bounce whose rays each ping-pong pair holds (-1: none yet; shadow rays of bounces k > 0).
  std::array<int, 2> reflection_written_{-1, -1}, shadow_written_{-1, -1};
};

}  // namespace oqbench::oq
