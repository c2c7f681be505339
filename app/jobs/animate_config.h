#pragma once
// What `lightplan animate` reads from its config file: the "animation" and "frames" blocks, the
// top-level seed and threads, the "blur" block, and where the guide is (for per-frame fidelity),
// for each layer of a scene with "layers" (framework/core/scene_layers.h) or for the one layer
// of a plain config. Other sections belong to other commands and pass through; a key that is in
// no section is an error.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/core/json_reader.h"
#include "framework/animate/frame_options.h"
#include "framework/image/guide.h"
#include "framework/objective/objective_registry.h"
#include "framework/post/blur.h"

namespace lp {

struct AnimateLayerConfig {
  std::string name;    // "" for a plain config
  std::string source;  // for messages
  AnimationOptions animation;
  FrameOptions frames;  // this layer's colouring and style
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> guide;  // resolved against the config's folder
  GuideOptions guide_options;
  std::optional<BlurOptions> blur;  // the "blur" block: soft shadows on this layer
  // The "objective" block the frames' fidelity is scored by; absent: the run's own (or the
  // default, for a pattern file).
  std::optional<ObjectiveConfig> objective;
};

struct AnimateConfig {
  FrameOptions frames;                     // scene-wide: background, mask, files, video
  int threads = 0;                         // 0: all cores
  bool layered = false;                    // the config has "layers"
  std::vector<AnimateLayerConfig> layers;  // at least one
  std::string text;                        // the config as read, for the run file
};

AnimateConfig read_animate_config(const std::filesystem::path& path);
// The same for a config given as a document; `path` names it and anchors its relative paths.
AnimateConfig read_animate_config(const Json& doc, const std::filesystem::path& path);

}  // namespace lp
