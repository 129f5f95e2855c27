// Assembled first (before any declaration, as GLSL wants #extension): the warp vote the
// speculative kernel uses where the driver has it (Mesa's llvmpipe and NVIDIA do).
#extension GL_ARB_shader_group_vote : enable
