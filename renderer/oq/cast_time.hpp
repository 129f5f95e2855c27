#pragma once
// The OQ method's FrameStats::cast_ms, defined once from its per-pass times (FrameStats::pass_ms)
// for its two kinds of rows, which count different passes:
//   CastRow::Rays   a cast of rays (trace_primary, trace_closest, trace_occluded): the four pairing
//                   steps, merge + render_visible + query + render_new. "upload" (the hit target's
//                   clear, the rays' upload and their live-patch mask) and "readback" are left out,
//                   as the Embree tracers' cast time leaves out building packets and storing hits.
//   CastRow::Frame  a frame (render_frame): all of its GPU work, every pass but "readback": the
//                   G-buffer, shading, ray init, upload (the GPU-built rays' live masks), the
//                   pairing steps of every ray set it casts and the composite.
// "query_wait" is never added (it is part of "query").
#include <map>
#include <string>

namespace oqbench::oq {

enum class CastRow { Rays, Frame };

double cast_ms(const std::map<std::string, double>& pass_ms, CastRow row);

}  // namespace oqbench::oq
