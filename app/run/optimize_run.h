#pragma once
// One optimize run from a config document: every layer's config, strategy, guide and shapes read
// and checked before anything is written, then each layer optimized into the run file, its
// pattern file and the render written (app/cli/cmd_optimize.cpp documents the outputs). Shared by
// `lightplan optimize` and the Python module's lightplan.optimize (python/optimize.cpp), so both
// write the same run files.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/image/image.h"
#include "framework/optimize/config.h"
#include "framework/optimize/observer.h"
#include "strategies/pipeline/pipeline.h"

namespace lp {

struct OptimizeRequest {
  Json doc;                             // the config after its overrides (an object)
  std::string source;                   // the config's name in messages
  std::filesystem::path base_dir;       // relative paths in the config resolve against it
  std::filesystem::path out;            // the run file; empty: no run file and no other output
  bool force = false;                   // overwrite existing outputs
  bool quiet = false;                   // no progress line on stderr
  bool report = false;                  // a summary line per layer on stdout (the CLI's)
  Observers observers;                  // watch every layer, after the run file's recorder
  // Makes each layer's strategy instead of its config's "strategy" (Python strategies); its
  // errors, like the config's, come before anything is written.
  std::function<std::unique_ptr<Pipeline>(const RunConfig&)> strategy;
  // A guide already in memory (1 channel, V in [0, 1], any size; a Python array) instead of the
  // config's guide path: fitted to the render size by the config's guide options like a file's
  // pixels. Not for a config with layers. The run file records guide_path "(array)", no SHA-1.
  const Image* guide_image = nullptr;
  const std::atomic<bool>* interrupt = nullptr;  // stop_flag() when null
  bool signals = false;  // install the stop signals (SIGINT, SIGTERM) once every input is checked
};

struct OptimizeResult {
  std::vector<std::string> layers;         // layer names ("" for a config without layers)
  std::vector<Pattern> patterns;           // the best pattern of each layer run
  std::vector<RunSummary> summaries;       // one per layer run (later layers are skipped after a stop)
  std::vector<std::filesystem::path> written;  // every output file, the run file first
  bool interrupted = false;
};

OptimizeResult run_optimize(const OptimizeRequest& request);

// The guide path and the shape specs given beside a config (--guide, --shapes, or the Python
// keywords), written into it absolute so they are validated like the file's own keys.
void set_config_guide(Json& doc, const std::string& path);
void set_config_shapes(Json& doc, const std::vector<std::string>& specs);

}  // namespace lp
