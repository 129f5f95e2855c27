// What a resume keeps of frames.csv: the rows of the frames run.json counts as done, whole lines
// only (a line cut by kill -9 and the rows of a later frame go), quoted fields read back.
#include "bench/run_resume.hpp"
#include "renderer/core/errors.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace oqbench {
namespace {

namespace fs = std::filesystem;

TEST(RunResume, KeepsWholeRowsOfTheDoneFrames) {
  const fs::path dir = fs::temp_directory_path() / "oqbench-test-resume";
  fs::create_directories(dir);
  const fs::path csv = dir / "frames.csv";
  {
    std::ofstream out(csv, std::ios::binary | std::ios::trunc);
    out << "scene,method,ray_type,bounce,frame,rays,cast_ms,hit_agreement,shadow_agreement,note\n"
        << "\"a,b\",oq,primary,0,0,100,1.5,0.99,,\n"
        << "\"a,b\",oq,shadow,0,0,50,0.5,,0.75,\"say \"\"hi\"\"\"\n"
        << "\"a,b\",oq,primary,0,1,100,2.5,1,,\n"
        << "\"a,b\",oq,primary,0,2,100,3.5,1,,\n"  // frame 2: not done
        << "\"a,b\",oq,shadow,0,2,5";              // cut by the kill
  }
  const std::vector<KeptRow> rows = keep_frames(csv, 2);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].method, "oq");
  EXPECT_EQ(rows[1].ray_type, "shadow");
  EXPECT_EQ(*rows[1].agreement, 0.75);  // a shadow row's agreement is its shadow_agreement
  EXPECT_EQ(rows[2].cast_ms, 2.5);
  EXPECT_EQ(rows[0].rays, 100u);
  std::ifstream in(csv);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);     // header + 3 rows, whole
  EXPECT_NE(text.find("say \"\"hi\"\"\""), std::string::npos);  // written back as it was
  EXPECT_THROW(keep_frames(dir / "missing.csv", 1), InputError);
}

TEST(RunResume, NothingToResumeWithoutARunJson) {
  EXPECT_THROW(plan_resume(fs::temp_directory_path() / "oqbench-no-such-run"), InputError);
}

}  // namespace
}  // namespace oqbench
