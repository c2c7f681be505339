// Provisional: the root config's options, listed here until framework/core/option_spec (each
// kind's registry, `lightplan options --json`) is on main; then this returns that function's JSON.
#include "app/studio/option_specs.h"

#include "strategies/registry.h"

namespace lp::studio {

namespace {

Json option(const char* key, const char* type, Json def, Json min, Json max, const char* unit, const char* help) {
  Json o = {{"key", key}, {"type", type}, {"default", def}, {"help", help}};
  if (!min.is_null()) o["min"] = min;
  if (!max.is_null()) o["max"] = max;
  if (*unit) o["unit"] = unit;
  return o;
}

}  // namespace

Json option_specs() {
  Json root = Json::array({
      option("seed", "integer", 1, 0, nullptr, "", "every random number derives from it"),
      option("threads", "integer", 0, 0, 1024, "", "worker threads (0: every core)"),
  });
  Json stop = Json::array({
      option("z0", "number", 0.0, 0.0, 1.0, "", "stop once the reference has z <= z0"),
      option("max_seconds", "number", 60.0, 0.0, nullptr, "s", "stop after this long (0: no limit)"),
      option("max_iterations", "integer", 0, 0, nullptr, "", "stop after this many iterations (0: no limit)"),
      option("max_evaluations", "integer", 0, 0, nullptr, "", "stop after this many evaluations (0: no limit)"),
  });
  Json strategy = Json::array({option("type", "choice", kDefaultStrategy, nullptr, nullptr, "", "the search method")});
  strategy[0]["choices"] = strategy_names();
  return {{"sections", Json::array({{{"name", "root"}, {"pointer", ""}, {"options", root}},
                                    {{"name", "stop"}, {"pointer", "/stop"}, {"options", stop}},
                                    {{"name", "strategy"}, {"pointer", "/strategy"}, {"options", strategy}}})}};
}

}  // namespace lp::studio
