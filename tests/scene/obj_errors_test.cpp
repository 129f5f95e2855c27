// Malformed input: every case is an oqbench::InputError whose message names the file and the line.
#include "renderer/scene/obj_loader.hpp"

#include "renderer/core/errors.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <lzma.h>

#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

namespace oqbench {
namespace {

// A fresh folder per test for the files it writes.
class ObjErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("oq_scene_") + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  // The message of the InputError that loading `file` throws ("" if none).
  static std::string error_of(const std::filesystem::path& file) {
    try {
      load_obj(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;
};

constexpr const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

struct BadCase {
  const char* what;
  std::string text;
  int line;
  const char* message;  // the text after "<file>:<line>: "
};

TEST_F(ObjErrors, MalformedObjLinesNameFileAndLine) {
  const std::string t = kTriangle;
  const std::vector<BadCase> cases = {
      {"zero index", t + "f 0 1 2\n", 4, "face corner '0': vertex index 0 is invalid (OBJ indices start at 1)"},
      {"index past the end", t + "f 1 2 4\n", 4,
       "face corner '4': vertex index 4 is out of range (the file has 3 'v' lines)"},
      {"relative index before the start", t + "f -1 -2 -4\n", 4,
       "face corner '-4': relative vertex index -4 reaches before the first one (3 'v' lines so far)"},
      {"relative index counts from its line", "v 0 0 0\nf -1 -1 -2\nv 1 0 0\nv 0 1 0\n", 2,
       "face corner '-2': relative vertex index -2 reaches before the first one (1 'v' lines so far)"},
      {"texcoord index past the end", t + "vt 0 0\nf 1/1 2/1 3/2\n", 5,
       "face corner '3/2': texture coordinate index 2 is out of range (the file has 1 'vt' lines)"},
      {"normal index past the end", t + "vn 0 0 1\nf 1//1 2//1 3//5\n", 5,
       "face corner '3//5': normal index 5 is out of range (the file has 1 'vn' lines)"},
      {"zero normal index", t + "vn 0 0 1\nf 1//1 2//0 3//1\n", 5,
       "face corner '2//0': normal index 0 is invalid (OBJ indices start at 1)"},
      {"huge index", t + "f 1 2 99999999999\n", 4,
       "face corner '99999999999': vertex index 99999999999 is out of range"},
      {"index not a number", t + "f 1 2 x\n", 4, "face corner 'x': vertex index 'x' is not an integer"},
      {"index with junk", t + "f 1 2 3a\n", 4, "face corner '3a': vertex index '3a' is not an integer"},
      {"corner without vertex", t + "f 1 2 /1\n", 4, "face corner '/1' has no vertex index"},
      {"corner with trailing slash", t + "vt 0 0\nf 1/ 2/1 3/1\n", 5,
       "face corner '1/' has an empty texture coordinate index"},
      {"corner with empty normal", t + "vt 0 0\nf 1/1/ 2/1 3/1\n", 5, "face corner '1/1/' has an empty normal index"},
      {"corner with 4 parts", t + "f 1 2 3/1/1/1\n", 4, "face corner '3/1/1/1' has more than 3 parts"},
      {"two-vertex face", t + "f 1 2\n", 4, "face has 2 vertices (needs at least 3)"},
      {"empty face", t + "f\n", 4, "face has 0 vertices (needs at least 3)"},
      {"NaN coordinate", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", 2, "'v' line: value 'nan' is not finite"},
      {"inf coordinate", "v 0 0 0\nv -inf 0 0\nv 0 1 0\nf 1 2 3\n", 2, "'v' line: value '-inf' is not finite"},
      {"unparsable coordinate", "v 0 0 0\nv 1 0 0\nv 0 1,5 0\nf 1 2 3\n", 3, "'v' line: value '1,5' is not a number"},
      {"coordinate beyond float", "v 1e39 0 0\n" + t + "f 1 2 3\n", 1, "'v' line: value '1e39' is out of float range"},
      {"two coordinates", "v 0 0\n" + t + "f 2 3 4\n", 1, "'v' line needs 3 numbers, has 2"},
      {"NaN normal", t + "vn 0 NaN 1\nf 1 2 3\n", 4, "'vn' line: value 'NaN' is not finite"},
      {"bad texcoord", t + "vt 0 zero\nf 1 2 3\n", 4, "'vt' line: value 'zero' is not a number"},
      {"CRLF line count", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 9\r\n", 4,
       "face corner '9': vertex index 9 is out of range (the file has 3 'v' lines)"},
      {"lone CR line count", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 0\r", 4,
       "face corner '0': vertex index 0 is invalid (OBJ indices start at 1)"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    const std::filesystem::path file = write("bad.obj", c.text);
    EXPECT_EQ(error_of(file), file.string() + ":" + std::to_string(c.line) + ": " + c.message);
  }
}

TEST_F(ObjErrors, MissingUnreadableAndEmptyFiles) {
  const std::filesystem::path missing = dir_ / "nothere.obj";
  EXPECT_EQ(error_of(missing), missing.string() + ": file not found");
  std::filesystem::create_directories(dir_ / "folder.obj");
  EXPECT_EQ(error_of(dir_ / "folder.obj"), (dir_ / "folder.obj").string() + ": is a directory, not a file");
  const std::filesystem::path empty = write("empty.obj", "# nothing\nv 0 0 0\n");
  EXPECT_EQ(error_of(empty), empty.string() + ": no faces ('f' lines)");
}

TEST_F(ObjErrors, CorruptXz) {
  const std::filesystem::path file = write("broken.obj.xz", "this is not xz data");
  EXPECT_EQ(error_of(file), file.string() + ": not in xz format");
}

TEST_F(ObjErrors, LinesInsideXzFilesAreCountedInTheDecompressedText) {
  const std::string text = std::string(kTriangle) + "f 1 2 7\n";
  std::vector<std::uint8_t> xz(text.size() + 1024);
  std::size_t size = 0;
  ASSERT_EQ(lzma_easy_buffer_encode(6, LZMA_CHECK_CRC64, nullptr, reinterpret_cast<const std::uint8_t*>(text.data()),
                                    text.size(), xz.data(), &size, xz.size()),
            LZMA_OK);
  const std::filesystem::path file = write("packed.obj.xz", std::string(xz.begin(), xz.begin() + std::ptrdiff_t(size)));
  EXPECT_EQ(error_of(file),
            file.string() + ":4: face corner '7': vertex index 7 is out of range (the file has 3 'v' lines)");
  // A truncated stream is an error too, not a short scene.
  const std::filesystem::path cut = write("cut.obj.xz", std::string(xz.begin(), xz.begin() + std::ptrdiff_t(size / 2)));
  EXPECT_EQ(error_of(cut), cut.string() + ": truncated xz data");
}

TEST_F(ObjErrors, MalformedMtlNamesTheMtlFileAndLine) {
  const std::string obj = "mtllib bad.mtl\n" + std::string(kTriangle) + "usemtl a\nf 1 2 3\n";
  const std::filesystem::path file = write("m.obj", obj);
  const struct {
    std::string mtl;
    int line;
    const char* message;
  } cases[] = {
      {"newmtl a\nKd 0.5 abc 0.1\n", 2, "'Kd' value 'abc' is not a number"},
      {"newmtl a\nKd 0.5 0.5\n", 2, "'Kd' needs 1 or 3 numbers, has 2"},
      {"# c\nnewmtl a\r\nNs\r\n", 3, "'Ns' needs a value"},
      {"newmtl a\nd nan\n", 2, "'d' value 'nan' is not finite"},
      {"newmtl a\n\nillum 2.5\n", 3, "'illum' value '2.5' is not an integer"},
      {"newmtl a\nTf 1e40\n", 2, "'Tf' value '1e40' is out of float range"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.mtl);
    const std::filesystem::path mtl = write("bad.mtl", c.mtl);
    EXPECT_EQ(error_of(file), mtl.string() + ":" + std::to_string(c.line) + ": " + c.message);
  }
}

// Every numeric field of the MTL within its range (docs/scenes.md, "Material values"): a value
// outside it is an error naming the file, line and field; the range's ends are accepted.
TEST_F(ObjErrors, PhysicallyInvalidMtlValuesNameTheFileLineAndField) {
  const std::string obj = "mtllib range.mtl\n" + std::string(kTriangle) + "usemtl a\nf 1 2 3\n";
  const std::filesystem::path file = write("r.obj", obj);
  const struct {
    const char* line;  // line 2 of the MTL, after "newmtl a"
    const char* message;
  } bad[] = {
      {"Kd -0.5 0 0", "'Kd' value '-0.5' is outside [0, 1] (a fraction of the light)"},
      {"Kd 0.2 0.3 1.5", "'Kd' value '1.5' is outside [0, 1] (a fraction of the light)"},
      {"Ka -1", "'Ka' value '-1' is outside [0, 1] (a fraction of the light)"},
      {"Ks 0 2 0", "'Ks' value '2' is outside [0, 1] (a fraction of the light)"},
      {"Tf -0.1", "'Tf' value '-0.1' is outside [0, 1] (a fraction of the light)"},
      {"Kt 1.01", "'Kt' value '1.01' is outside [0, 1] (a fraction of the light)"},
      {"Ke 0 -3 0", "'Ke' value '-3' is outside [0, inf) (emitted light is not negative)"},
      {"Ns -1", "'Ns' value '-1' is outside [0, inf) (a Phong exponent)"},
      {"Ni -1.5", "'Ni' value '-1.5' is outside [0.001, 10] (the MTL specification's range of an index of refraction)"},
      {"Ni 0", "'Ni' value '0' is outside [0.001, 10] (the MTL specification's range of an index of refraction)"},
      {"Ni 11", "'Ni' value '11' is outside [0.001, 10] (the MTL specification's range of an index of refraction)"},
      {"d 1.5", "'d' value '1.5' is outside [0, 1] (an opacity)"},
      {"d -0.01", "'d' value '-0.01' is outside [0, 1] (an opacity)"},
      {"Tr 2", "'Tr' value '2' is outside [0, 1] (a transparency)"},
      {"illum -1", "'illum' value '-1' is outside [0, 10] (the MTL illumination models)"},
      {"illum 11", "'illum' value '11' is outside [0, 10] (the MTL illumination models)"},
  };
  for (const auto& c : bad) {
    SCOPED_TRACE(c.line);
    const std::filesystem::path mtl = write("range.mtl", std::string("newmtl a\n") + c.line + "\n");
    EXPECT_EQ(error_of(file), mtl.string() + ":2: " + c.message);
  }
  // The ends of every range load.
  write("range.mtl",
        "newmtl a\nKa 0 0 0\nKd 1 1 1\nKs 0 1 0\nTf 1\nKe 0 1e30 0\nNs 0\nNi 0.001\nd 0\nTr 1\nillum 0\n"
        "newmtl b\nNi 10\nd 1\nTr 0\nillum 10\nNs 1e30\n");
  EXPECT_NO_THROW(load_obj(file));
}

TEST_F(ObjErrors, UnreadableMtlNamesTheMtllibLine) {
  const std::filesystem::path file = write("u.obj", "# x\nmtllib lib.mtl\n" + std::string(kTriangle) + "f 1 2 3\n");
  std::filesystem::create_directories(dir_ / "lib.mtl");
  EXPECT_EQ(error_of(file), file.string() + ":2: material library 'lib.mtl' cannot be read: " +
                                (dir_ / "lib.mtl").string() + ": is a directory, not a file");
}

}  // namespace
}  // namespace oqbench
