#include "app/jobs/animate_config.h"

#include <algorithm>

#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/core/scene_layers.h"
#include "framework/optimize/config.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

std::string section_list() {
  std::string s;
  for (const char* k : kConfigSections) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

AnimateLayerConfig read_layer(const LayerConfig& lc, const fs::path& base_dir) {
  AnimateLayerConfig c;
  c.name = lc.name;
  c.source = lc.source;
  ObjectReader root(lc.doc, lc.source, "");
  c.seed = root.unsigned_integer("seed", 1);
  c.animation = parse_animation_options(root.find("animation"), lc.source, c.seed);
  c.frames = parse_frame_options(root.find("frames"), lc.source);
  if (const Json* b = root.find("blur"); b && !b->is_null()) {
    // Binary frames are the coverage the objective scores, which is never blurred.
    if (c.frames.binary)
      fail_input(lc.source, "/blur: cannot be combined with /frames/binary (binary frames are unblurred)");
    c.blur = parse_blur_options(*b, lc.source, "/blur", base_dir);
  }
  // The guide block belongs to the optimizer; its reader is shared, so both commands accept and
  // refuse the same guides.
  if (const Json* g = root.find("guide")) {
    fs::path path;
    read_guide_block(*g, lc.source, base_dir, path, c.guide_options, frames_mask(lc.doc));
    if (!path.empty()) c.guide = path;
  }
  if (const Json* o = root.find("objective")) c.objective = read_objective(*o, lc.source, "/objective");
  root.allow(kConfigSections);
  root.finish();
  return c;
}

}  // namespace

AnimateConfig read_animate_config(const fs::path& path) { return read_animate_config(parse_json_file(path), path); }

AnimateConfig read_animate_config(const Json& doc, const fs::path& path) {
  const std::string source = path.empty() ? "animate" : path.string();  // no config: the defaults
  if (!doc.is_object()) fail_input(source, "must hold one JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (std::find_if(kConfigSections.begin(), kConfigSections.end(), [&](const char* s) { return it.key() == s; }) ==
        kConfigSections.end())
      fail_input(source, pointer_join("", it.key()) + ": unknown section (expected one of: " + section_list() + ")");
  }
  AnimateConfig c;
  c.text = doc.dump();
  ObjectReader root(doc, source, "");
  const long long threads = root.integer("threads", 0);
  if (threads < 0 || threads > 1024) root.fail("threads", "must be an integer in [0, 1024] (0: every core)");
  c.threads = static_cast<int>(threads);
  c.frames = parse_frame_options(root.find("frames"), source);
  c.layered = has_layers(doc);
  const fs::path base_dir = path.empty() ? fs::current_path() : fs::absolute(path).parent_path();
  for (const LayerConfig& lc : expand_layers(doc, source)) c.layers.push_back(read_layer(lc, base_dir));
  return c;
}

}  // namespace lp
