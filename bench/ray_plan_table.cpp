#include "bench/ray_plan_table.hpp"

#include "bench/json_file.hpp"

namespace oqbench {

namespace {
template <class T, class Name>
toml::array names(const std::vector<T>& v, Name name) {
  toml::array a;
  for (const T& e : v) a.push_back(std::string(name(e)));
  return a;
}
std::string_view same(const std::string& s) { return s; }
}  // namespace

toml::table ray_plan_table(const RayPlan& plan, const SampledRayParams& sampled) {
  toml::table types;
  for (const RayTypePlan& t : plan.types) {
    toml::table e;
    e.insert("run", t.run);
    e.insert("requested", t.requested);
    e.insert("producible", t.producible);
    e.insert("bounces", toml::array{t.first_bounce, t.last_bounce});
    e.insert("reason", t.reason);
    e.insert("sources", names(t.sources, same));
    if (is_sampled(t.type)) e.insert("samples", t.samples);
    if (t.type == RayType::ao) e.insert("radius", as_written(sampled.ao_radius));
    types.insert(std::string(ray_type_name(t.type)), std::move(e));
  }
  toml::table out;
  out.insert("max_depth", plan.max_depth);
  out.insert("ray_types", std::move(types));
  out.insert("gbuffer_channels", names(plan.gbuffer_channels, gbuffer_channel_name));
  out.insert("passes", names(plan.passes, render_pass_name));
  out.insert("warnings", names(plan.warnings, same));
  return out;
}

}  // namespace oqbench
