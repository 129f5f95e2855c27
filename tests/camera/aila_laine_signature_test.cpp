// The decoder against every decoded view listed in ../shared/cameras/aila-laine-2009.txt (copied
// here: the tests must not need /work/shared), malformed signatures, and the encoder.
#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/core/errors.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace oqbench {
namespace {

struct Listed {
  const char* name;
  const char* signature;
  glm::vec3 pos, fwd, up;
  float speed, fov, near, far;
  bool keep_aligned;
};

const std::vector<Listed>& listed() {
  static const std::vector<Listed> v = {
      {"conference 0",
       "6omr/04j3200bR6Z/0/3ZEAz/x4smy19///c/05frY109Qx7w////m100",
       {6.9742f, 8.7685f, 4.6396f},
       {0.7818f, 0.5406f, -0.3107f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"conference 1",
       "Lpmr/07k3200CS6Z/0/QqOIz1qfnsx19///c/05frY109Qx7w////m100",
       {6.9743f, 8.7686f, 4.6396f},
       {0.7708f, -0.6313f, -0.0855f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"conference 2",
       "Y1BR00IkZd/0aA9X/0/Gy8Px1ca7Tw19///c/05frY109Qx7w////m100",
       {15.3009f, 5.1987f, 4.3949f},
       {0.9982f, -0.0577f, -0.0154f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"conference 3",
       "XYDl00Gqv600byxY/00IQE4x/jN1jx/9///c/05frY109Qx7w////m100",
       {24.6216f, 9.9838f, 4.6211f},
       {0.0914f, 0.9952f, 0.0362f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"conference 4",
       "w:ie00yxXX00ND1b/03TZ6qy1egt3x/9///c/05frY109Qx7w////m100",
       {21.3608f, 17.781f, 4.8794f},
       {-0.9206f, -0.3892f, 0.0332f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"fairyforest 0",
       "cIxMx/sK/Ty/EFu3z/5m9mWx/YPA5z/8///m007toC10AnAHx///Uy200",
       {0.0556f, 0.2461f, 0.5767f},
       {0.0582f, 0.5116f, -0.8573f},
       {0, 1, 0},
       25.f,
       46.82645f,
       0.05f,
       500.f,
       true},
      {"fairyforest 1",
       "KI/Qz/zlsUy/TTy6z13BdCZy/LRxzy/8///m007toC10AnAHx///Uy200",
       {0.9376f, 0.2569f, -0.6246f},
       {-0.8657f, 0.2518f, 0.4326f},
       {0, 1, 0},
       25.f,
       46.82645f,
       0.05f,
       500.f,
       true},
      {"fairyforest 2",
       "mF5Gz1SuO1z/ZMooz11Q0bGz/CCNxx18///m007toC10AnAHx///Uy200",
       {-0.7828f, 0.5378f, -1.6506f},
       {0.6175f, -0.0936f, 0.7809f},
       {0, 1, 0},
       25.f,
       46.82645f,
       0.05f,
       500.f,
       true},
      {"fairyforest 3",
       "vH7Jy19GSHx/YN45x//P2Wpx1MkhWy18///m007toC10AnAHx///Uy200",
       {-0.2075f, 0.0503f, 0.0372f},
       {0.9603f, -0.1004f, -0.2604f},
       {0, 1, 0},
       25.f,
       46.82645f,
       0.05f,
       500.f,
       true},
      {"fairyforest 4",
       "ViGsx/KxTFz/Ypn8/05TJTmx1ljevx18///m007toC10AnAHx///Uy200",
       {0.1099f, 0.7734f, 2.6131f},
       {-0.0975f, -0.1152f, -0.9885f},
       {0, 1, 0},
       25.f,
       46.82645f,
       0.05f,
       500.f,
       true},
      {"sibenik 0",
       "ytIa02G35kz1i:ZZ/0//iSay/5W6Ex19///c/05frY109Qx7w////m100",
       {-19.1633f, -1.503f, 4.6976f},
       {0.9567f, 0.2876f, -0.045f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"sibenik 1",
       ":Wp802ACAD/2x9OQ/0/waE8z/IOKbx/9///c/05frY109Qx7w////m100",
       {-10.4591f, -2.9494f, 3.7756f},
       {0.8387f, 0.5407f, 0.0645f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"sibenik 2",
       "CFtpy/s6ea/28btX/0172CFy/K5g1z/9///c/05frY109Qx7w////m100",
       {0.4211f, -4.8323f, 4.4875f},
       {0.1667f, 0.4699f, 0.8669f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"sibenik 3",
       "steO/0TlN1z1tsDg/03InaMz/bqZxx/9///c/05frY109Qx7w////m100",
       {3.6669f, -0.5375f, 5.531f},
       {-0.746f, 0.6598f, 0.0897f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
      {"sibenik 4",
       "HJv//034:Rx1S4Xh/03dpXux1BVmGw/9///c/05frY109Qx7w////m100",
       {2.0579f, -0.0597f, 5.6935f},
       {-0.9934f, -0.1136f, 0.0123f},
       {0, 0, 1},
       5.f,
       73.73979f,
       0.01f,
       100.f,
       true},
  };
  return v;
}

// The listed values are rounded to 4 decimals (fov to 5).
constexpr float kTol = 1e-4f;

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << what << " component " << i;
}

std::string error_of(std::string_view sig) {
  try {
    decode_aila_laine_signature(sig);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AilaLaineSignature, DecodesEveryListedView) {
  ASSERT_EQ(listed().size(), 15u);
  for (const Listed& l : listed()) {
    SCOPED_TRACE(l.name);
    const AilaLaineView v = decode_aila_laine_signature(l.signature);
    expect_near(v.position, l.pos, kTol, "position");
    expect_near(v.forward, l.fwd, kTol, "forward");
    expect_near(v.up, l.up, 0.f, "up");
    EXPECT_NEAR(glm::length(v.forward), 1.f, 1e-6f);
    EXPECT_FLOAT_EQ(v.speed, l.speed);
    EXPECT_NEAR(v.fov, l.fov, 1e-5f);
    EXPECT_FLOAT_EQ(v.near, l.near);
    EXPECT_FLOAT_EQ(v.far, l.far);
    EXPECT_EQ(v.keep_aligned, l.keep_aligned);
  }
}

TEST(AilaLaineSignature, FovIsNinetyDegreesHorizontalAtFourThree) {
  // 73.73979 = 2 atan(3/4): the framework's conference/sibenik views are 90 degrees wide at 4:3.
  const AilaLaineView v = decode_aila_laine_signature(listed()[10].signature);
  EXPECT_NEAR(std::tan(glm::radians(double(v.fov)) / 2) * 4.0 / 3.0, 1.0, 1e-6);
}

TEST(AilaLaineSignature, AcceptsTheScriptsQuotingAndWhiteSpace) {
  const std::string sig = listed()[0].signature;
  const AilaLaineView a = decode_aila_laine_signature(sig);
  const AilaLaineView b = decode_aila_laine_signature("  \"" + sig + "\",\n");
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.forward, b.forward);
}

TEST(AilaLaineSignature, EncoderRoundTrips) {
  for (const Listed& l : listed()) {
    SCOPED_TRACE(l.name);
    const std::string sig = l.signature;
    const AilaLaineView v = decode_aila_laine_signature(sig);
    const std::string again = encode_aila_laine_signature(v);
    // Floats are bit patterns: the position (18 digits) and the last 25 digits come back exactly;
    // the directions were normalised by the decoder and may differ in the last bit.
    EXPECT_EQ(again.substr(0, 18), sig.substr(0, 18));
    EXPECT_EQ(again.substr(again.size() - 25), sig.substr(sig.size() - 25));
    const AilaLaineView w = decode_aila_laine_signature(again);
    expect_near(w.forward, v.forward, 1e-6f, "forward");
    expect_near(w.up, v.up, 0.f, "up");
  }
  AilaLaineView neg;
  neg.forward = glm::normalize(glm::vec3(-0.2f, -3.f, 0.5f));
  neg.up = glm::vec3(0.f, 0.f, -1.f);
  const AilaLaineView back = decode_aila_laine_signature(encode_aila_laine_signature(neg));
  expect_near(back.forward, neg.forward, 1e-6f, "negative y-major forward");
  expect_near(back.up, neg.up, 0.f, "aligned -z up");
}

TEST(AilaLaineSignature, NamesAnInvalidCharacterAndItsPosition) {
  std::string sig = listed()[10].signature;
  sig[8] = '#';  // inside position.y (characters 7-12)
  const std::string e = error_of(sig);
  EXPECT_NE(e.find("'#'"), std::string::npos) << e;
  EXPECT_NE(e.find("position 9"), std::string::npos) << e;
  EXPECT_NE(e.find("position.y"), std::string::npos) << e;

  sig = listed()[10].signature;
  sig[30] = ' ';
  EXPECT_NE(error_of(sig).find("position 31"), std::string::npos) << error_of(sig);
}

TEST(AilaLaineSignature, RejectsTruncatedAndOverlongSignatures) {
  const std::string sig = listed()[10].signature;
  const std::string cut = error_of(sig.substr(0, 40));
  EXPECT_NE(cut.find("ends after 40 characters"), std::string::npos) << cut;
  EXPECT_NE(cut.find("inside fov"), std::string::npos) << cut;
  const std::string extra = error_of(sig + "0");
  EXPECT_NE(extra.find("unexpected character '0' at position 58"), std::string::npos) << extra;
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("\"\",").find("empty"), std::string::npos);
}

TEST(AilaLaineSignature, RejectsOutOfRangeDigits) {
  std::string sig = listed()[10].signature;
  sig[5] = 'z';  // sixth digit of position.x: only 2 bits
  EXPECT_NE(error_of(sig).find("out of range"), std::string::npos) << error_of(sig);
  sig = listed()[10].signature;
  sig[18] = '2';  // forward's face: value 3 is no axis
  EXPECT_NE(error_of(sig).find("not a valid face of forward"), std::string::npos) << error_of(sig);
}

TEST(AilaLaineSignature, RejectsNonFiniteValues) {
  AilaLaineView v;
  v.fov = std::numeric_limits<float>::infinity();
  const std::string e = error_of(encode_aila_laine_signature(v));
  EXPECT_NE(e.find("fov"), std::string::npos) << e;
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
}

}  // namespace
}  // namespace oqbench
