#include "framework/optimize/config.h"

#include <algorithm>
#include <cmath>

#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/pattern/pattern_io.h"

namespace lp {

namespace fs = std::filesystem;

void apply_override(Json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    fail_input("--set", "'" + assignment + "' is not key.path=value");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const std::optional<Json> parsed = parse_json_if_json(text, "--set " + path);
  const Json value = parsed ? *parsed : Json(text);
  // The key path nests too: "a.a.a...=1" must not build what the parser would have refused.
  const int depth = static_cast<int>(std::count(path.begin(), path.end(), '.')) + 1 + json_depth(value);
  if (depth > default_json_limits().max_depth)
    fail_input("--set", "'" + path + "': nested deeper than " + std::to_string(default_json_limits().max_depth) +
                            " levels (the limit, docs/limits.md)");
  if (!doc.is_object()) fail_input("--set", "the config is not a JSON object");
  Json* at = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) fail_input("--set", "'" + path + "' has an empty key");
    if (dot == std::string::npos) {
      (*at)[key] = value;
      return;
    }
    Json& next = (*at)[key];
    if (next.is_null()) next = Json::object();
    if (!next.is_object()) fail_input("--set", "'" + path + "': " + path.substr(0, dot) + " is not an object");
    at = &next;
    start = dot + 1;
  }
}

void default_render_size(int gw, int gh, int long_side, int& width, int& height) {
  const int longest = std::max(gw, gh);
  if (longest <= long_side) {
    width = gw;
    height = gh;
    return;
  }
  const double f = static_cast<double>(long_side) / longest;
  width = std::max(1, static_cast<int>(std::lround(gw * f)));
  height = std::max(1, static_cast<int>(std::lround(gh * f)));
}

void read_guide_block(const Json& g, const std::string& source, const fs::path& base_dir, fs::path& guide_path,
                      GuideOptions& options) {
  std::string path;
  if (g.is_string()) {
    path = g.get<std::string>();
  } else if (g.is_object()) {
    ObjectReader r(g, source, "/guide");
    path = r.string("path", "");
    options.channel = parse_guide_channel(r.string("channel", "luminance"), source + ": /guide/channel");
    options.invert = r.boolean("invert", false);
    options.aspect = parse_aspect_policy(r.string("aspect", "refuse"), source + ": /guide/aspect");
    const long long cap = r.integer("max_side", 16384);
    if (cap < 1 || cap > (1 << 20)) r.fail("max_side", "must be an integer in [1, 1048576]");
    options.max_side = static_cast<int>(cap);
    r.finish();
  } else {
    fail_input(source, "/guide = " + json_excerpt(g) + ": must be a path or an object {\"path\": ...}");
  }
  if (!path.empty()) guide_path = fs::path(path).is_relative() ? (base_dir / path).lexically_normal() : fs::path(path);
}

namespace {

void read_guide(ObjectReader& root, RunConfig& c, const fs::path& base_dir) {
  if (const Json* g = root.find("guide")) read_guide_block(*g, c.source, base_dir, c.guide_path, c.guide);
}

void read_size(ObjectReader& root, RunConfig& c) {
  const Json* s = root.find("size");
  if (!s) return;
  if (!s->is_array() || s->size() != 2 || !(*s)[0].is_number_integer() || !(*s)[1].is_number_integer())
    root.fail("size", "must be [width, height], two integers");
  const long long w = (*s)[0].get<long long>(), h = (*s)[1].get<long long>();
  if (w < 1 || h < 1 || w > 16384 || h > 16384) root.fail("size", "width and height must be in [1, 16384]");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
}

void read_shapes(ObjectReader& root, RunConfig& c, const fs::path& base_dir) {
  const Json* s = root.find("shapes");
  if (!s) {
    c.shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};
    return;
  }
  if (!s->is_array() || s->empty()) root.fail("shapes", "must be a non-empty list of shape specs");
  for (std::size_t i = 0; i < s->size(); ++i) {
    const std::string ptr = pointer_join("/shapes", i);
    if (!(*s)[i].is_string()) fail_input(c.source, ptr + " = " + json_excerpt((*s)[i]) + ": must be a string shape spec");
    c.shapes.push_back(resolve_shape_spec((*s)[i].get<std::string>(), base_dir, c.source + ": " + ptr));
  }
}

void read_stop(ObjectReader& root, RunConfig& c) {
  if (!root.has("stop")) return;
  ObjectReader r = root.object("stop");
  c.stop.z0 = r.number("z0", c.stop.z0);
  if (c.stop.z0 < 0.0 || c.stop.z0 > 1.0) r.fail("z0", "must be in [0, 1]");
  read_budget_limits(r, c.stop);
  r.finish();
}

void read_track(ObjectReader& root, RunConfig& c) {
  if (!root.has("track")) return;
  ObjectReader r = root.object("track");
  TrackOptions& t = c.track;
  const long long every = r.integer("pattern_every", t.pattern_every);
  if (every < 0 || every > (1LL << 30)) r.fail("pattern_every", "must be an integer >= 0 (0: never)");
  t.pattern_every = static_cast<int>(every);
  const long long side = r.integer("reference_images", t.reference_images);
  if (side < 0 || side > 1024) r.fail("reference_images", "must be an integer in [0, 1024] (0: none)");
  t.reference_images = static_cast<int>(side);
  t.preview = r.boolean("preview", t.preview);
  t.preview_every_s = r.number("preview_every_s", t.preview_every_s);
  if (t.preview_every_s < 0.0) r.fail("preview_every_s", "must be >= 0");
  t.flush_every_s = r.number("flush_every_s", t.flush_every_s);
  if (!(t.flush_every_s > 0.0 && t.flush_every_s <= 1.0)) r.fail("flush_every_s", "must be in (0, 1]");
  r.finish();
}

}  // namespace

RunConfig read_run_config(const Json& doc, const std::string& source, const fs::path& base_dir) {
  RunConfig c;
  c.source = source;
  c.document = doc;
  ObjectReader root(doc, source, "");
  root.allow(kConfigSections);
  read_guide(root, c, base_dir);
  read_size(root, c);
  read_shapes(root, c, base_dir);
  c.seed = root.unsigned_integer("seed", 1);
  const long long threads = root.integer("threads", 0);
  if (threads < 0 || threads > 1024) root.fail("threads", "must be an integer in [0, 1024] (0: every core)");
  c.threads = static_cast<int>(threads);
  if (const Json* s = root.find("strategy")) {
    if (!s->is_object() && !s->is_array())
      root.fail("strategy", "must be an object {\"type\": ..., ...} or a list of them (a pipeline)");
    c.strategy = *s;
  }
  read_stop(root, c);
  read_track(root, c);
  root.finish();
  return c;
}

}  // namespace lp
