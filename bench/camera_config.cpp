#include "bench/camera_config.hpp"

#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/camera/frame_mapping.hpp"
#include "renderer/camera/keyframe_path.hpp"
#include "renderer/camera/orbit_path.hpp"
#include "renderer/camera/static_path.hpp"
#include "renderer/camera/view_sequence_path.hpp"
#include "renderer/core/coordinate_range.hpp"

#include <fmt/format.h>

#include <array>

namespace oqbench {

namespace {

constexpr int kDefaultFrames = 50;
constexpr long long kMaxFrames = 10'000'000;

// A view as the config describes it: a look-at point or a direction.
struct ViewSpec {
  glm::dvec3 position{0.0};
  bool has_look_at = false;
  glm::dvec3 look_at{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0};
  glm::vec3 up{0.f, 1.f, 0.f};
  float fov = 60.f;
  float near = 0.01f;
  float far = 1000.f;
};

ViewSpec view_of(const CameraPose& p) {
  ViewSpec v;
  v.position = glm::dvec3(p.position);
  v.forward = glm::dvec3(p.forward);
  v.up = p.up;
  v.fov = p.fov_y_deg;
  v.near = p.near;
  v.far = p.far;
  return v;
}

glm::vec3 nonzero_vec3(ConfigTable& t, std::string_view key, const glm::vec3& def) {
  const glm::vec3 v = t.get_vec3(key, def);
  if (glm::length(v) <= 0.f) t.fail(key, "must not be the zero vector");
  return v;
}

float fov_of(ConfigTable& t, float def) {
  const double fov = t.get_double("fov", def);
  if (!(fov > 0.0 && fov < 180.0))
    t.fail("fov", fmt::format("{} is not a vertical field of view in (0, 180) degrees", fov));
  return float(fov);
}

void read_clip(ConfigTable& t, float& near, float& far) {
  const double n = t.get_double("near", near);
  if (!(n > 0.0)) t.fail("near", fmt::format("must be > 0 (got {})", n));
  const double f = t.get_double("far", far);
  if (!(f > n)) t.fail("far", fmt::format("must be greater than near = {} (got {})", n, f));
  near = float(n);
  far = float(f);
}

// position, look_at | forward, up, fov, near, far; absent keys keep the values of `def`.
ViewSpec read_view(ConfigTable& t, const ViewSpec& def) {
  ViewSpec v = def;
  v.position = glm::dvec3(t.get_vec3("position", glm::vec3(def.position)));
  if (t.has("look_at") && t.has("forward")) t.fail("forward", "give either look_at or forward, not both");
  if (t.has("look_at")) {
    v.has_look_at = true;
    v.look_at = glm::dvec3(t.get_vec3("look_at", glm::vec3(def.look_at)));
  } else if (t.has("forward")) {
    v.has_look_at = false;
    v.forward = glm::dvec3(nonzero_vec3(t, "forward", glm::vec3(def.forward)));
  }
  v.up = nonzero_vec3(t, "up", def.up);
  v.fov = fov_of(t, def.fov);
  read_clip(t, v.near, v.far);
  return v;
}

std::unique_ptr<CameraPath> parse_static(ConfigTable& t, int frames, const CameraPose& defaults) {
  const ViewSpec v = read_view(t, view_of(defaults));
  t.finish();
  CameraPose p;
  p.position = glm::vec3(v.position);
  p.forward = glm::vec3(v.has_look_at ? v.look_at - v.position : v.forward);
  if (glm::length(p.forward) <= 0.f) t.fail("look_at", "equals position: the camera would look nowhere");
  p.up = v.up;
  p.fov_y_deg = v.fov;
  p.near = v.near;
  p.far = v.far;
  return std::make_unique<StaticPath>(p, frames);
}

std::unique_ptr<CameraPath> parse_keyframes(ConfigTable& t, int frames, const CameraPose& defaults) {
  const ViewSpec first = read_view(t, view_of(defaults));
  std::vector<ConfigTable> tables = t.tables("keyframes");
  if (tables.size() < 2)
    t.fail("keyframes", fmt::format("type = \"keyframes\" needs at least 2 [[camera.keyframes]] tables (got {}); "
                                    "use type = \"static\" for one view",
                                    tables.size()));
  std::size_t timed = 0;
  for (const ConfigTable& k : tables) timed += k.has("time") ? 1 : 0;

  std::vector<ViewSpec> views;
  std::vector<Keyframe> keys;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    ConfigTable& k = tables[i];
    views.push_back(read_view(k, i == 0 ? first : views.back()));
    Keyframe key;
    if (timed == 0) {
      key.time = double(i);  // evenly spaced
    } else {
      if (!k.has("time")) k.fail("time", "is given for some keyframes but not this one: give it for all or none");
      key.time = k.get_double("time", 0.0);
      if (i > 0 && !(key.time > keys.back().time))
        k.fail("time",
               fmt::format("{} must be greater than the previous keyframe's time {}", key.time, keys.back().time));
    }
    k.finish();
    keys.push_back(key);
  }
  // A keyframe given by a direction looks at a point one mean keyframe step ahead, so that look-at
  // points and positions are interpolated at comparable scales.
  double path_length = 0.0;
  for (std::size_t i = 1; i < views.size(); ++i) path_length += glm::length(views[i].position - views[i - 1].position);
  const double reach = path_length > 0.0 ? path_length / double(views.size() - 1) : 1.0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const ViewSpec& v = views[i];
    Keyframe& key = keys[i];
    key.position = v.position;
    key.look_at = v.has_look_at ? v.look_at : v.position + reach * glm::normalize(v.forward);
    if (v.has_look_at && glm::length(v.look_at - v.position) <= 0.0)
      tables[i].fail("look_at", "equals position: the camera would look nowhere");
    key.up = v.up;
    key.fov_y_deg = v.fov;
    key.near = v.near;
    key.far = v.far;
  }
  t.finish();
  try {
    return std::make_unique<KeyframePath>(std::move(keys), frames);
  } catch (const InputError& e) {
    t.fail("keyframes", e.what());
  }
}

std::unique_ptr<CameraPath> parse_orbit(ConfigTable& t, int frames, const CameraPose& defaults) {
  Orbit o;
  o.up = defaults.up;
  o.fov_y_deg = defaults.fov_y_deg;
  o.near = defaults.near;
  o.far = defaults.far;
  o.center = t.get_vec3("center", o.center);
  const double radius = t.get_double("radius", o.radius);
  if (!(radius > 0.0)) t.fail("radius", fmt::format("must be > 0 (got {})", radius));
  o.radius = float(radius);
  o.height = float(t.get_double("height", o.height));
  o.start_deg = float(t.get_double("start_angle", o.start_deg));
  o.end_deg = float(t.get_double("end_angle", o.end_deg));
  o.up = nonzero_vec3(t, "up", o.up);
  o.look_at = t.get_vec3("look_at", o.center);
  o.fov_y_deg = fov_of(t, o.fov_y_deg);
  read_clip(t, o.near, o.far);
  t.finish();
  try {
    return std::make_unique<OrbitPath>(o, frames);
  } catch (const InputError& e) {
    t.fail("look_at", e.what());  // the only pose left to fail: look_at on the circle
  }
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

std::unique_ptr<CameraPath> parse_signature(ConfigTable& t, int frames) {
  if (t.has("signature") && t.has("signatures")) t.fail("signatures", "give either signature or signatures, not both");
  const bool many = !t.has("signature");
  const std::string key = many ? "signatures" : "signature";
  const std::vector<std::string> sigs =
      many ? t.get_strings("signatures", {}) : std::vector<std::string>{t.get_string("signature", "")};
  if (sigs.empty()) t.fail(key, "type = \"signature\" needs signature = \"...\" or signatures = [\"...\", ...]");
  const FrameMapping mapping = parse_mapping(t);
  std::vector<CameraPose> views;
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    try {
      views.push_back(mapping.pose(decode_aila_laine_signature(sigs[i])));
    } catch (const InputError& e) {
      t.fail(key, many ? fmt::format("element {}: {}", i, e.what()) : std::string(e.what()));
    }
  }
  t.finish();
  try {
    return std::make_unique<ViewSequencePath>(std::move(views), frames);
  } catch (const InputError& e) {
    t.fail("frames", e.what());
  }
}

}  // namespace

std::unique_ptr<CameraPath> parse_camera_config(ConfigTable& t) { return parse_camera_config(t, CameraPose{}); }

std::unique_ptr<CameraPath> parse_camera_config(ConfigTable& t, const CameraPose& defaults) {
  const std::string type = t.get_choice("type", "static", {"static", "keyframes", "orbit", "signature"});
  const int frames = int(t.get_int("frames", kDefaultFrames, 1, kMaxFrames));
  // Each parser reads its keys, rejects unknown ones (finish) and only then builds the path, so a
  // misspelt key is reported as such rather than as a consequence of its default.
  if (type == "static") return parse_static(t, frames, defaults);
  if (type == "keyframes") return parse_keyframes(t, frames, defaults);
  if (type == "orbit") return parse_orbit(t, frames, defaults);
  return parse_signature(t, frames);
}

std::unique_ptr<CameraPath> default_camera_path(const CameraPose& pose, int frames) {
  return std::make_unique<StaticPath>(pose, frames);
}

void check_camera_range(const CameraPath& path, const std::string& where) {
  for (int f = 0; f < path.frames(); ++f) {
    const glm::vec3 p = path.at(f).position;
    if (!within_coordinate_range(p))
      throw InputError(
          fmt::format("{}: camera: the position in frame {} ({:.3g}, {:.3g}, {:.3g}) is beyond "
                      "+-{:.0e}, the range within which every ray stays valid for Embree",
                      where, f, p.x, p.y, p.z, double(kMaxCoordinate)));
  }
}

}  // namespace oqbench
