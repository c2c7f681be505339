#pragma once
// The root of a layered run file (docs/run-file-format.md, schema version 3). A scene with
// "layers" is optimized layer by layer into one file: this writes the root's attributes (the
// scene's config, seed, versions, the layer count and names, status "running"); each layer's
// Hdf5Recorder then adds /layers/<k>, laid out like a flat run's root; finish_layered_run sets
// the scene's status and its aggregates (sums of iterations, evaluations, accepted and wall_s;
// z_initial and z_final are the means over the layers that finished).
#include <filesystem>
#include <string>
#include <vector>

#include "framework/optimize/observer.h"
#include "framework/track/hdf5_recorder.h"

namespace lp {

// Creates `path` (failing if it exists). `meta` gives the scene-wide attributes; its per-layer
// fields (strategy, guide, candidates) are left to the layers.
void create_layered_run(const std::filesystem::path& path, const RunMetadata& meta,
                        const std::vector<std::string>& layer_names);

// `summaries` holds one entry per layer that ran (in order); `status` is done, stopped or failed.
void finish_layered_run(const std::filesystem::path& path, const std::string& status, const std::string& reason,
                        const std::vector<RunSummary>& summaries);

}  // namespace lp
