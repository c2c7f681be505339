#pragma once
// DIR/index.h5, the one file analysis opens for a sweep (layout: docs/experiments.md):
//   root attributes  schema "lightplan-sweep", schema_version 1, name, kind, experiment (the
//                    definition as JSON), experiment_path, target_z, planned, finished,
//                    skipped (JSON list of {point, reason}), updated (ISO 8601 UTC)
//   /summary/*       one row per planned run, in plan order: id, point (JSON), seed, status,
//                    file (relative to DIR), z_final, evaluations, iterations, wall_s,
//                    evaluations_to_target, z_static, z_mean, z_worst, frames
//   /runs/<id>       external link to the root of each run file that exists
// It is rebuilt from the run files, never edited, and replaced atomically (temporary + rename)
// under DIR/index.lock, so processes of one sweep (a Slurm array) can all rebuild it.
#include <filesystem>
#include <string>
#include <vector>

#include "app/sweep/experiment.h"
#include "app/sweep/run_file.h"

namespace lp {

inline constexpr const char* kSweepSchema = "lightplan-sweep";
inline constexpr int kSweepSchemaVersion = 1;

struct IndexRow {
  const PlannedRun* run;
  std::string file;  // relative to the sweep folder
  RunFileInfo info;
};

// The run file of `run` inside `dir` ("runs/<id>.h5", or "runs/<id>/animation.h5").
std::string run_output(const Experiment& e, const PlannedRun& run);

// Reads every planned run's file and writes the index. Returns the rows it wrote.
std::vector<IndexRow> rebuild_index(const std::filesystem::path& dir, const Experiment& e, const Plan& plan);

// Checks an existing index: its schema, and that every run it calls finished has its file.
// Bad ones are InputErrors naming the index and the run.
void check_index(const std::filesystem::path& index);

}  // namespace lp
