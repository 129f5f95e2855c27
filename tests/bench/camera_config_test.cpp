// [camera] sections: every type, defaults, and errors that name the key (unknown key, wrong type,
// bad value). Also parses the [camera] section of every shipped config.
#include "bench/camera_config.hpp"
#include "bench/camera_build.hpp"
#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/camera/frame_mapping.hpp"
#include "renderer/camera/keyframe_path.hpp"
#include "renderer/camera/view_sequence_path.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <memory>
#include <string>

namespace oqbench {
namespace {

// Keeps the parsed document alive while the ConfigTable points into it.
struct Doc {
  toml::table root;
  std::unique_ptr<ConfigTable> camera;
};

std::unique_ptr<Doc> doc(const std::string& text) {
  auto d = std::make_unique<Doc>();
  d->root = toml::parse(text, std::string_view("test.toml"));
  const toml::table* cam = d->root["camera"].as_table();
  static const toml::table empty;
  d->camera = std::make_unique<ConfigTable>(cam ? *cam : empty, "camera", "test.toml");
  return d;
}

std::unique_ptr<CameraPath> parse(const std::string& text) {
  auto d = doc(text);
  return make_camera_path(parse_camera_spec(*d->camera));
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(CameraConfig, DefaultsToAStaticViewOfFiftyFrames) {
  const auto path = parse("[camera]\n");
  EXPECT_EQ(path->frames(), 50);
  const CameraPose p = path->at(49);
  const CameraPose def;
  EXPECT_EQ(p.position, def.position);
  EXPECT_EQ(p.forward, def.forward);
  EXPECT_EQ(p.up, def.up);
  EXPECT_EQ(p.fov_y_deg, def.fov_y_deg);
  EXPECT_EQ(p.near, def.near);
  EXPECT_EQ(p.far, def.far);
}

TEST(CameraConfig, StaticView) {
  const auto path = parse(R"(
[camera]
type = "static"
frames = 7
position = [1, 2, 3]
look_at = [1, 2, 0]
up = [0, 1, 0]
fov = 45
near = 0.5
far = 80
)");
  ASSERT_EQ(path->frames(), 7);
  const CameraPose p = path->at(6);
  EXPECT_EQ(p.position, glm::vec3(1, 2, 3));
  EXPECT_EQ(p.forward, glm::vec3(0, 0, -3));
  EXPECT_EQ(p.fov_y_deg, 45.f);
  EXPECT_EQ(p.near, 0.5f);
  EXPECT_EQ(p.far, 80.f);
  EXPECT_EQ(parse("[camera]\nforward = [1, 0, 0]\n")->at(0).forward, glm::vec3(1, 0, 0));
}

TEST(CameraConfig, ErrorsNameTheKey) {
  EXPECT_CONTAINS(error_of("[camera]\nradius = 3\n"), "camera.radius: unknown key");  // an orbit key
  EXPECT_CONTAINS(error_of("[camera]\nfov = \"wide\"\n"), "camera.fov: expected a number");
  EXPECT_CONTAINS(error_of("[camera]\nframes = 2.5\n"), "camera.frames: expected an integer");
  EXPECT_CONTAINS(error_of("[camera]\nframes = 0\n"), "camera.frames");
  EXPECT_CONTAINS(error_of("[camera]\ntype = \"spline\"\n"), "camera.type: 'spline' is not one of");
  EXPECT_CONTAINS(error_of("[camera]\nposition = [1, 2]\n"), "camera.position: expected an array of 3 numbers");
  EXPECT_CONTAINS(error_of("[camera]\nfov = 180\n"), "camera.fov");
  EXPECT_CONTAINS(error_of("[camera]\nnear = 0\n"), "camera.near: must be > 0");
  EXPECT_CONTAINS(error_of("[camera]\nnear = 5\nfar = 1\n"), "camera.far: must be greater than near");
  EXPECT_CONTAINS(error_of("[camera]\nlook_at = [0, 0, 0]\n"), "camera.look_at: equals position");
  EXPECT_CONTAINS(error_of("[camera]\nlook_at = [0, 0, 1]\nforward = [0, 0, 1]\n"), "camera.forward: give either");
  EXPECT_CONTAINS(error_of("[camera]\nup = [0, 0, 0]\n"), "camera.up: must not be the zero vector");
  // File, line and column of the offending key.
  EXPECT_CONTAINS(error_of("[camera]\n\nfov = \"wide\"\n"), "test.toml:3:");
}

TEST(CameraConfig, KeyframesEvenlySpacedAndInherited) {
  const auto path = parse(R"(
[camera]
type = "keyframes"
frames = 9
fov = 50
up = [0, 1, 0]
[[camera.keyframes]]
position = [0, 1, 0]
look_at = [0, 1, -10]
[[camera.keyframes]]
position = [2, 1, -2]
[[camera.keyframes]]
position = [4, 1, -2]
look_at = [10, 1, -2]
fov = 70
)");
  ASSERT_EQ(path->frames(), 9);
  const auto* kp = dynamic_cast<const KeyframePath*>(path.get());
  ASSERT_NE(kp, nullptr);
  ASSERT_EQ(kp->keyframes().size(), 3u);
  EXPECT_EQ(kp->keyframes()[1].view.look_at, glm::dvec3(0, 1, -10));  // inherited from keyframe 0
  EXPECT_EQ(kp->keyframes()[1].view.fov_y_deg, 50.f);                 // from [camera]
  EXPECT_EQ(path->at(0).position, glm::vec3(0, 1, 0));
  EXPECT_EQ(path->at(4).position, glm::vec3(2, 1, -2));  // keyframe 1 at the middle frame
  EXPECT_EQ(path->at(8).position, glm::vec3(4, 1, -2));
  EXPECT_EQ(path->at(8).fov_y_deg, 70.f);
}

TEST(CameraConfig, KeyframeTimesAndForwardDirections) {
  const auto path = parse(R"(
[camera]
type = "keyframes"
frames = 11
[[camera.keyframes]]
time = 0
position = [0, 0, 0]
forward = [0, 0, -1]
[[camera.keyframes]]
time = 1
position = [1, 0, 0]
forward = [1, 0, 0]
[[camera.keyframes]]
time = 10
position = [2, 0, 0]
)");
  EXPECT_EQ(path->at(1).position, glm::vec3(1, 0, 0));  // frame 1 is at time 1
  EXPECT_NEAR(glm::dot(glm::normalize(path->at(1).forward), glm::vec3(1, 0, 0)), 1.f, 1e-6f);
  EXPECT_NEAR(glm::dot(glm::normalize(path->at(0).forward), glm::vec3(0, 0, -1)), 1.f, 1e-6f);
}

TEST(CameraConfig, KeyframeErrorsNameTheKeyframe) {
  const std::string head = "[camera]\ntype = \"keyframes\"\n";
  EXPECT_CONTAINS(error_of(head), "camera.keyframes: type = \"keyframes\" needs at least 2");
  EXPECT_CONTAINS(error_of(head + "[[camera.keyframes]]\ntime = 0\n[[camera.keyframes]]\nposition = [1, 0, 0]\n"),
                  "camera.keyframes[1].time: is given for some keyframes");
  EXPECT_CONTAINS(
      error_of(head + "[[camera.keyframes]]\ntime = 1\n[[camera.keyframes]]\ntime = 1\nposition = [1, 0, 0]\n"),
      "camera.keyframes[1].time: 1 must be greater");
  EXPECT_CONTAINS(error_of(head + "[[camera.keyframes]]\nspeed = 1\n[[camera.keyframes]]\nposition = [1, 0, 0]\n"),
                  "camera.keyframes[0].speed: unknown key");
  EXPECT_CONTAINS(error_of(head + "[[camera.keyframes]]\n[[camera.keyframes]]\nfov = -1\n"), "camera.keyframes[1].fov");
  EXPECT_CONTAINS(error_of(head + "keyframes = 3\n"), "camera.keyframes: expected an array of tables");
  EXPECT_CONTAINS(
      error_of(head + "[[camera.keyframes]]\nlook_at = [0, 0, 5]\n[[camera.keyframes]]\nposition = [0, 0, 5]\n"),
      "camera.keyframes[1].look_at: equals position");
}

TEST(CameraConfig, Orbit) {
  const auto path = parse(R"(
[camera]
type = "orbit"
frames = 5
center = [0, 1, 0]
radius = 2
height = 0.5
start_angle = 0
end_angle = 360
look_at = [0, 0, 0]
fov = 40
)");
  ASSERT_EQ(path->frames(), 5);
  EXPECT_NEAR(path->at(0).position.x, 2.f, 1e-6f);
  EXPECT_NEAR(path->at(0).position.y, 1.5f, 1e-6f);
  EXPECT_NEAR(path->at(4).position.x, 2.f, 1e-5f);  // full circle
  EXPECT_EQ(path->at(2).fov_y_deg, 40.f);
  EXPECT_CONTAINS(error_of("[camera]\ntype = \"orbit\"\nradius = -1\n"), "camera.radius: must be > 0");
  EXPECT_CONTAINS(error_of("[camera]\ntype = \"orbit\"\nposition = [1, 1, 1]\n"), "camera.position: unknown key");
  EXPECT_CONTAINS(error_of("[camera]\ntype = \"orbit\"\nheight = true\n"), "camera.height: expected a number");
}

const char* kSibenik0 = "ytIa02G35kz1i:ZZ/0//iSay/5W6Ex19///c/05frY109Qx7w////m100";
const char* kSibenik1 = ":Wp802ACAD/2x9OQ/0/waE8z/IOKbx/9///c/05frY109Qx7w////m100";

TEST(CameraConfig, SignaturesWithAFrameMapping) {
  const auto path = parse(std::string(R"(
[camera]
type = "signature"
frames = 4
signatures = [")") + kSibenik0 +
                          "\", \"" + kSibenik1 + R"("]
axes = ["x", "z", "-y"]
scale = 2
translate = [0, -10, 0]
)");
  ASSERT_EQ(path->frames(), 4);
  const AilaLaineView v = decode_aila_laine_signature(kSibenik0);
  const CameraPose p = path->at(1);
  EXPECT_EQ(p.position, glm::vec3(2 * v.position.x, 2 * v.position.z - 10, -2 * v.position.y));
  EXPECT_EQ(p.forward, glm::vec3(v.forward.x, v.forward.z, -v.forward.y));
  EXPECT_EQ(p.up, glm::vec3(0, 1, 0));
  EXPECT_FLOAT_EQ(p.near, 2 * v.near);
  EXPECT_NE(path->at(2).position, p.position);  // frames 2-3 show the second view
  // One signature, identity mapping by default.
  const auto one = parse(std::string("[camera]\ntype = \"signature\"\nsignature = \"") + kSibenik0 + "\"\n");
  EXPECT_EQ(one->frames(), 50);
  EXPECT_EQ(one->at(0).position, v.position);
}

TEST(CameraConfig, SignatureErrorsNameTheKeyAndCharacter) {
  const std::string head = "[camera]\ntype = \"signature\"\n";
  std::string bad = kSibenik1;
  bad[3] = '!';
  const std::string e = error_of(head + "signatures = [\"" + std::string(kSibenik0) + "\", \"" + bad + "\"]\n");
  EXPECT_CONTAINS(e, "camera.signatures: element 1: Aila-Laine signature: invalid character '!' at position 4");
  EXPECT_CONTAINS(error_of(head), "camera.signatures: type = \"signature\" needs");
  EXPECT_CONTAINS(error_of(head + "signatures = [1]\n"), "camera.signatures: expected an array of strings");
  EXPECT_CONTAINS(error_of(head + "signature = \"" + std::string(kSibenik0) + "\"\naxes = [\"x\", \"y\"]\n"),
                  "camera.axes: expected 3");
  EXPECT_CONTAINS(error_of(head + "signature = \"" + std::string(kSibenik0) + "\"\naxes = [\"x\", \"y\", \"y\"]\n"),
                  "camera.axes: frame mapping: source axis y is used twice");
  EXPECT_CONTAINS(error_of(head + "signature = \"" + std::string(kSibenik0) + "\"\nscale = 0\n"),
                  "camera.scale: must be > 0");
  EXPECT_CONTAINS(error_of(head + "signature = \"" + std::string(kSibenik0) + "\"\nframes = 1\nsignatures = []\n"),
                  "camera.signatures: give either");
  EXPECT_CONTAINS(
      error_of(head + "frames = 1\nsignatures = [\"" + std::string(kSibenik0) + "\", \"" + kSibenik1 + "\"]\n"),
      "camera.frames:");
  EXPECT_CONTAINS(error_of(head + "signature = \"" + std::string(kSibenik0) + "\"\nfov = 30\n"),
                  "camera.fov: unknown key");
}

TEST(CameraConfig, OmittedViewKeysComeFromTheGivenDefaults) {
  CameraPose scene_view;
  scene_view.position = {5, 6, 7};
  scene_view.forward = {1, 0, 0};
  scene_view.fov_y_deg = 35.f;
  scene_view.near = 0.25f;
  scene_view.far = 9000.f;
  auto d = doc("[camera]\ntype = \"static\"\nfov = 20\n");
  const CameraPose p = make_camera_path(parse_camera_spec(*d->camera), scene_view)->at(0);
  EXPECT_EQ(p.position, scene_view.position);
  EXPECT_EQ(p.forward, scene_view.forward);
  EXPECT_EQ(p.fov_y_deg, 20.f);
  EXPECT_EQ(p.near, 0.25f);
  EXPECT_EQ(p.far, 9000.f);
  auto o = doc("[camera]\ntype = \"orbit\"\nradius = 3\n");
  EXPECT_EQ(make_camera_path(parse_camera_spec(*o->camera), scene_view)->at(0).far, 9000.f);
}

// What only the scene's own view makes wrong is found once it is given, and still names the key;
// what the section alone makes wrong is found when it is read.
TEST(CameraConfig, ChecksThatNeedTheScenesViewWaitForIt) {
  CameraPose scene_view;
  scene_view.position = {0, 0, 5};
  scene_view.near = 2.f;
  scene_view.far = 100.f;
  auto d = doc("[camera]\nlook_at = [0, 0, 5]\nfar = 1\n");  // far < the scene's near; look_at at its position
  const CameraSpec spec = parse_camera_spec(*d->camera);     // nothing wrong without the scene
  try {
    make_camera_path(spec, scene_view);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "camera.far: must be greater than near = 2 (got 1)");
  }
  auto all = doc("[camera]\nposition = [1, 1, 1]\nlook_at = [1, 1, 1]\nup = [0, 1, 0]\nfov = 40\nnear = 1\nfar = 9\n");
  EXPECT_THROW(parse_camera_spec(*all->camera), InputError);  // takes nothing from the scene: checked whole
  auto clip = doc("[camera]\nnear = 5\nfar = 1\n");
  EXPECT_THROW(parse_camera_spec(*clip->camera), InputError);  // both given
  auto orbit = doc("[camera]\ntype = \"orbit\"\nradius = 2\n");
  const CameraSpec o = parse_camera_spec(*orbit->camera);
  EXPECT_EQ(make_camera_path(o, scene_view)->at(0).near, 2.f);
}

TEST(CameraConfig, KeyframesGivenByADirectionLookOneMeanStepAhead) {
  auto d = doc(R"(
[camera]
type = "keyframes"
frames = 2
[[camera.keyframes]]
position = [0, 0, 0]
forward = [0, 0, -2]
[[camera.keyframes]]
position = [3, 0, 4]
look_at = [3, 0, 0]
)");
  const auto path = make_camera_path(parse_camera_spec(*d->camera));
  const auto* kp = dynamic_cast<const KeyframePath*>(path.get());
  ASSERT_NE(kp, nullptr);
  EXPECT_EQ(kp->look_at_points()[0], glm::dvec3(0, 0, -5));  // one step of length 5 along -z
  EXPECT_EQ(kp->look_at_points()[1], glm::dvec3(3, 0, 0));
}

// Every shipped config's [camera] section parses (scene files are not needed for that).
TEST(CameraConfig, ShippedConfigsParse) {
  const std::filesystem::path dir = test::source_dir() / "configs";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no configs folder";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    toml::table root = toml::parse_file(entry.path().string());
    const toml::table* cam = root["camera"].as_table();
    if (!cam) continue;
    ConfigTable t(*cam, "camera", entry.path().string());
    const auto path = make_camera_path(parse_camera_spec(t));
    EXPECT_GE(path->frames(), 1);
    ++n;
  }
  EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace oqbench
