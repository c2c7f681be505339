#pragma once
// An experiment definition (docs/experiments.md) and its expansion into runs. Expansion is pure
// and deterministic: the same file gives the same runs, in the same order, with the same ids, on
// every machine, so `--shard K/N`, `--run ID` and `--list` agree between the processes of a
// Slurm array or GNU parallel without talking to each other.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"

namespace lp {

enum class ExperimentKind { Optimize, Animate };

struct PlannedRun {
  std::string id;        // "run-0007-1a2b3c4d": position among the valid runs, hash of point + seed
  std::size_t position;  // 0-based, among the valid runs (what --shard selects on)
  Json point;            // {"strategy.lambda_cre": 0.3, ...}: this run's grid values
  std::uint64_t seed;
  Json config;  // the whole config the run gets (base + point + seed + budget)
};

struct SkippedPoint {
  Json point;
  std::string reason;  // the validator's own message
};

struct Experiment {
  std::filesystem::path path;  // absolute
  std::string name;            // "name" or the file's stem
  ExperimentKind kind = ExperimentKind::Optimize;
  Json document;  // the file as written, recorded in the index
  Json base;      // the base config, paths made absolute
  Json grid;      // {"key": [values...]}, keys sorted (nlohmann's objects are)
  std::vector<std::uint64_t> seeds;
  double target_z = 0.0;  // 0: none
  int threads = 1;        // per run
  bool skip_invalid = true;
  // kind "animate": the optimize run whose pattern is animated, and the frame count.
  Json source_config;  // empty unless animate
  int frames = 0;
  std::filesystem::path guide;  // absolute; the guide every run (and the source) uses
};

struct Plan {
  std::vector<PlannedRun> runs;
  std::vector<SkippedPoint> skipped;
};

// Reads and checks the file; every problem is an InputError naming the file and JSON pointer.
Experiment read_experiment(const std::filesystem::path& path);

// Expands the grid (keys in sorted order, the last varying fastest, seeds innermost) and validates
// every point with the code that will read it (the strategy's own validate()). Invalid points
// are skipped and listed when skip_invalid; otherwise, or when none is left, an InputError.
Plan expand(const Experiment& e);

// FNV-1a 64 of `text`, mixed,, as 16 hex digits (stable across platforms, unlike std::hash).
std::string stable_hash(const std::string& text);

}  // namespace lp
