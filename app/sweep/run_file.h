#pragma once
// What the sweep needs to know about one run's output: whether it finished, and its summary for
// the index. Reads the optimizer's run file (docs/run-file-format.md) or an animation's
// animation.h5 as an SWMR reader, so a file that a live or killed run holds still opens.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

namespace lp {

struct RunFileInfo {
  // "pending" (no file), "unreadable", or the file's own status: "running" (being written, or
  // killed), "done", "stopped" (interrupted), "failed".
  std::string status = "pending";
  std::string stop_reason;
  double z_final = NAN, wall_s = NAN;
  std::int64_t iterations = -1, evaluations = -1;
  std::int64_t evaluations_to_target = -1;             // cumulative evaluations when z_reference first <= target_z
  double z_static = NAN, z_mean = NAN, z_worst = NAN;  // animation runs
  std::int64_t frames = -1;

  // Only "done" counts: a stopped run was interrupted before its budget ran out, so a rerun
  // redoes it like a failed or killed one.
  bool finished() const { return status == "done"; }
};

// The optimizer's run file. A file of another schema or schema_version is an InputError naming
// it; any other problem reading it makes the status "unreadable".
RunFileInfo read_run_file(const std::filesystem::path& path, double target_z);

// DIR/animation.h5 of `lightplan animate`: done when it exists whole and was not stopped early.
RunFileInfo read_animation_file(const std::filesystem::path& path);

}  // namespace lp
