// Visibility pass of the exact frame surface: per pixel, the triangle its camera ray hits first
// among the rasterized ones around it (frame_common.glsl's visible_triangle), for every later pass.
layout(location = 0) out uint o_triangle;
void main() { o_triangle = visible_triangle(ivec2(gl_FragCoord.xy)); }
