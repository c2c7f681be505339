#include "app/sweep/experiment.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/optimize/budget.h"
#include "framework/optimize/config.h"
#include "strategies/registry.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxRuns = 100000;

std::string absolute_asset(const std::string& spec, const fs::path& base) {
  if (spec.empty() || spec.rfind("builtin:", 0) == 0) return spec;
  const fs::path p(spec);
  return (p.is_relative() ? base / p : p).lexically_normal().string();
}

// A config's guide and shape paths, made absolute against the folder they were written relative
// to, so that the per-run config works from wherever the run is started.
void absolutize(Json& cfg, const fs::path& base) {
  if (cfg.contains("guide")) {
    Json& g = cfg["guide"];
    if (g.is_string()) g = absolute_asset(g.get<std::string>(), base);
    else if (g.is_object() && g.contains("path") && g["path"].is_string())
      g["path"] = absolute_asset(g["path"].get<std::string>(), base);
  }
  if (cfg.contains("shapes") && cfg["shapes"].is_array())
    for (auto& s : cfg["shapes"])
      if (s.is_string()) s = absolute_asset(s.get<std::string>(), base);
}

fs::path guide_of(const Json& cfg) {
  if (!cfg.contains("guide")) return {};
  const Json& g = cfg["guide"];
  if (g.is_string()) return g.get<std::string>();
  if (g.is_object() && g.contains("path") && g["path"].is_string()) return g["path"].get<std::string>();
  return {};
}

void require_file(const fs::path& p, const std::string& source, const std::string& pointer) {
  // input_problem: "no such file", or what is there instead (a FIFO, a folder, a broken link).
  const std::string problem = input_problem(p, "a file");
  if (!problem.empty()) fail_input(source, pointer + " = \"" + p.string() + "\": " + problem);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) fail_input(source, pointer + " = \"" + p.string() + "\": is not a regular file");
}

// Sets "a.b.c" in `doc` to `value`, creating objects on the way.
void set_path(Json& doc, const std::string& key, const Json& value) {
  Json* at = &doc;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      (*at)[part] = value;
      return;
    }
    Json& next = (*at)[part];
    if (next.is_null()) next = Json::object();
    at = &next;
    start = dot + 1;
  }
}

Json read_base(ObjectReader& r, const fs::path& dir) {
  const Json* inline_base = r.find("base");
  const Json* file = r.find("config");
  if (inline_base && file) r.fail("config", "give either \"base\" (an object) or \"config\" (a file), not both");
  Json base = Json::object();
  if (inline_base) {
    if (!inline_base->is_object()) r.fail("base", "must be a config object");
    base = *inline_base;
    absolutize(base, dir);
  } else if (file) {
    if (!file->is_string()) r.fail("config", "must be the path of a config file");
    const fs::path p = absolute_asset(file->get<std::string>(), dir);
    require_file(p, r.source(), r.pointer("config"));
    base = parse_json_file(p);
    if (!base.is_object()) fail_input(p.string(), "the document must be a JSON object");
    absolutize(base, p.parent_path());
  }
  return base;
}

// The keys of the config's "stop" block, merged into it; read_run_config checks them fully.
void read_budget(ObjectReader& r, Json& config) {
  const Json* b = r.find("budget");
  if (!b) return;
  ObjectReader br(*b, r.source(), r.pointer("budget"));
  for (const char* key : kStopKeys)
    if (const Json* v = br.find(key)) {
      const double x = read_finite(*v, r.source(), br.pointer(key));
      if (x < 0) br.fail(key, "must be >= 0");
      config["stop"][key] = *v;
    }
  br.finish();
}

// The experiment's name (its sweep's folder) and its kind.
void read_name_and_kind(ObjectReader& r, Experiment& e, const std::string& src) {
  e.name = r.string("name", e.path.stem().string());
  // The name is the default folder sweeps/NAME: it must stay one folder inside sweeps/.
  if (e.name.empty() || e.name.size() > 128 || e.name.front() == '.' || e.name.front() == '-' ||
      e.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") !=
          std::string::npos)
    fail_input(src,
               std::string(r.has("name") ? "/name" : "the file's stem (the default name)") + " = " +
                   json_excerpt(Json(e.name)) +
                   ": must be a plain folder name of letters, digits, '.', '-' and '_', not starting with '.' or '-' "
                   "(it names the sweep's folder, sweeps/NAME)");
  const std::string kind = r.string("kind", "optimize");
  if (kind == "optimize") e.kind = ExperimentKind::Optimize;
  else if (kind == "animate") e.kind = ExperimentKind::Animate;
  else r.fail("kind", "'" + kind + "': must be \"optimize\" or \"animate\"");
}

// The base config, with the top level's guide and shapes over it, every path absolute and there.
void read_base_and_assets(ObjectReader& r, Experiment& e, const fs::path& dir, const std::string& src) {
  e.base = read_base(r, dir);
  if (const Json* g = r.find("guide")) {
    if (!g->is_string()) r.fail("guide", "must be the path of the guide image");
    e.base["guide"] = absolute_asset(g->get<std::string>(), dir);
  }
  if (const Json* s = r.find("shapes")) {
    if (!s->is_array() || s->empty()) r.fail("shapes", "must be a non-empty list of shape specs");
    Json list = Json::array();
    for (std::size_t i = 0; i < s->size(); ++i) {
      if (!(*s)[i].is_string()) fail_input(src, pointer_join("/shapes", i) + ": must be a string");
      const std::string spec = absolute_asset((*s)[i].get<std::string>(), dir);
      if (spec.rfind("builtin:", 0) != 0) require_file(spec, src, pointer_join("/shapes", i));
      list.push_back(spec);
    }
    e.base["shapes"] = list;
  }
  e.guide = guide_of(e.base);
  if (e.guide.empty()) r.fail("guide", "missing: give \"guide\": \"plan.png\" (relative to the experiment file)");
  require_file(e.guide, src, e.document.contains("guide") ? "/guide" : "/base/guide");
}

// Threads, budget and what ends or skips a run: the same for every run of the sweep.
void read_run_settings(ObjectReader& r, Experiment& e) {
  const long long threads = r.integer("threads", 1);
  if (threads < 0 || threads > 1024) r.fail("threads", "must be an integer in [0, 1024] (0: every core)");
  e.threads = static_cast<int>(threads);
  e.base["threads"] = e.threads;
  // Sweeps never look at a preview image; writing one costs every run a render per second.
  if (!e.base.contains("track") || !e.base["track"].is_object() || !e.base["track"].contains("preview"))
    e.base["track"]["preview"] = false;
  read_budget(r, e.base);
  e.target_z = r.number("target_z", 0.0);
  if (e.target_z < 0 || e.target_z > 1) r.fail("target_z", "must be in [0, 1] (0: none)");
  e.skip_invalid = r.boolean("skip_invalid", true);
}

void read_seeds(ObjectReader& r, Experiment& e, const std::string& src) {
  const Json* seeds = r.find("seeds");
  if (!seeds) {
    e.seeds = {1};
    return;
  }
  if (!seeds->is_array() || seeds->empty()) r.fail("seeds", "must be a non-empty list of integers >= 0");
  for (std::size_t i = 0; i < seeds->size(); ++i) {
    const Json& s = (*seeds)[i];
    if (!s.is_number_unsigned())  // nlohmann reads every integer >= 0 as unsigned
      fail_input(src, pointer_join("/seeds", i) + " = " + json_excerpt(s) + ": must be an integer in [0, " +
                          std::to_string(UINT64_MAX) + "]");
    e.seeds.push_back(s.get<std::uint64_t>());
  }
}

// The grid's keys and value lists, and the run count they make with the seeds (at most kMaxRuns).
void read_grid(ObjectReader& r, Experiment& e, const std::string& src) {
  const Json* grid = r.find("grid");
  if (!grid || !grid->is_object()) r.fail("grid", "missing: give {\"key.path\": [values...], ...}");
  if (grid->empty()) r.fail("grid", "is empty: give at least one key with a list of values");
  std::size_t total = e.seeds.size();
  for (const auto& [key, values] : grid->items()) {
    const std::string ptr = pointer_join("/grid", key);
    if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
      fail_input(src, ptr + ": '" + key + "' is not a config key path like \"strategy.lambda_cre\"");
    if (key == "seed" || key == "threads") fail_input(src, ptr + ": set it with \"" + key + "s\" at the top level");
    if (std::count(key.begin(), key.end(), '.') + json_depth(values) > default_json_limits().max_depth)
      fail_input(src, ptr + ": nested deeper than " + std::to_string(default_json_limits().max_depth) +
                          " levels (the limit, docs/limits.md)");
    if (!values.is_array() || values.empty()) fail_input(src, ptr + ": must be a non-empty list of values");
    total *= values.size();
    if (total > kMaxRuns) fail_input(src, "/grid: more than " + std::to_string(kMaxRuns) + " runs");
  }
  e.grid = *grid;
}

// An animate sweep's frame count and the optimize config of the pattern it animates.
void read_animate_source(ObjectReader& r, Experiment& e, const fs::path& dir) {
  const long long frames = r.integer("frames", 0);
  if (frames < 1 || frames > 1'000'000) r.fail("frames", "must be a frame count in [1, 1000000]");
  e.frames = static_cast<int>(frames);
  const Json* s = r.find("source");
  if (!s || !s->is_object()) r.fail("source", "missing: the optimize config whose pattern is animated");
  e.source_config = e.base;
  Json src_cfg = *s;
  absolutize(src_cfg, dir);
  e.source_config.merge_patch(src_cfg);
}

}  // namespace

std::string stable_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  // splitmix64's finalizer: FNV leaves ids of neighbouring points looking alike in their prefix.
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Experiment read_experiment(const fs::path& path) {
  Experiment e;
  e.path = fs::absolute(path).lexically_normal();
  require_file(e.path, "sweep", "EXPERIMENT.json");
  e.document = parse_json_file(e.path);
  const std::string src = path.string();
  if (!e.document.is_object()) fail_input(src, "the document must be a JSON object");
  const fs::path dir = e.path.parent_path();
  ObjectReader r(e.document, src, "");
  r.allow({"description", "analysis"});
  read_name_and_kind(r, e, src);
  read_base_and_assets(r, e, dir, src);
  read_run_settings(r, e);
  read_seeds(r, e, src);
  read_grid(r, e, src);
  if (e.kind == ExperimentKind::Animate) read_animate_source(r, e, dir);
  r.finish();
  return e;
}

Plan expand(const Experiment& e) {
  std::vector<std::pair<std::string, Json>> axes;
  for (const auto& [key, values] : e.grid.items()) axes.emplace_back(key, values);
  std::vector<std::size_t> at(axes.size(), 0);
  Plan plan;
  const std::string src = e.path.filename().string();
  while (true) {
    Json point = Json::object();
    Json config = e.base;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      point[axes[a].first] = axes[a].second[at[a]];
      set_path(config, axes[a].first, axes[a].second[at[a]]);
    }
    // A grid over "guide" or "shapes" names assets relative to the experiment, as "base" does.
    absolutize(config, e.path.parent_path());
    std::string invalid;
    if (e.kind == ExperimentKind::Optimize) {
      // The code that reads the config decides what is valid: the root config reader and the
      // strategy's own from_json/validate, not a copy of the paper's inequality.
      try {
        const std::string where = src + ": point " + point.dump();
        if (!config.is_object()) fail_input(where, "the config is not an object");
        RunConfig rc = read_run_config(config, where, e.path.parent_path());
        (void)make_strategy(rc.strategy, where, "/strategy");
      } catch (const InputError& err) {
        invalid = err.what();
      }
    }
    if (!invalid.empty()) {
      if (!e.skip_invalid) throw InputError(invalid + " (set \"skip_invalid\": true to skip such points)");
      plan.skipped.push_back({point, invalid});
    } else {
      for (std::uint64_t seed : e.seeds) {
        PlannedRun run;
        run.position = plan.runs.size();
        run.point = point;
        run.seed = seed;
        run.config = config;
        run.config["seed"] = seed;
        char id[32];
        std::snprintf(id, sizeof id, "run-%04zu-", run.position);
        run.id = id + stable_hash(point.dump() + "#" + std::to_string(seed)).substr(0, 8);
        plan.runs.push_back(std::move(run));
      }
    }
    bool advanced = false;
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++at[a] < axes[a].second.size()) {
        advanced = true;
        break;
      }
      at[a] = 0;
    }
    if (!advanced) break;
  }
  if (plan.runs.empty())
    throw InputError(src + ": /grid: every point is invalid; the first: " + plan.skipped.front().reason);
  return plan;
}

}  // namespace lp
