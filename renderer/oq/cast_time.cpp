#include "renderer/oq/cast_time.hpp"

namespace oqbench::oq {

double cast_ms(const std::map<std::string, double>& pass_ms, CastRow row) {
  const auto ms = [&](const char* pass) {
    const auto it = pass_ms.find(pass);
    return it == pass_ms.end() ? 0.0 : it->second;
  };
  if (row == CastRow::Rays) return ms("merge") + ms("render_visible") + ms("query") + ms("render_new");
  double sum = 0.0;
  for (const auto& [pass, t] : pass_ms)
    if (pass != "readback" && pass != "query_wait") sum += t;
  return sum;
}

}  // namespace oqbench::oq
