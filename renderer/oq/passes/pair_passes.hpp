#pragma once
// The GL side of the pairing for one ray set: the hit target (RGBA32UI hit record + 32-bit float
// depth holding the hit distance), the ray textures it reads (renderer/oq/passes/ray_textures.hpp), and
// the two pair passes as a PairingBackend:
//  - query:  per pair one draw of its patch rectangle inside a GL_SAMPLES_PASSED query; the
//            fragment shader discards inactive pixels and box misses, and the depth test (LEQUAL,
//            no writes) discards boxes that start behind the pixel's closest hit so far.
//            Queries are recorded by issue_query() and drawn as one batch by flush_queries().
//  - render: all pairs of a call in one instanced draw; the fragment shader intersects the node's
//            triangles, the depth test (LESS) keeps the closest hit over all pairs.
// Hit distances t are written as depth t * 2^-k (exact in float) with 2^k above any distance.
#include "renderer/bvh/bvh.hpp"
#include "renderer/core/pinhole_camera.hpp"
#include "renderer/core/ray.hpp"
#include "renderer/core/ray_image.hpp"
#include "renderer/gl/gl_buffer.hpp"
#include "renderer/gl/gl_framebuffer.hpp"
#include "renderer/gl/gl_query_pool.hpp"
#include "renderer/gl/gl_texture.hpp"
#include "renderer/gl/gl_vertex_array.hpp"
#include "renderer/oq/pairing/active_pixel_table.hpp"
#include "renderer/oq/pairing/pairing_backend.hpp"
#include "renderer/oq/pairing/screen_patch_hierarchy.hpp"
#include "renderer/oq/passes/batched_queries.hpp"
#include "renderer/oq/passes/gpu_scene.hpp"
#include "renderer/oq/passes/pair_layout.hpp"
#include "renderer/oq/passes/pair_programs.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace oqbench::oq {

class GlPairPasses : public PairingBackend {
 public:
  // gpu_counters: the programs count tests with atomics (they must have been built so).
  GlPairPasses(const OqGpuScene& gpu, const Bvh& bvh, const ScreenPatchHierarchy& sph, const PairProgramPair& programs,
               RaySource source, bool any_hit, bool gpu_counters);
  ~GlPairPasses() override;
  GlPairPasses(const GlPairPasses&) = delete;
  GlPairPasses& operator=(const GlPairPasses&) = delete;

  RaySource source() const { return source_; }
  bool any_hit() const { return any_hit_; }

  // Per frame, before the pairing: rays (camera uniforms, or ray textures: uploaded from a
  // RayImage or filled on the GPU), the distance scale, and a cleared target.
  void set_camera(const PinholeCamera& camera);
  // The textures may be larger than the target (texels outside it are never read); they must
  // stay alive and unchanged until the pairing of this frame is done. `rays`: the same rays on
  // the CPU, for the active-ray table (nullptr when only the GPU knows them: every pixel then
  // counts as active in the CPU estimates of the test counters).
  void use_ray_textures(const GlTexture2D& origin, const GlTexture2D& direction, const RayImage* rays = nullptr);
  void set_depth_scale(float scale);
  void clear_target();
  // The early-out lever (OqParams::early_out_rounds; 0: off). With k > 0 each render_pairs() call
  // draws its pairs in k rounds, nearest boxes first (camera rays; texture rays in their given
  // order), and after each round copies the hit depths into a snapshot that the later rounds and
  // the queries read: a fragment skips its triangles when its box entry is not in front of the
  // snapshot's hit (it could not pass the depth test), an any-hit ray already occluded skips the
  // pair, and a query fragment whose box lies behind the snapshot's hit is discarded before its
  // slab test. The hits and the queries' results are those of the thesis's passes; only the work
  // counted in box_tests and tri_tests falls.
  void set_early_out_rounds(int rounds);
  // The footprint lever (OqParams::clip_footprint): camera rays draw a pair over its patch clipped
  // to its box's projection (footprint()), with query_stride 1 only (the stride's grid starts at
  // the patch's first pixel). The pixels left out are those whose rays miss the box: the hits,
  // occlusion and query results stay the same, and box_tests falls.
  void set_clip_footprint(bool clip) { clip_footprint_ = clip; }
  // The batched queries (OqParams::batched_queries; BatchedQueries): each flush_queries() is
  // one instanced draw whose shader counts each pair's passing samples into an SSBO, instead of
  // one draw inside one occlusion query per pair. The same counts, so the same decisions.
  void set_batched_queries(bool batched);
  // Active rays as the CPU knows them (all active for camera rays and GPU-built rays).
  const ActivePixelTable& active() const { return active_; }
  GLuint ray_origin_texture() const { return rays_org_ ? rays_org_->id() : 0; }

  // After the pairing.
  void read_hits(std::span<Hit> hits);
  void read_occluded(std::span<std::uint8_t> occluded);
  // The triangle id of every pixel's closest hit (kNoHit: none) as the last read_hits read it.
  std::span<const std::uint32_t> hit_ids() const { return ids_; }

  // Ray-box and ray-triangle tests since reset_counters(): counted by the shaders (exact) with
  // gpu_counters, else estimated on the CPU: box tests = active pixels of the queried patches (on
  // the query_stride grid: exact for the query pass without the early-out) and of the rendered
  // patches, triangle tests = active pixels x triangles of the rendered pairs (an upper bound:
  // pixels missing the node's box skip the loop). query_box_tests(): the query pass's part of the
  // CPU count (0 with gpu_counters).
  // read_counters() fetches the GPU counts (a sync); call it after the frame's passes.
  void reset_counters();
  void read_counters();
  std::uint64_t box_tests() const { return box_tests_; }
  std::uint64_t query_box_tests() const { return query_box_tests_; }
  // The draw calls of the query pass since reset_counters(): one per flush_queries() with batched
  // queries, one per query without (exact on any backend; the CSV's query_draws).
  std::uint64_t query_draws() const { return query_draws_; }
  std::uint64_t tri_tests() const { return tri_tests_; }
  bool gpu_counters() const { return gpu_counters_; }

  const GlTexture2D& hit_texture() const { return hit_; }

  // PairingBackend
  void render_pairs(std::span<const PairRef> pairs) override;
  void issue_query(std::int32_t slot, const PairRef& pair) override;
  void flush_queries() override;
  float near_distance(const PairRef& pair) const override { return near_bound(pair.node); }
  // Camera rays only, with set_certain_visibility(true): the camera ray of one of nine pixels of
  // the patch (on the query stride's grid, so the query would test it) meets the node's box shrunk
  // by a margin, in double, and no pair rendered this frame covers that pixel (its depth is still
  // the cleared 1), so the query would pass at least that sample.
  bool certainly_visible(const PairRef& pair) const override;
  // The certain-visibility lever (OqParams::certain_visibility); the programs' query stride.
  void set_certain_visibility(bool on, int query_stride) {
    certain_ = on;
    query_stride_ = std::max(query_stride, 1);
  }
  bool query_ready(std::int32_t slot) override;
  std::uint64_t query_samples(std::int32_t slot) override;

 private:
  PairItem item(const PairRef& p) const;
  // The pixels a pair is drawn over: its patch, clipped for camera rays (set_clip_footprint) to
  // the pixels whose centres may see the node's box (its eight corners projected with the camera,
  // in double, widened by a pixel; the whole patch when a corner is not in front of the eye).
  ScreenPatch footprint(const PairRef& p) const;
  // The rectangle an item is drawn over (its footprint), for the CPU's counts.
  static ScreenPatch drawn_over(const PairItem& item);
  // A lower bound of the entry distance of the camera's rays into the node's box (0 for texture
  // rays), rounded down so the shaders' slab entries never fall below it.
  float near_bound(std::int32_t node) const;
  void draw_render_items(std::span<const PairItem> items);
  void snapshot_depth();
  void ensure_snapshot();
  bool snapshot_kept() const { return early_out_rounds_ > 0 || batched_; }
  void bind_common(const GlShaderProgram& program);
  void upload_items(std::span<const PairItem> items);

  const OqGpuScene& gpu_;
  const Bvh& bvh_;
  const ScreenPatchHierarchy& sph_;
  const PairProgramPair& programs_;
  RaySource source_;
  bool any_hit_;
  int width_, height_;
  GlTexture2D hit_;
  GlTexture2D depth_;
  GlTexture2D snapshot_;  // early-out: the depth of the hits of the rounds drawn so far
  GlFramebuffer snapshot_fbo_{"oq-pair-snapshot"};
  int early_out_rounds_ = 0;
  bool clip_footprint_ = false;
  bool batched_ = false;
  bool certain_ = false;
  int query_stride_ = 1;
  bool camera_ray_meets(int x, int y, std::int32_t node) const;
  std::vector<std::uint8_t> written_;  // per pixel: covered by a pair rendered this frame
  BatchedQueries batches_;
  const GlTexture2D* rays_org_ = nullptr;  // the textures in use (not owned)
  const GlTexture2D* rays_dir_ = nullptr;
  GlFramebuffer fbo_{"oq-pair-target"};
  GlVertexArray vao_;
  GlBuffer items_;
  GlQueryPool query_pool_{GL_SAMPLES_PASSED};
  std::vector<GLuint> slot_queries_;
  std::vector<std::int32_t> pending_slots_;
  std::vector<PairItem> pending_items_;
  std::vector<PairItem> render_items_;
  ActivePixelTable active_;
  std::vector<std::uint32_t> ids_;
  bool gpu_counters_;
  GlBuffer counters_;
  std::uint64_t box_tests_ = 0, tri_tests_ = 0, query_box_tests_ = 0, query_draws_ = 0;
  // The camera of a camera set (its uniforms go on the shared programs before each pass).
  std::optional<PinholeCamera> camera_;
  // Eye space of camera_ (set_camera): q - eye = t w + (t sx) du + (t sy) dv solved for (t, t sx,
  // t sy), for the footprints.
  glm::dmat3 to_camera_{1.0};
  float depth_scale_ = 1.f;
};

}  // namespace oqbench::oq
