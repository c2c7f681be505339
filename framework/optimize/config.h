#pragma once
// The root of an optimize config. `lightplan options config guide stop track` lists every key
// with its default, range and meaning from the describe()s below and in config.cpp; in short:
//
//   "guide":    "plan.png" or {"path", "channel": "luminance", "invert": false (true with a frames
//               mask: the shapes are then the shadows), "aspect": "refuse",
//               "max_side": 16384}                       paths relative to the config's folder
//   "size":     [width, height]        default: the guide's size fitted within 512 on its long side
//   "shapes":   ["builtin:triangle", "builtin:square", "builtin:circle"] (the default; or glTF paths)
//   "seed":     1                      every random number derives from it
//   "threads":  0                      0: every core
//   "objective": {"type": "mean_abs"}  what is minimised (framework/objective/objective_registry.h)
//   "strategy": {"type": "local_search", ...}  (strategies/<type>/<type>.cpp documents its options)
//               or a list of such blocks run one after another (strategies/pipeline/pipeline.cpp)
//   "stop":     {"z0": 0, "max_seconds": 60, "max_iterations": 0, "max_evaluations": 0,
//               "converge": true, "converge_window_s": 2, "converge_fraction": 0.1,
//               "converge_threshold": 0.0001}
//               (0 = no limit, except z0 where 0 means "stop only at a perfect match"; converge:
//               end once z has stalled, max_seconds being the cap, framework/optimize/rule_stalled.h)
//   "track":    {"pattern_every": 10, "preview": true, "preview_every_s": 1, "flush_every_s": 1,
//               "reference_images": 96,  (long side of each snapshot's preview in the run file; 0: none)
//               "candidates_every": 1, "candidates_mb_per_min": 20, "mb_per_min": 50}  (which z_candidates rows are
//               kept)
//
// Sections other commands read (kConfigSections) are let through untouched; any other key is an
// error naming it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"
#include "framework/image/guide.h"
#include "framework/objective/objective_registry.h"
#include "framework/optimize/budget.h"

namespace lp {

struct TrackOptions {
  int pattern_every = 10;
  bool preview = true;
  double preview_every_s = 1.0;
  double flush_every_s = 1.0;
  int reference_images = 96;
  int candidates_every = 1;
  double candidates_mb_per_min = 20.0;
  double mb_per_min = 50.0;

  template <class V>
  void describe(V& v) {
    v.integer("pattern_every", pattern_every, Range{0, 1 << 30},
              "record the reference at an accepted iteration at most every N iterations",
              {.unit = "iterations", .note = "0: never", .refusal = "must be an integer >= 0 (0: never)"});
    v.boolean("preview", preview, "write <output>.preview.png while running");
    v.number("preview_every_s", preview_every_s, at_least(0), "rewrite the preview at most this often", {.unit = "s"});
    v.number("flush_every_s", flush_every_s, open_closed(0, 1), "flush the run file at least this often",
             {.unit = "s"});
    v.integer("reference_images", reference_images, Range{0, 1024},
              "long side of each snapshot's preview in /references/images (the analysis' Figure 5 row)",
              {.unit = "pixels", .note = "0: none"});
    v.integer("candidates_every", candidates_every, Range{1, 1 << 30},
              "keep every N-th iteration's row of /iterations/z_candidates (candidate_iteration names them)",
              {.unit = "iterations"});
    v.number("candidates_mb_per_min", candidates_mb_per_min, at_least(0),
             "cap on z_candidates' growth over the run's wall time; rows beyond it are skipped",
             {.unit = "MB/min", .note = "0: no cap"});
    v.number("mb_per_min", mb_per_min, at_least(0),
             "cap on the whole run file's growth over the run's wall time, from its first second: candidate rows and "
             "snapshots yield first, then rows of iterations that accepted nothing (/iterations/iteration names the "
             "rows kept)",
             {.unit = "MB/min", .note = "0: no cap"});
  }
};

struct RunConfig {
  std::string source;  // the config file's name, for messages
  std::filesystem::path guide_path;
  GuideOptions guide;
  int width = 0, height = 0;                                                                   // 0: from the guide
  std::vector<std::string> shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};  // resolved specs
  std::uint64_t seed = 1;
  int threads = 0;
  ObjectiveConfig objective;
  Json strategy = Json::object();                      // the strategy block or list, read by strategies/registry
  Budget stop{.max_seconds = 60.0, .converge = true};  // the "stop" block; the caller sets interrupt and clock
  TrackOptions track;
  Json document;  // the whole config after overrides, recorded in the run file
};

// Applies "a.b.c=value" to `doc`: value is taken as JSON if it parses, else as a string.
// Intermediate objects are created; a non-object on the way is an InputError naming the flag.
void apply_override(Json& doc, const std::string& assignment);

// Reads a "guide" member (a path, or {"path", "channel", "invert", "aspect", "max_side"}) into
// `path` (resolved against base_dir; unchanged if the block names none) and `options`. With
// `mask` (the config's frames.mask: black shapes on white), invert defaults to true, so the
// shapes, which a mask draws as shadow, go where the guide is dark; an explicit "invert": false
// with a mask is refused.
void read_guide_block(const Json& guide, const std::string& source, const std::filesystem::path& base_dir,
                      std::filesystem::path& path, GuideOptions& options, bool mask = false);
// True if the config's "frames" block says "mask": true.
bool frames_mask(const Json& root);

// Reads and validates the root config. Relative paths resolve against `base_dir`.
RunConfig read_run_config(const Json& doc, const std::string& source, const std::filesystem::path& base_dir);

// The listing of the root's keys ("config") and of the guide, stop and track blocks.
std::vector<SectionSpec> run_config_sections();

// The render size for a guide of `guide` size when the config gives none: fitted within
// `long_side` on its long side (never enlarged), aspect kept, at least 1 pixel.
void default_render_size(int guide_width, int guide_height, int long_side, int& width, int& height);

}  // namespace lp
