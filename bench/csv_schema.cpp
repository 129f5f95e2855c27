#include "bench/csv_schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>

namespace oqbench {

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.6g}", v);
}

// Whether resume reads the column back (bench/run_resume.cpp).
enum class Resume { no, reads };

template <class Format, class Parse>
CsvColumn column(std::string name, Resume resume, Format format, Parse parse) {
  CsvColumn c{std::move(name), format, {}};
  if (resume == Resume::reads) c.parse = parse;
  return c;
}

CsvColumn text(const char* name, std::string FrameRow::*m, Resume resume = Resume::no) {
  return column(
      name, resume, [m](const FrameRow& r) { return r.*m; }, [m](FrameRow& r, const std::string& s) { r.*m = s; });
}

CsvColumn integer(const char* name, int FrameRow::*m, Resume resume = Resume::no) {
  return column(
      name, resume, [m](const FrameRow& r) { return std::to_string(r.*m); },
      [m](FrameRow& r, const std::string& s) { r.*m = std::stoi(s); });
}

CsvColumn count(const char* name, std::uint64_t FrameRow::*m, Resume resume = Resume::no) {
  return column(
      name, resume, [m](const FrameRow& r) { return std::to_string(r.*m); },
      [m](FrameRow& r, const std::string& s) { r.*m = std::stoull(s); });
}

CsvColumn number(const char* name, double FrameRow::*m, Resume resume = Resume::no) {
  return column(
      name, resume, [m](const FrameRow& r) { return num(r.*m); },
      [m](FrameRow& r, const std::string& s) { r.*m = std::stod(s); });
}

CsvColumn optional_number(const char* name, std::optional<double> FrameRow::*m, Resume resume = Resume::no) {
  return column(
      name, resume, [m](const FrameRow& r) { return r.*m ? num(*(r.*m)) : std::string(); },
      [m](FrameRow& r, const std::string& s) { r.*m = s.empty() ? std::nullopt : std::optional(std::stod(s)); });
}

CsvColumn derived(const char* name, std::function<std::string(const FrameRow&)> format) {
  return CsvColumn{name, std::move(format), {}};
}

// What the row measures, how long it took, and against truth.
std::vector<CsvColumn> row_columns() {
  using R = FrameRow;
  return {
      text("scene", &R::scene),
      text("method", &R::method, Resume::reads),
      text("ray_type", &R::ray_type, Resume::reads),
      integer("bounce", &R::bounce, Resume::reads),
      integer("frame", &R::frame, Resume::reads),
      integer("width", &R::width),
      integer("height", &R::height),
      count("rays", &R::rays, Resume::reads),
      count("hits", &R::hits),
      number("cast_ms", &R::cast_ms, Resume::reads),
      number("wall_ms", &R::wall_ms),
      derived("mrays_s", [](const R& r) { return num(r.mrays_s()); }),
      text("clock", &R::clock),
      number("build_ms", &R::build_ms),
      optional_number("hit_agreement", &R::hit_agreement, Resume::reads),
      optional_number("triangle_agreement", &R::triangle_agreement),
      optional_number("shadow_agreement", &R::shadow_agreement, Resume::reads),
      optional_number("rmse", &R::rmse),
      optional_number("psnr_db", &R::psnr_db),
      optional_number("frame_shadow_agreement", &R::frame_shadow_agreement),
      optional_number("frame_shadow_agreement_exact", &R::frame_shadow_agreement_exact),
      derived("wrong_hits", [](const R& r) { return r.wrong_hits ? std::to_string(*r.wrong_hits) : std::string(); }),
      optional_number("t_rel_err_max", &R::t_rel_err_max),
      optional_number("t_rel_err_mean", &R::t_rel_err_mean),
      optional_number("false_occlusion", &R::false_occlusion),
      optional_number("false_light", &R::false_light),
      optional_number("psnr_ref_db", &R::psnr_ref_db),
      optional_number("ref_false_occlusion", &R::ref_false_occlusion),
      optional_number("ref_false_light", &R::ref_false_light)};
}

// The method's own passes and counters (FrameStats), then the counters per ray, GPU memory, note.
void append_stats_columns(std::vector<CsvColumn>& c) {
  for (const std::string& p : pass_names())
    c.push_back(derived(("pass_" + p + "_ms").c_str(), [p](const FrameRow& r) {
      const auto it = r.stats.pass_ms.find(p);
      return it != r.stats.pass_ms.end() ? num(it->second) : std::string();
    }));
  for (const std::string& n : counter_names())
    c.push_back(derived(n.c_str(), [n](const FrameRow& r) {
      const auto it = r.stats.counters.find(n);
      return it != r.stats.counters.end() ? std::to_string(it->second) : std::string();
    }));
  for (const std::string n : {"box_tests", "tri_tests"})
    c.push_back(derived((n + "_per_ray").c_str(), [n](const FrameRow& r) {
      const auto it = r.stats.counters.find(n);
      return it != r.stats.counters.end() && r.rays > 0 ? num(double(it->second) / double(r.rays)) : std::string();
    }));
  c.push_back(derived("gpu_peak_bytes", [](const FrameRow& r) {
    return r.stats.gpu_peak_bytes >= 0 ? std::to_string(r.stats.gpu_peak_bytes) : std::string();
  }));
  c.push_back(text("note", &FrameRow::note));
}

}  // namespace

const std::vector<std::string>& pass_names() {
  static const std::vector<std::string> names = {"gbuffer",   "shading",        "ray_init", "upload",
                                                 "merge",     "render_visible", "query",    "render_new",
                                                 "composite", "query_wait",     "readback", "traverse"};
  return names;
}

const std::vector<std::string>& counter_names() {
  static const std::vector<std::string> names = {
      "queries",   "queries_visible", "qph_pairs",      "qph_leaves",      "pairs_rendered", "pairs_skipped",
      "box_tests", "tri_tests",       "nodes_visited",  "pairs_culled",    "splits",         "merges",
      "requeries", "merges_held",     "leaves_demoted", "queries_certain", "query_draws"};
  return names;
}

const std::vector<CsvColumn>& csv_table() {
  static const std::vector<CsvColumn> table = [] {
    std::vector<CsvColumn> c = row_columns();
    append_stats_columns(c);
    return c;
  }();
  return table;
}

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const CsvColumn& c : csv_table()) n.push_back(c.name);
    return n;
  }();
  return names;
}

const CsvColumn& csv_column(std::string_view name) {
  for (const CsvColumn& c : csv_table())
    if (c.name == name) return c;
  throw std::logic_error(fmt::format("frames.csv has no column {}", name));
}

}  // namespace oqbench
