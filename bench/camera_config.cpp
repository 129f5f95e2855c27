#include "bench/camera_config.hpp"

#include "bench/camera_build.hpp"
#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/camera/frame_mapping.hpp"

#include <fmt/format.h>

namespace oqbench {

namespace {

constexpr int kDefaultFrames = 50;
constexpr long long kMaxFrames = 10'000'000;

glm::vec3 nonzero_vec3(ConfigTable& t, std::string_view key) {
  const glm::vec3 v = t.get_vec3(key, glm::vec3(0.f));
  if (glm::length(v) <= 0.f) t.fail(key, "must not be the zero vector");
  return v;
}

// fov, near, far (far is checked against near once both are known: bench/camera_build.cpp).
void read_lens(ConfigTable& t, ViewKeys& v) {
  if (t.has("fov")) {
    const double fov = t.get_double("fov", 0.0);
    if (!(fov > 0.0 && fov < 180.0))
      t.fail("fov", fmt::format("{} is not a vertical field of view in (0, 180) degrees", fov));
    v.fov = float(fov);
  }
  if (t.has("near")) {
    const double n = t.get_double("near", 0.0);
    if (!(n > 0.0)) t.fail("near", fmt::format("must be > 0 (got {})", n));
    v.near = n;
  }
  if (t.has("far")) v.far = t.get_double("far", 0.0);
}

// position, look_at | forward, up, fov, near, far.
ViewKeys read_view(ConfigTable& t) {
  ViewKeys v;
  if (t.has("position")) v.position = glm::dvec3(t.get_vec3("position", glm::vec3(0.f)));
  if (t.has("look_at") && t.has("forward")) t.fail("forward", "give either look_at or forward, not both");
  if (t.has("look_at"))
    v.look_at = glm::dvec3(t.get_vec3("look_at", glm::vec3(0.f)));
  else if (t.has("forward"))
    v.forward = glm::dvec3(nonzero_vec3(t, "forward"));
  if (t.has("up")) v.up = nonzero_vec3(t, "up");
  read_lens(t, v);
  v.site = t.site();
  return v;
}

void parse_keyframes(ConfigTable& t, CameraSpec& spec) {
  spec.view = read_view(t);
  std::vector<ConfigTable> tables = t.tables("keyframes");
  if (tables.size() < 2)
    t.fail("keyframes", fmt::format("type = \"keyframes\" needs at least 2 [[camera.keyframes]] tables (got {}); "
                                    "use type = \"static\" for one view",
                                    tables.size()));
  std::size_t timed = 0;
  for (const ConfigTable& k : tables) timed += k.has("time") ? 1 : 0;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    ConfigTable& k = tables[i];
    KeyframeSpec key;
    key.view = read_view(k);
    if (timed == 0) {
      key.time = double(i);  // evenly spaced
    } else {
      if (!k.has("time")) k.fail("time", "is given for some keyframes but not this one: give it for all or none");
      key.time = k.get_double("time", 0.0);
      if (i > 0 && !(key.time > spec.keyframes.back().time))
        k.fail("time", fmt::format("{} must be greater than the previous keyframe's time {}", key.time,
                                   spec.keyframes.back().time));
    }
    k.finish();
    spec.keyframes.push_back(std::move(key));
  }
}

void parse_orbit(ConfigTable& t, CameraSpec& spec) {
  Orbit& o = spec.orbit;
  o.center = t.get_vec3("center", o.center);
  const double radius = t.get_double("radius", o.radius);
  if (!(radius > 0.0)) t.fail("radius", fmt::format("must be > 0 (got {})", radius));
  o.radius = float(radius);
  o.height = float(t.get_double("height", o.height));
  o.start_deg = float(t.get_double("start_angle", o.start_deg));
  o.end_deg = float(t.get_double("end_angle", o.end_deg));
  if (t.has("up")) spec.view.up = nonzero_vec3(t, "up");
  o.look_at = t.get_vec3("look_at", o.center);
  read_lens(t, spec.view);
  spec.view.site = t.site();
}

FrameMapping parse_mapping(ConfigTable& t) {
  const std::vector<std::string> axes = t.get_strings("axes", {"x", "y", "z"});
  if (axes.size() != 3)
    t.fail("axes", fmt::format("expected 3 axis names like [\"x\", \"z\", \"-y\"], got {}", axes.size()));
  const double scale = t.get_double("scale", 1.0);
  if (!(scale > 0.0)) t.fail("scale", fmt::format("must be > 0 (got {})", scale));
  const glm::vec3 translate = t.get_vec3("translate", glm::vec3(0.f));
  try {
    return FrameMapping({axes[0], axes[1], axes[2]}, float(scale), translate);
  } catch (const InputError& e) {
    t.fail("axes", e.what());
  }
}

void parse_signature(ConfigTable& t, CameraSpec& spec) {
  if (t.has("signature") && t.has("signatures")) t.fail("signatures", "give either signature or signatures, not both");
  const bool many = !t.has("signature");
  const std::string key = many ? "signatures" : "signature";
  const std::vector<std::string> sigs =
      many ? t.get_strings("signatures", {}) : std::vector<std::string>{t.get_string("signature", "")};
  if (sigs.empty()) t.fail(key, "type = \"signature\" needs signature = \"...\" or signatures = [\"...\", ...]");
  const FrameMapping mapping = parse_mapping(t);
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    try {
      spec.signature_views.push_back(mapping.pose(decode_aila_laine_signature(sigs[i])));
    } catch (const InputError& e) {
      t.fail(key, many ? fmt::format("element {}: {}", i, e.what()) : std::string(e.what()));
    }
  }
}

}  // namespace

CameraSpec parse_camera_spec(ConfigTable& t) {
  CameraSpec spec;
  const std::string type = t.get_choice("type", "static", {"static", "keyframes", "orbit", "signature"});
  spec.frames = int(t.get_int("frames", kDefaultFrames, 1, kMaxFrames));
  // Each type reads its keys, then unknown ones are rejected (finish) before the path is checked,
  // so that a misspelt key is reported as such rather than as a consequence of its default.
  if (type == "static") {
    spec.type = CameraPathType::static_view;
    spec.view = read_view(t);
  } else if (type == "keyframes") {
    spec.type = CameraPathType::keyframes;
    parse_keyframes(t, spec);
  } else if (type == "orbit") {
    spec.type = CameraPathType::orbit;
    parse_orbit(t, spec);
  } else {
    spec.type = CameraPathType::signature;
    parse_signature(t, spec);
  }
  t.finish();
  spec.site = t.site();
  check_camera_spec(spec);
  return spec;
}

}  // namespace oqbench
