// Option specs for the page's controls, and config checks by the CLI's readers.
#include "app/jobs/animate_config.h"
#include "app/jobs/option_sections.h"
#include "app/studio/api_error.h"
#include "app/studio/config_check.h"
#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "framework/core/scene_layers.h"
#include "framework/objective/objective_registry.h"
#include "framework/optimize/config.h"
#include "strategies/registry.h"

namespace lp::studio {

namespace fs = std::filesystem;

namespace {

void confine(const Workspace& ws, const fs::path& p, const std::string& pointer) {
  if (!p.empty() && !ws.contains(p))
    refuse(403, std::string(kConfigName) + ": " + pointer + ": " + p.filename().string() +
                    " is outside the workspace (paths stay in it)");
}

// The JSON pointer an error line names ("config: /stop/z0 = -1: ..." -> "/stop/z0").
std::string pointer_of(const std::string& message) {
  const std::string prefix = std::string(kConfigName) + ": /";
  if (message.rfind(prefix, 0) != 0) return "";
  const std::size_t start = prefix.size() - 1;
  const std::size_t end = message.find_first_of(" :", start);
  return message.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

}  // namespace

fs::path config_anchor(const Workspace& ws) { return ws.root() / kConfigName; }

Json check_run_config(const Json& doc, const Workspace& ws) {
  if (!doc.is_object()) refuse(400, std::string(kConfigName) + ": expected a JSON object");
  Json layers = Json::array();
  for (const LayerConfig& lc : expand_layers(doc, kConfigName)) {
    const RunConfig cfg = read_run_config(lc.doc, lc.source, ws.root());
    // A size the config gives is known before the guide is read (else it comes from the guide).
    if (cfg.width > 0 && cfg.height > 0) check_objective_render(cfg.objective, cfg.width, cfg.height);
    confine(ws, cfg.guide_path, "/guide");
    for (std::size_t k = 0; k < cfg.shapes.size(); ++k)
      if (cfg.shapes[k].rfind("builtin:", 0) != 0) confine(ws, cfg.shapes[k], pointer_join("/shapes", k));
    const auto pipeline = make_pipeline(cfg.strategy, lc.source, "/strategy");
    layers.push_back({{"name", lc.name},
                      {"guide", cfg.guide_path.empty() ? "" : ws.relative(cfg.guide_path)},
                      {"shapes", cfg.shapes},
                      {"strategy", pipeline->name()},
                      {"width", cfg.width},
                      {"height", cfg.height}});
  }
  return layers;
}

void check_animate_config(const Json& doc, const Workspace& ws) {
  const AnimateConfig c = read_animate_config(doc, config_anchor(ws));
  for (const auto& l : c.layers) {
    if (l.guide) confine(ws, *l.guide, "/guide");
    if (l.blur && !l.blur->filter_image.empty()) confine(ws, l.blur->filter_image, "/blur/filter_image");
  }
}

// The listing `lightplan options --json` prints: the describe()s the readers use.
ApiResponse Studio::options_json(const ApiRequest&) { return json_response(sections_json(option_sections())); }

ApiResponse Studio::check_config(const ApiRequest& r) {
  const Json body = body_json(r);
  if (!body.contains("config")) refuse(400, "/config: expected the config object");
  try {
    const Json layers = check_run_config(body["config"], workspace_);
    check_animate_config(body["config"], workspace_);
    return json_response({{"ok", true}, {"layers", layers}});
  } catch (const InputError& e) {
    const std::string line = workspace_.strip(e.what());
    return json_response({{"error", line}, {"pointer", pointer_of(line)}}, 400);
  }
}

}  // namespace lp::studio
