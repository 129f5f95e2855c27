#include "reference/embree_scene.hpp"

#include "reference/embree_device.hpp"

#include <tbb/task_arena.h>

#include <utility>

namespace oqbench {

namespace {

// rtcCommitScene sets FTZ/DAZ on the calling thread while it builds with TBB. If that is the
// thread's first TBB call, oneTBB creates the thread's implicit arena right then and captures
// FTZ/DAZ into it, and every later TBB task the thread starts (the ground truth's, the harness's)
// would run with them. So the thread enters TBB once before, in IEEE mode.
void commit(RTCDevice device, RTCScene scene) {
  tbb::this_task_arena::isolate([] {});
  rtcCommitScene(scene);
  check_embree(device, "scene build");
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene, bool robust, RTCDevice device)
    : device_(device), triangles_(scene.triangle_count()) {
  scene_ = rtcNewScene(device);
  check_embree(device, "rtcNewScene");
  if (robust) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  const std::size_t n = triangles_;
  if (n == 0) {  // nothing to hit
    commit(device, scene_);
    return;
  }
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree pads the buffers it allocates itself (its SSE loads read past the last vertex).
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
  check_embree(device, "geometry buffers");
  for (std::size_t i = 0; i < 3 * n; ++i) {
    v[3 * i + 0] = scene.positions[i].x;
    v[3 * i + 1] = scene.positions[i].y;
    v[3 * i + 2] = scene.positions[i].z;
  }
  for (std::size_t t = 0; t < n; ++t) {
    const auto base = unsigned(3 * t);
    const bool degenerate = is_degenerate(scene.corner(t, 0), scene.corner(t, 1), scene.corner(t, 2));
    degenerate_ += degenerate ? 1 : 0;
    idx[3 * t + 0] = base;
    idx[3 * t + 1] = degenerate ? base : base + 1;
    idx[3 * t + 2] = degenerate ? base : base + 2;
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene_, geom, 0);
  rtcReleaseGeometry(geom);
  commit(device, scene_);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
}

EmbreeScene::EmbreeScene(EmbreeScene&& other) noexcept
    : scene_(std::exchange(other.scene_, nullptr)),
      device_(other.device_),
      triangles_(other.triangles_),
      degenerate_(other.degenerate_) {}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
  if (this != &other) {
    if (scene_) rtcReleaseScene(scene_);
    scene_ = std::exchange(other.scene_, nullptr);
    device_ = other.device_;
    triangles_ = other.triangles_;
    degenerate_ = other.degenerate_;
  }
  return *this;
}

}  // namespace oqbench
