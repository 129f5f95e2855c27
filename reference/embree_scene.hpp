#pragma once
// An Embree scene (one triangle geometry, id 0) over a Scene's triangle soup. Embree's primitive
// ids are the Scene's triangle ids. Triangles that are degenerate in single precision
// (is_degenerate) are given three identical indices, which Embree can never hit, so that, as in
// the ground truth, a zero-area triangle is never reported.
#include "renderer/core/scene.hpp"

#include <embree3/rtcore.h>

#include <cstddef>

namespace oqbench {

class EmbreeScene {
 public:
  EmbreeScene() = default;
  // Builds and commits on `device` (embree_device(isa)); throws std::runtime_error. robust:
  // RTC_SCENE_FLAG_ROBUST (see EmbreeCaster).
  EmbreeScene(const Scene& scene, bool robust, RTCDevice device);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&& other) noexcept;
  EmbreeScene& operator=(EmbreeScene&& other) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  RTCDevice device() const { return device_; }
  std::size_t triangles() const { return triangles_; }
  std::size_t degenerate() const { return degenerate_; }

 private:
  RTCScene scene_ = nullptr;
  RTCDevice device_ = nullptr;
  std::size_t triangles_ = 0;
  std::size_t degenerate_ = 0;
};

}  // namespace oqbench
