#pragma once
// What `lightplan animate` reads from its config file: the "animation" and "frames" blocks, the
// top-level seed and threads, the "blur" block, and where the guide is (for per-frame fidelity). Other sections
// belong to other commands and pass through; a key that is in no section is an error.
#include <filesystem>
#include <optional>
#include <string>

#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/image/guide.h"
#include "framework/post/blur.h"

namespace lp::cli {

struct AnimateConfig {
  AnimationOptions animation;
  FrameOptions frames;
  std::uint64_t seed = 1;
  int threads = 0;                               // 0: all cores
  std::optional<std::filesystem::path> guide;    // resolved against the config's folder
  GuideOptions guide_options;
  std::optional<BlurOptions> blur;               // the "blur" block: soft shadows on every frame
  std::string text;                              // the config as read, for the run file
};

AnimateConfig read_animate_config(const std::filesystem::path& path);

}  // namespace lp::cli
