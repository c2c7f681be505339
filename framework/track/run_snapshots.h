#pragma once
// The reference snapshots a run recorded while it optimized (docs/run-file-format.md,
// "/references"), for `lightplan replay`: each layer's in order, read one at a time so a long
// run's thousands of snapshots never sit in memory together. The run file is opened read-only.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/track/run_pattern.h"

namespace lp {

class RunSnapshots {
 public:
  // The snapshots of every layer (`layer` empty) or of one (its name or index); a flat run is one
  // layer. InputError naming the file and /references when no chosen layer recorded any (the run
  // had track.pattern_every = 0, or stopped before its first accepted iteration).
  RunSnapshots(const std::filesystem::path& run, const std::string& layer);
  ~RunSnapshots();
  RunSnapshots(const RunSnapshots&) = delete;
  RunSnapshots& operator=(const RunSnapshots&) = delete;

  struct Layer {
    RunLayer final;     // its name, final pattern (size and shapes)
    std::string group;  // "" or "/layers/<k>"
    std::vector<std::int64_t> iteration, first, count;
  };
  // The chosen layers in compositing order; the ones before the first chosen, for what lies under.
  const std::vector<Layer>& layers() const { return layers_; }
  const std::vector<RunLayer>& below() const { return below_; }
  std::size_t snapshots() const;
  // Snapshot j of chosen layer k, checked as a pattern file is.
  Pattern read(std::size_t k, std::size_t j) const;

 private:
  std::filesystem::path path_;
  long long file_ = -1;  // hid_t
  std::vector<Layer> layers_;
  std::vector<RunLayer> below_;
};

}  // namespace lp
