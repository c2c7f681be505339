#pragma once
// A config from the page, read by the CLI's own readers (the optimizer's root, every strategy,
// and animate's "animation", "frames" and "blur" blocks), with every path it names (guides,
// shapes, blur filter images; relative paths resolve against the workspace) confined to the
// workspace. Bad input is the reader's one line (InputError), a path out of it an ApiError.
#include <filesystem>
#include <string>

#include "app/studio/workspace.h"
#include "framework/core/json_reader.h"

namespace lp::studio {

// The name messages give a config the page sent ("config: /stop/max_seconds = -1: ...").
inline constexpr const char* kConfigName = "config";

// Returns a summary for the page: per layer its guide, shapes and strategy.
Json check_run_config(const Json& doc, const Workspace& ws);
void check_animate_config(const Json& doc, const Workspace& ws);
// The config's stand-in file: its folder (the workspace) anchors relative paths.
std::filesystem::path config_anchor(const Workspace& ws);

}  // namespace lp::studio
