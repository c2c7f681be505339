#pragma once
// What animate reads from the optimizer's run file (docs/run-file-format.md) besides the final
// pattern (framework/track/run_pattern.h): the guide the run was optimized against, so the
// animation's per-frame fidelity needs no config.
#include <filesystem>
#include <string>

namespace lp {

// The root attribute guide_path ("" if absent or unreadable: the caller then has no guide).
std::string run_guide_path(const std::filesystem::path& run);

// True if the file starts with the HDF5 signature (so a run file is recognised by content).
bool is_hdf5_file(const std::filesystem::path& path);

}  // namespace lp
