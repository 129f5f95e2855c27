#include "bench/csv_schema.hpp"
#include "bench/csv_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace oqbench {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(Csv, ColumnsAreUniqueAndIncludeTheDocumentedOnes) {
  const auto& cols = csv_columns();
  std::set<std::string> s(cols.begin(), cols.end());
  EXPECT_EQ(s.size(), cols.size());
  for (const char* c : {"scene",
                        "method",
                        "ray_type",
                        "frame",
                        "width",
                        "height",
                        "rays",
                        "cast_ms",
                        "mrays_s",
                        "hits",
                        "clock",
                        "hit_agreement",
                        "triangle_agreement",
                        "shadow_agreement",
                        "rmse",
                        "psnr_db",
                        "pass_query_ms",
                        "queries",
                        "box_tests",
                        "tri_tests"})
    EXPECT_TRUE(s.contains(c)) << c;
}

TEST(Csv, RowsHaveOneFieldPerColumnAndStatsLandInTheirColumns) {
  const auto file = std::filesystem::temp_directory_path() / "oqbench-test.csv";
  {
    CsvWriter w(file);
    FrameRow r;
    r.scene = "a,b";  // needs quoting
    r.method = "truth";
    r.ray_type = "primary";
    r.rays = 2000;
    r.cast_ms = 1.0;
    r.stats.add("box_tests", 6000);
    r.stats.pass_ms["query"] = 0.25;
    r.hit_agreement = 1.0;
    w.write(r);
    w.flush();
  }
  std::ifstream in(file);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  const auto h = split(header);
  ASSERT_EQ(h.size(), csv_columns().size());
  ASSERT_EQ(row.rfind("\"a,b\",truth,primary", 0), 0u) << row;
  const auto f = split(row.substr(6));  // after the quoted scene
  ASSERT_EQ(f.size() + 1, h.size());
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] == name) return f[i - 1];
    return std::string("?");
  };
  EXPECT_EQ(col("mrays_s"), "2");
  EXPECT_EQ(col("box_tests"), "6000");
  EXPECT_EQ(col("box_tests_per_ray"), "3");
  EXPECT_EQ(col("pass_query_ms"), "0.25");
  EXPECT_EQ(col("shadow_agreement"), "");
  EXPECT_EQ(col("hit_agreement"), "1");
}

TEST(Csv, TheColumnsResumeReadsBackParseWhatTheyWrite) {
  FrameRow r;
  r.method = "oq";
  r.ray_type = "shadow";
  r.bounce = 2;
  r.frame = 17;
  r.rays = 123456789012ull;
  r.cast_ms = 1.25e-3;
  r.hit_agreement = 0.999877;
  std::set<std::string> read;
  for (const CsvColumn& c : csv_table()) {
    if (!c.parse) continue;
    read.insert(c.name);
    FrameRow back;
    c.parse(back, c.format(r));
    EXPECT_EQ(c.format(back), c.format(r)) << c.name;
  }
  EXPECT_EQ(read, (std::set<std::string>{"method", "ray_type", "bounce", "frame", "rays", "cast_ms", "hit_agreement",
                                         "shadow_agreement"}));
  FrameRow empty;
  csv_column("shadow_agreement").parse(empty, "");
  EXPECT_FALSE(empty.shadow_agreement);
  EXPECT_THROW(csv_column("bounce").parse(empty, "x"), std::logic_error);
  EXPECT_THROW(csv_column("no_such_column"), std::logic_error);
}

TEST(Csv, UnknownStatIsAProgrammingError) {
  const auto file = std::filesystem::temp_directory_path() / "oqbench-test2.csv";
  CsvWriter w(file);
  FrameRow r;
  r.stats.add("not_a_counter", 1);
  EXPECT_THROW(w.write(r), std::logic_error);
}

}  // namespace
}  // namespace oqbench
