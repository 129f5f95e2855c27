#pragma once
// The frame path's GPU layout (renderer/shaders/frame_layout.glsl, shared with the shaders), with
// the checks that the C++ side lays it out as std430 does.
#include "renderer/shaders/frame_layout.glsl"

#include <cstddef>

namespace oqbench::oq::frame_layout {
static_assert(sizeof(GpuMaterial) == 96, "six 16-byte rows, as std430 lays out the GLSL struct");
static_assert(offsetof(GpuMaterial, ks_ns) == 16 && offsetof(GpuMaterial, ka_ni) == 32 &&
              offsetof(GpuMaterial, ke_illum) == 48 && offsetof(GpuMaterial, mirror_fresnel) == 64 &&
              offsetof(GpuMaterial, optics) == 80);
}  // namespace oqbench::oq::frame_layout
