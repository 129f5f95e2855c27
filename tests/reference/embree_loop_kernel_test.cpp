// The bare Embree loop's kernel (reference/embree_loop_kernel.hpp, `oqbench embree-loop`) casts the
// rays of embree-packet16 and finds what it finds, ray by ray: the same triangle at the same
// distance, bit for bit, under every ISA the CPU runs, so that the loop's time is the time of the
// harness's work and nothing else.
#include "reference/embree_loop_kernel.hpp"
#include "reference/embree_caster.hpp"
#include "reference/embree_device.hpp"
#include "renderer/scene/default_room.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <string>
#include <vector>

namespace oqbench {
namespace {

TEST(EmbreeLoopKernel, HitsWhatEmbreePacket16HitsRayByRay) {
  const Scene room = make_default_room({.object_triangles = 2000});
  const int w = 97, h = 61;  // not a multiple of the 16x16 tiles or the 4x4 blocks
  for (const std::string& isa : embree_isa_names()) {
    if (!cpu_supports_embree_isa(isa)) continue;
    SCOPED_TRACE(isa);
    EmbreeLoopKernel loop(room, true, isa, w, h);
    EmbreeCaster harness(16, true, isa);
    harness.build(room);
    CameraPose pose = default_room_camera();
    for (int frame = 0; frame < 2; ++frame) {
      pose.position.x += 0.37f * float(frame);  // a second view
      const PinholeCamera cam(pose, w, h);
      const std::uint64_t hits = loop.cast(cam);
      std::vector<Hit> expected(std::size_t(w) * std::size_t(h));
      FrameStats stats;
      harness.trace_primary(cam, expected, stats);
      std::uint64_t expected_hits = 0, same = 0;
      for (std::size_t i = 0; i < expected.size(); ++i) {
        expected_hits += expected[i].hit();
        const bool equal = loop.primitives()[i] == expected[i].prim &&
                           (!expected[i].hit() || std::bit_cast<std::uint32_t>(loop.distances()[i]) ==
                                                      std::bit_cast<std::uint32_t>(expected[i].t));
        same += equal;
        if (!equal)
          ADD_FAILURE() << "pixel " << i << ": loop " << loop.primitives()[i] << " at " << loop.distances()[i]
                        << ", harness " << expected[i].prim << " at " << expected[i].t;
        if (!equal) break;
      }
      EXPECT_EQ(same, expected.size());
      EXPECT_EQ(hits, expected_hits);
      EXPECT_GT(hits, expected.size() / 2);
    }
  }
}

}  // namespace
}  // namespace oqbench
