#pragma once
// What `lightplan optimize` does after reading its flags, as two calls the CLI and the studio
// share, so both write the same run files: prepare_optimize reads and checks every layer's
// config, strategy, guide and shapes and every output path before anything is written;
// run_optimize optimizes the layers in turn into the run file and writes the pattern files and
// the render. The caller limits threads (tbb::global_control or a task_arena around the call).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/jobs/job_warnings.h"
#include "framework/core/json_reader.h"
#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/optimize/config.h"
#include "framework/optimize/run_clock.h"
#include "framework/optimize/observer.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"
#include "framework/track/hdf5_recorder.h"
#include "strategies/pipeline/pipeline.h"

namespace lp::jobs {

struct OptimizeRequest {
  OptimizeRequest() = default;
  // The common request: a config (and its file) run into `out`, its warnings said to `warn_`; the
  // fields below keep their defaults.
  OptimizeRequest(Json doc_, std::filesystem::path config_, std::filesystem::path out_, WarnFn warn_,
                  bool force_ = false, std::string size_flag_ = {})
      : doc(std::move(doc_)), config(std::move(config_)), out(std::move(out_)), force(force_),
        size_flag(std::move(size_flag_)), warn(std::move(warn_)) {}

  Json doc;                      // the whole config, flags applied
  std::filesystem::path config;  // its file: messages and relative paths (empty: none, the defaults)
  std::filesystem::path out;     // RUN.h5
  bool force = false;
  std::string size_flag;  // "--size" when a flag set the render size: a size error names it
  // For a config that is no file (the Python module's dict): its name in messages, and the folder
  // its relative paths resolve against. Empty: from `config`.
  std::string source;
  std::filesystem::path base_dir;
  // Makes each layer's strategy instead of its config's "strategy" (a Python strategy); its
  // errors, like the config's, come before anything is written.
  std::function<std::unique_ptr<Pipeline>(const RunConfig&)> strategy;
  // A guide already in memory (1 channel, V in [0, 1], any size; a Python array) instead of the
  // config's guide path: fitted to the render size by the config's guide options like a file's
  // pixels. Not for a config with layers. The run file records guide_path "(array)", no SHA-1.
  const Image* guide_image = nullptr;
  WarnFn warn;  // what a front end does with a warning (a shape's, say); required
};

struct OptimizeLayer {
  std::string name;
  RunConfig cfg;
  std::unique_ptr<Pipeline> strategy;
  Image guide;
  ShapeSet shapes;
  std::unique_ptr<Objective> objective;  // the config's "objective", for this layer's guide
  Pattern pattern;
  std::filesystem::path pattern_out;
};

struct PreparedOptimize {
  Json doc;
  bool layered = false;
  bool force = false;
  std::vector<OptimizeLayer> layers;
  std::filesystem::path out, render_out, preview_out;  // out empty: no run file and no other output
  const Image* guide_image = nullptr;
  int width = 0, height = 0;
  int threads = 0;  // the config's, 0 resolved to every core
  RunMetadata scene_meta;
};

// What run_optimize calls besides the run file's recorder.
struct OptimizeHooks {
  const std::atomic<bool>* interrupt = nullptr;  // the artist's stop, checked once per iteration
  const RunClock* clock = nullptr;  // max_seconds and wall_s on it (the studio's pausable one); null: steady
  bool quiet = false;               // no progress line
  bool terminal = false;            // the progress line may redraw itself
  FILE* progress = nullptr;         // where the progress line goes (the front end's choice); null: none
  // Observers added to every layer's (the studio's live view and pause).
  std::function<void(std::size_t layer, Observers&)> add_observers;
  std::function<void(std::size_t layer, const OptimizeLayer&)> on_layer_begin;
  std::function<void(std::size_t layer, const OptimizeLayer&, const RunSummary&, bool later_skipped)> on_layer_end;
};

struct OptimizeResult {
  std::vector<RunSummary> summaries;  // one per layer that ran
  bool interrupted = false;
};

// Throws InputError for bad input (naming the file and the field) before anything is written.
PreparedOptimize prepare_optimize(OptimizeRequest request);
OptimizeResult run_optimize(PreparedOptimize& job, const OptimizeHooks& hooks);

// How errors name the config: its file, or "optimize" when the command runs without one.
std::string config_source(const std::filesystem::path& config);

// The guide path and the shape specs given beside a config (--guide, --shapes, or the Python
// keywords), written into it absolute so they are validated like the file's own keys.
void set_config_guide(Json& doc, const std::string& path);
void set_config_shapes(Json& doc, const std::vector<std::string>& specs);

// "builtin:..." as given; a path made absolute, so the run file records where it was.
std::string absolute_spec(const std::string& spec);

}  // namespace lp::jobs
