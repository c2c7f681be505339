#pragma once
// Runs an experiment's planned runs as child `lightplan optimize|animate` processes, up to
// `jobs` at a time, and keeps DIR/index.h5 current after each one.
//
// Resuming: a run whose file says "done" is skipped; any other (missing, killed, stopped,
// failed) is redone after its stale outputs are removed. Each run holds DIR/runs/<id>.lock
// (flock) for as long as its child lives (the child inherits the lock), so a run still going in
// a killed sweep's orphan, in another sweep process or in another array task is waited for,
// never started twice.
#include <filesystem>
#include <functional>
#include <string>

#include "app/sweep/experiment.h"

namespace lp {

struct SweepOptions {
  std::filesystem::path dir;  // the sweep folder: index.h5, runs/
  int jobs = 1;
  int shard = 1, shards = 1;  // run the planned runs with position % shards == shard - 1
  std::string only;           // --run ID: just this run
  // What the sweep says, a line at a time without its newline; both required, since the sweep
  // prints nothing itself (the CLI shows `progress` on standard output unless --quiet, and
  // `problem` on its error stream).
  std::function<void(const std::string& line)> progress;  // "[3/12] run-0003 done in 4.2 s: z 0.01234"
  std::function<void(const std::string& line)> problem;   // why runs failed, or why the sweep stopped
};

// The argv of the child that performs `run` (for --list and for spawning).
std::vector<std::string> run_command(const Experiment& e, const PlannedRun& run, const std::filesystem::path& dir);

// Returns the exit code: 0 when every selected run is done, 1 when some failed, 130 when stopped
// by SIGINT/SIGTERM (children are stopped too; their runs are redone on the next sweep).
int run_sweep(const Experiment& e, const Plan& plan, const SweepOptions& options);

// The path of the running lightplan binary (children are the same program).
std::filesystem::path self_executable();

}  // namespace lp
