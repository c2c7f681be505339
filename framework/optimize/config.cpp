#include "framework/optimize/config.h"

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"
#include "framework/pattern/pattern_io.h"

namespace lp {

namespace fs = std::filesystem;

void apply_override(Json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) fail_input("--set", "'" + assignment + "' is not key.path=value");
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

namespace {

// The guide block's keys; read_guide_block resolves the path and checks the names.
struct GuideBlock {
  std::string path;
  GuideOptions options;
  template <class V>
  void describe(V& v) {
    v.string("path", path, "the guide image, relative to the config's folder (any format OpenImageIO reads)",
             {.absent = "the --guide flag names it"});
    v.custom({.key = "channel",
              .type = OptionType::Choice,
              .default_value = "luminance",
              .choices = {"luminance", "red", "green", "blue", "alpha"},
              .help = "where the grey value comes from (alpha: a plan drawn on a transparent layer)"},
             [&](const Json&, const OptionAt& at) {
               options.channel = parse_guide_channel(at.reader.string(at.key, ""), at.source() + ": " + at.pointer());
             });
    v.boolean("invert", options.invert, "use 1 - V as the grey value");
    v.custom({.key = "aspect",
              .type = OptionType::Choice,
              .default_value = "refuse",
              .choices = {"refuse", "stretch", "crop", "pad"},
              .help = "a guide of another aspect ratio than the render: refuse, stretch, crop or pad with black"},
             [&](const Json&, const OptionAt& at) {
               options.aspect = parse_aspect_policy(at.reader.string(at.key, ""), at.source() + ": " + at.pointer());
             });
    v.integer("max_side", options.max_side, Range{1, 1 << 20},
              "refuse images larger than this on a side, before decoding", {.unit = "pixels"});
  }
};

}  // namespace

bool frames_mask(const Json& root) {
  const auto f = root.find("frames");
  if (f == root.end() || !f->is_object()) return false;
  const auto m = f->find("mask");
  return m != f->end() && m->is_boolean() && m->get<bool>();
}

void read_guide_block(const Json& g, const std::string& source, const fs::path& base_dir, fs::path& guide_path,
                      GuideOptions& options, bool mask) {
  std::string path;
  options.invert = mask;
  if (g.is_string()) {
    path = g.get<std::string>();
  } else if (g.is_object()) {
    GuideBlock b;
    b.options.invert = mask;  // absent keys: GuideOptions' defaults, and a mask's inverted guide
    OptionReader r(g, source, "/guide");
    b.describe(r);
    r.finish();
    if (mask && !b.options.invert)
      r.reader().fail("invert",
                      "contradicts /frames/mask = true: shapes go where the guide is bright, and a mask draws them "
                      "black, so the leaves would fill the lit areas (leave \"invert\" out: with a mask it is true)");
    path = b.path;
    options = b.options;
  } else {
    fail_input(source, "/guide = " + json_excerpt(g) + ": must be a path or an object {\"path\": ...}");
  }
  if (!path.empty()) guide_path = fs::path(path).is_relative() ? (base_dir / path).lexically_normal() : fs::path(path);
}

namespace {

void read_size(const Json& s, const OptionAt& at, RunConfig& c) {
  if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() || !s[1].is_number_integer())
    at.fail("must be [width, height], two integers");
  const long long w = s[0].get<long long>(), h = s[1].get<long long>();
  if (w < 1 || h < 1 || w > 16384 || h > 16384) at.fail("width and height must be in [1, 16384]");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
}

void read_shapes(const Json& s, const OptionAt& at, RunConfig& c, const fs::path& base_dir) {
  if (!s.is_array() || s.empty()) at.fail("must be a non-empty list of shape specs");
  c.shapes.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string ptr = pointer_join("/shapes", i);
    if (!s[i].is_string()) fail_input(c.source, ptr + " = " + json_excerpt(s[i]) + ": must be a string shape spec");
    c.shapes.push_back(resolve_shape_spec(s[i].get<std::string>(), base_dir, c.source + ": " + ptr));
  }
}

// A root key another command reads: listed here, let through by the optimizer.
OptionSpec elsewhere(const char* key, OptionType type, Json def, const char* absent, const char* help) {
  return {.key = key,
          .type = type,
          .default_value = std::move(def),
          .help = help,
          .absent = absent,
          .section = key == std::string("metadata") || key == std::string("layers") ? "" : key};
}

// The root's keys, for read_run_config and the listing.
struct RootBlock {
  RunConfig c;
  fs::path base_dir;
  template <class V>
  void describe(V& v) {
    v.custom({.key = "guide",
              .type = OptionType::Object,
              .default_value = Json(),
              .help = "the guide image: a path, or an object",
              .absent = "the --guide flag names it",
              .section = "guide",
              .shorthand = "path"},
             [&](const Json& g, const OptionAt&) {
               read_guide_block(g, c.source, base_dir, c.guide_path, c.guide, frames_mask(c.document));
             });
    v.custom({.key = "size",
              .type = OptionType::Array,
              .default_value = Json(),
              .unit = "pixels",
              .help = "[width, height] of the render, each in [1, 16384]",
              .absent = "the guide's size fitted within 512 on its long side"},
             [&](const Json& s, const OptionAt& at) { read_size(s, at, c); });
    v.custom(
        {.key = "shapes",
         .type = OptionType::Array,
         .default_value = Json(c.shapes),
         .help = "elemental shapes: \"builtin:triangle|square|circle|leaf\" or glTF files (relative to the config)"},
        [&](const Json& s, const OptionAt& at) { read_shapes(s, at, c, base_dir); });
    v.integer("seed", c.seed, at_least(0), "every random number derives from it");
    v.integer("threads", c.threads, Range{0, 1024}, "worker threads", {.note = "0: every core"});
    v.custom({.key = "objective",
              .type = OptionType::Object,
              .default_value = Json::object({{"type", kDefaultObjective}}),
              .help = "what z measures: {\"type\": NAME, ...options} (the objective/* sections, docs/objectives.md)",
              .section = "objective"},
             [&](const Json& o, const OptionAt& at) { c.objective = read_objective(o, at.source(), at.pointer()); });
    v.custom({.key = "strategy",
              .type = OptionType::Object,
              .default_value = Json(c.strategy),
              .help = "{\"type\": NAME, ...options} (the strategy/* sections), or a list of them run one after another",
              .section = "strategy"},
             [&](const Json& s, const OptionAt& at) {
               if (!s.is_object() && !s.is_array())
                 at.fail("must be an object {\"type\": ..., ...} or a list of them (a pipeline)");
               c.strategy = s;
             });
    v.object("stop", c.stop, "when the run ends: the whole run's budget (a list's stages have their own too)");
    v.object("track", c.track, "what the run file and the preview record");
    v.custom(elsewhere("animation", OptionType::Object, Json::object(), "", "the motion `lightplan animate` renders"),
             ignore);
    v.custom(
        elsewhere("frames", OptionType::Object, Json::object(), "", "how animate turns poses into pictures and files"),
        ignore);
    v.custom(elsewhere("blur", OptionType::Object, Json(), "no blur", "soft shadows of the frames"), ignore);
    v.custom(elsewhere("layers", OptionType::Array, Json(), "one layer: the root itself",
                       "[{\"name\", and the sections that differ}, ...], composited in order (docs/layers.md)"),
             ignore);
    v.custom(elsewhere("export", OptionType::Object, Json::object(), "",
                       "`lightplan export`'s glTF and point-cloud settings"),
             ignore);
    v.custom(elsewhere("metadata", OptionType::Object, Json(), "none", "free-form, recorded and never read"), ignore);
  }
  static void ignore(const Json&, const OptionAt&) {}
};

}  // namespace

RunConfig read_run_config(const Json& doc, const std::string& source, const fs::path& base_dir) {
  RootBlock root{.c = {}, .base_dir = base_dir};
  root.c.source = source;
  root.c.document = doc;
  OptionReader r(doc, source, "");
  root.describe(r);
  r.finish();
  return std::move(root.c);
}

std::vector<SectionSpec> run_config_sections() {
  std::vector<SectionSpec> out = collect_sections<RootBlock>(
      {.id = "config",
       .pointer = "",
       .title = "The config's root",
       .help = "Every key of a config file; each command reads the sections it uses and lets the others through."});
  for (auto& s : collect_sections<GuideBlock>({.id = "guide",
                 .pointer = "/guide",
                 .title = "The guide image",
                 .help = "A path, or this object; --guide and the guide flags override it."}))
    out.push_back(std::move(s));
  return out;
}

}  // namespace lp
