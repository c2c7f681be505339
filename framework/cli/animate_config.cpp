#include "framework/cli/animate_config.h"

#include <algorithm>

#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/core/json_reader.h"

namespace lp::cli {

namespace fs = std::filesystem;

AnimateConfig read_animate_config(const fs::path& path) {
  const Json doc = parse_json_file(path);
  const std::string source = path.string();
  if (!doc.is_object()) fail_input(source, "must hold one JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (std::find_if(kConfigSections.begin(), kConfigSections.end(), [&](const char* s) { return it.key() == s; }) ==
        kConfigSections.end())
      fail_input(source, pointer_join("", it.key()) + ": unknown section (expected one of: guide, size, shapes, seed, "
                                                      "threads, strategy, stop, track, animation, frames, blur, "
                                                      "export, metadata)");
  }
  AnimateConfig c;
  c.text = doc.dump();
  ObjectReader root(doc, source, "");
  const long long seed = root.integer("seed", 1);
  if (seed < 0) root.fail("seed", "must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  const long long threads = root.integer("threads", 0);
  if (threads < 0 || threads > 4096) root.fail("threads", "must be in [0, 4096] (0: all cores)");
  c.threads = static_cast<int>(threads);
  c.animation = parse_animation_options(root.find("animation"), source, c.seed);
  c.frames = parse_frame_options(root.find("frames"), source);
  if (const Json* b = root.find("blur")) c.blur = parse_blur_options(*b, source, "/blur", fs::absolute(path).parent_path());

  // The guide block belongs to the optimizer (framework/optimize); animate needs only where the
  // guide is and how to read it, and ignores keys it does not know rather than duplicating
  // that reader's checks.
  if (const Json* g = root.find("guide")) {
    if (g->is_string()) {
      c.guide = fs::absolute(path).parent_path() / g->get<std::string>();
    } else if (g->is_object()) {
      ObjectReader gr(*g, source, "/guide");
      if (gr.has("path")) c.guide = fs::absolute(path).parent_path() / gr.string("path");
      if (gr.has("channel")) c.guide_options.channel = parse_guide_channel(gr.string("channel"), source + ": /guide/channel");
      c.guide_options.invert = gr.boolean("invert", false);
      if (gr.has("aspect")) c.guide_options.aspect = parse_aspect_policy(gr.string("aspect"), source + ": /guide/aspect");
      const long long side = gr.integer("max_side", c.guide_options.max_side);
      if (side < 1 || side > 1 << 20) gr.fail("max_side", "must be in [1, 1048576]");
      c.guide_options.max_side = static_cast<int>(side);
    } else {
      root.fail("guide", "must be an object {\"path\": ...} or a path");
    }
  }
  root.allow(kConfigSections);
  root.finish();
  return c;
}

}  // namespace lp::cli
