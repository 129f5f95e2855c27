#include "bench/run_resume.hpp"

#include "bench/csv_schema.hpp"
#include "bench/system_info.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace oqbench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(
        fmt::format("{}: cannot read it (is {} an oqbench --out folder?)", file.string(), file.parent_path().string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json parse(const std::string& text, const fs::path& file) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON ({})", file.string(), e.what()));
  }
}

// An oqbench process of `pid` on this host.
bool oqbench_alive(long long pid) {
  if (pid <= 0 || kill(pid_t(pid), 0) != 0) return false;
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name.rfind("oqbench", 0) == 0;
}

// The fields of one CSV line (RFC 4180 quoting, as csv_escape writes it).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// A column that resume reads back (a csv_table column with a parser) and where it stands in the
// file's header.
struct ReadColumn {
  const CsvColumn* column = nullptr;
  std::size_t field = 0;
};
ReadColumn read_column(const CsvColumn& c, const std::vector<std::string>& header, const fs::path& csv) {
  const auto it = std::find(header.begin(), header.end(), c.name);
  if (it == header.end()) throw InputError(fmt::format("{}:1: no column {}", csv.string(), c.name));
  return {&c, std::size_t(it - header.begin())};
}
// "frame" apart: a row of a later frame is dropped before its other fields are read.
struct ResumeColumns {
  ReadColumn frame;
  std::vector<ReadColumn> others;
};
ResumeColumns resume_columns(const std::vector<std::string>& header, const fs::path& csv) {
  ResumeColumns r;
  r.frame = read_column(csv_column("frame"), header, csv);
  for (const CsvColumn& c : csv_table())
    if (c.parse && c.name != "frame") r.others.push_back(read_column(c, header, csv));
  return r;
}

KeptRow kept_row(const FrameRow& r) {
  KeptRow k;
  k.method = r.method;
  k.ray_type = r.ray_type;
  k.bounce = r.bounce;
  k.rays = r.rays;
  k.cast_ms = r.cast_ms;
  k.agreement = r.agreement();
  return k;
}

}  // namespace

ResumePlan plan_resume(const fs::path& dir) {
  const fs::path file = dir / "run.json";
  const std::string text = read_text(file);
  const json j = parse(text, file);
  const std::string status = j.value("status", "");
  const int done = j.value("frames_done", 0), planned = j.value("frames_planned", 0);
  if (status == "complete" || (planned > 0 && done >= planned))
    throw InputError(
        fmt::format("{}: the run is complete ({} of {} frames): nothing to resume", file.string(), done, planned));
  const SystemInfo sys = system_info();
  const json process = j.value("process", json::object());
  if (status == "running" && process.value("host", "") == sys.hostname && oqbench_alive(process.value("pid", 0LL)))
    throw InputError(fmt::format("{}: the run is still going (oqbench pid {} on {}): stop it first", file.string(),
                                 process.value("pid", 0LL), sys.hostname));
  const json build = j.value("oqbench", json::object());
  const std::string revision = build.value("git_revision", "");
  const bool dirty = build.value("git_dirty", false);
  if (revision != sys.git_revision || dirty != sys.git_dirty)
    throw InputError(fmt::format("{}: the run was made by oqbench {}{}, this binary is {}{}: resume it with that build",
                                 file.string(), revision, dirty ? " (dirty)" : "", sys.git_revision,
                                 sys.git_dirty ? " (dirty)" : ""));
  if (!j.contains("invocation"))
    throw InputError(fmt::format("{}: no \"invocation\" (written by an oqbench from before --resume)", file.string()));
  const json inv = j["invocation"];
  ResumePlan plan;
  plan.options.config_file = inv.value("config", "");
  plan.options.overrides = inv.value("set", std::vector<std::string>{});
  plan.options.scenes_dir = inv.value("scenes", "");
  plan.config = plan.options.config_file.empty()
                    ? default_config(plan.options.overrides, plan.options.scenes_dir)
                    : load_config(plan.options.config_file, plan.options.overrides, plan.options.scenes_dir);
  plan.options.out_dir = dir;
  plan.options.resume_frames = done;
  plan.options.resume_previous = text;
  return plan;
}

void check_resume_matches(const toml::table& new_doc, const std::string& previous, const fs::path& file) {
  std::ostringstream now;
  now << toml::json_formatter(new_doc);
  const json a = json::parse(now.str()), b = parse(previous, file);
  for (const char* block : {"config", "scene"})
    if (a.value(block, json::object()) != b.value(block, json::object()))
      throw InputError(
          fmt::format("{}: its \"{}\" is not what the run started with ({} changed since): resume "
                      "refused; start a new run",
                      file.string(), block,
                      std::string_view(block) == "config" ? "the config file or the defaults" : "the scene file"));
}

std::vector<KeptRow> keep_frames(const fs::path& csv, int frames) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read it", csv.string()));
  std::string header, line;
  std::getline(in, header);
  const std::vector<std::string> names = split_csv(header);
  const ResumeColumns columns = resume_columns(names, csv);
  std::vector<std::string> kept_lines;
  std::vector<KeptRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (in.eof()) break;  // no newline: a line cut by the kill
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != names.size()) continue;
    FrameRow r;
    try {
      columns.frame.column->parse(r, f[columns.frame.field]);
      if (r.frame >= frames) continue;
      for (const ReadColumn& c : columns.others) c.column->parse(r, f[c.field]);
    } catch (const std::logic_error&) {  // std::stoi and the like: not a number
      throw InputError(fmt::format("{}:{}: not a row oqbench wrote; resume refused", csv.string(), line_no));
    }
    rows.push_back(kept_row(r));
    kept_lines.push_back(line);
  }
  in.close();
  const fs::path tmp = csv.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << header << '\n';
    for (const auto& l : kept_lines) out << l << '\n';
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, csv);
  return rows;
}

}  // namespace oqbench
