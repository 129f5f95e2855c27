#include "renderer/oq/passes/gpu_scene.hpp"

#include "renderer/oq/passes/pair_layout.hpp"

#include <vector>

namespace oqbench::oq {

OqGpuScene::OqGpuScene(const Scene& scene, const Bvh& bvh)
    : node_count_(bvh.node_count()), triangle_count_(bvh.triangle_indices().size()) {
  std::vector<GpuTriangle> tris(triangle_count_);
  for (std::size_t k = 0; k < tris.size(); ++k) tris[k] = gpu_triangle(scene, bvh.triangle_indices()[k]);
  // Empty buffers still get storage, so binding them is valid.
  const GpuPoolScope pool(GpuPool::scene);
  nodes_.set_label("BVH nodes");
  nodes_.allocate(bvh.nodes().size() * sizeof(BvhNode), bvh.nodes().data(), GL_STATIC_DRAW);
  triangles_.set_label("scene triangles");
  triangles_.allocate(tris.size() * sizeof(GpuTriangle), tris.data(), GL_STATIC_DRAW);
}

void OqGpuScene::bind() const {
  nodes_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::NODE_BINDING);
  triangles_.bind_base(GL_SHADER_STORAGE_BUFFER, pair_layout::TRIANGLE_BINDING);
}

}  // namespace oqbench::oq
