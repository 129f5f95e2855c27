// "Model only what the scene needs" on the GPU: the frame path allocates the G-buffer channels and
// targets its ray plan needs, and every GL object's bytes are counted in its pool
// (renderer/gl/gpu_memory.hpp), live and at their peak.
#include "oq_test_support.hpp"
#include "renderer/gl/gpu_memory.hpp"
#include "renderer/oq/frame/frame_path.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>

namespace oqbench::oq {
namespace {

const std::vector<GBufferChannel> kPhong = {GBufferChannel::depth, GBufferChannel::normal, GBufferChannel::diffuse,
                                            GBufferChannel::specular, GBufferChannel::shininess};

Scene with_mirror() {
  Scene s = make_box_room(4.f);
  s.materials[0].illum = 3;
  s.materials[0].ks = glm::vec3(0.8f);
  return s;
}

struct FrameBytes {
  std::uint64_t gbuffer, frame, rays, peak;
  bool optical, triangle_ids;
  int reflections;
};

FrameBytes frame_bytes(const Scene& scene, const std::vector<GBufferChannel>* plan, int w, int h) {
  const GpuBytes before = gpu_bytes();
  OqParams p = test::small_params();
  p.frame_reflections = 1;
  OqMethod oq(p);
  oq.build(scene);
  if (plan) oq.plan_gbuffer(*plan);
  FrameStats st;
  oq.render_frame(test::grid_camera(w, h), glm::vec3(0.5f, 1.5f, 0.5f), st);
  const GpuBytes after = gpu_bytes();
  const FrameGBuffer& g = oq.frame_path()->gbuffer();
  EXPECT_GE(st.gpu_peak_bytes, std::int64_t(after.total - before.total));
  EXPECT_EQ(oq.memory_info().at("gpu_gbuffer_bytes"), double(after.of(GpuPool::gbuffer)));
  return {after.of(GpuPool::gbuffer) - before.of(GpuPool::gbuffer),
          after.of(GpuPool::frame) - before.of(GpuPool::frame),
          after.of(GpuPool::rays) - before.of(GpuPool::rays),
          std::uint64_t(st.gpu_peak_bytes),
          g.has_optical(),
          g.has_triangle_ids(),
          oq.frame_path()->reflection_bounces()};
}

TEST(OqGpuMemory, ASceneWithoutMirrorsOrGlassGetsNoneOfTheirChannelsOrTargets) {
  const int w = 40, h = 30;
  const FrameBytes plain = frame_bytes(make_box_room(4.f), &kPhong, w, h);
  EXPECT_FALSE(plain.optical);
  EXPECT_EQ(plain.reflections, 0);
  // Exact surface: depth 32F, normal RG16F, diffuse and specular RGBA8, rasterized and resolved
  // triangle ids R32UI: 4 + 4 + 4 + 4 + 4 + 4 bytes a pixel, nothing else.
  EXPECT_EQ(plain.gbuffer, std::uint64_t(w * h) * 24u);
  // Bounce-0 shadow rays only: origin and direction RGBA32F.
  EXPECT_EQ(plain.rays, std::uint64_t(w * h) * 32u);

  std::vector<GBufferChannel> mirror_plan = kPhong;
  mirror_plan.push_back(GBufferChannel::mirror);
  const FrameBytes mirror = frame_bytes(with_mirror(), &mirror_plan, w, h);
  EXPECT_TRUE(mirror.optical);
  EXPECT_EQ(mirror.reflections, 1);
  // The optical channel: RGB16F, or RGBA16F where the driver cannot render RGB16F.
  const std::uint64_t optical = mirror.gbuffer - plain.gbuffer;
  EXPECT_TRUE(optical == std::uint64_t(w * h) * 6u || optical == std::uint64_t(w * h) * 8u) << optical;
  // Reflection targets: the reflected light and one throughput texture (RGBA16F each) ...
  EXPECT_EQ(mirror.frame - plain.frame, std::uint64_t(w * h) * 16u);
  // ... and two more ray sets beside the primary surface's shadow rays: the reflection rays and
  // the shadow rays at their hits (RGBA32F origin and direction each).
  EXPECT_EQ(mirror.rays - plain.rays, std::uint64_t(w * h) * 64u);
  EXPECT_GT(mirror.peak, plain.peak);
}

TEST(OqGpuMemory, WithoutAPlanTheSceneDecides) {
  EXPECT_FALSE(frame_bytes(make_box_room(4.f), nullptr, 16, 12).optical);
  EXPECT_TRUE(frame_bytes(with_mirror(), nullptr, 16, 12).optical);
}

TEST(OqGpuMemory, EveryByteGoesBackWhenTheMethodGoes) {
  const GpuBytes before = gpu_bytes();
  {
    const Scene scene = make_box_room(4.f);  // outlives the method, which keeps a reference
    OqMethod oq(test::small_params());
    oq.build(scene);
    FrameStats st;
    oq.render_frame(test::grid_camera(16, 12), glm::vec3(0.5f, 1.5f, 0.5f), st);
    std::vector<Hit> hits(16 * 12);
    oq.trace_primary(test::grid_camera(16, 12), hits, st);
    EXPECT_GT(gpu_bytes().of(GpuPool::scene), before.of(GpuPool::scene));
    EXPECT_GT(gpu_bytes().of(GpuPool::pairing), before.of(GpuPool::pairing));
    EXPECT_GT(st.gpu_peak_bytes, 0);
    // Buffers resized while the frame path casts stay in their owners' pools.
    oq.render_frame(test::grid_camera(16, 12), glm::vec3(0.5f, 1.5f, 0.5f), st);
    EXPECT_EQ(gpu_bytes().of(GpuPool::other), before.of(GpuPool::other));
  }
  const GpuBytes after = gpu_bytes();
  EXPECT_EQ(after.total, before.total);
  for (std::size_t p = 0; p < kGpuPools; ++p) EXPECT_EQ(after.live[p], before.live[p]) << gpu_pool_name(GpuPool(p));
}

}  // namespace
}  // namespace oqbench::oq
