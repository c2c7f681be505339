#pragma once
// Telling the optimizer's run file (docs/run-file-format.md) from a pattern file; the run's
// layers, patterns and guides are read by framework/track/run_pattern.h.
#include <filesystem>
#include <string>

namespace lp {

// True if the file starts with the HDF5 signature (so a run file is recognised by content).
bool is_hdf5_file(const std::filesystem::path& path);

}  // namespace lp
