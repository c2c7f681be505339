#include "app/cli/commands.h"

namespace lp::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"optimize", "fill a guide image with shape instances (the paper's stochastic optimization)", cmd_optimize},
      {"render", "render a pattern file to an image (.png, .jpg, .tif, .exr) or its outlines (.svg)", cmd_render},
      {"animate", "sway a pattern with harmonic motion; write frames, MP4 video and per-frame z", cmd_animate},
      {"score", "score a pattern against a guide: the paper's z and the default objective's", cmd_score},
      {"export", "export a pattern (and its animation) as a glTF scene and a point-cloud sequence", cmd_export},
      {"replay", "turn a run's reference snapshots into a short video of the convergence (.mp4, .gif)", cmd_replay},
      {"sweep", "run an experiment's grid of runs in parallel, resumably, with an HDF5 index (docs/sweeps.md)",
       cmd_sweep},
      {"studio",
       "serve the studio page: set up, watch, pause and stop runs, preview animations, compare runs (docs/studio.md)",
       cmd_studio},
      {"demo", "optimize and animate the bundled guide, with its convergence plot (the README's main job)", cmd_demo},
      {"options", "every config option with its default, range and meaning (--json for programs)", cmd_options},
      {"completion", "print a bash completion script made from these commands' options", cmd_completion},
  };
  return list;
}

}  // namespace lp::cli
