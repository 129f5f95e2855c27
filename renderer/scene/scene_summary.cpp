#include "renderer/scene/scene_summary.hpp"

#include <fmt/format.h>

namespace oqbench {

std::string group_thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

bool is_transparent(const Material& m) {
  return m.d < 1.f || m.illum == 4 || m.illum == 6 || m.illum == 7 || m.illum == 9;
}

bool is_mirror(const Material& m) {
  return (m.illum == 3 || m.illum == 5) && (m.ks.x > 0.f || m.ks.y > 0.f || m.ks.z > 0.f);
}

bool is_emissive(const Material& m) { return m.ke.x > 0.f || m.ke.y > 0.f || m.ke.z > 0.f; }

std::string scene_summary(const Scene& scene, const SceneStats& st) {
  std::size_t transparent = 0, mirror = 0, emissive = 0, textured = 0;
  for (const Material& m : scene.materials) {
    transparent += is_transparent(m);
    mirror += is_mirror(m);
    emissive += is_emissive(m);
    textured += !m.diffuse_texture.empty();
  }
  std::string out = fmt::format("scene {} ({})\n", scene.name, scene.source);
  out += fmt::format("  triangles {} ({} degenerate), vertices {}, normals {}\n", group_thousands(st.triangles),
                     group_thousands(st.degenerate_triangles), group_thousands(st.vertices),
                     st.has_vertex_normals ? "per vertex" : "per face");
  if (st.bounds.empty()) {
    out += "  bounds: empty\n";
  } else {
    out += fmt::format("  bounds ({:g}, {:g}, {:g}) .. ({:g}, {:g}, {:g}), diagonal {:g}\n", st.bounds.lo.x,
                       st.bounds.lo.y, st.bounds.lo.z, st.bounds.hi.x, st.bounds.hi.y, st.bounds.hi.z,
                       st.bounds.diagonal());
  }
  out += fmt::format("  materials {}: {} transparent, {} mirror, {} emissive, {} textured\n", st.materials, transparent,
                     mirror, emissive, textured);
  for (const std::string& w : scene.warnings) out += fmt::format("  warning: {}\n", w);
  return out;
}

}  // namespace oqbench
