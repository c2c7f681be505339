#pragma once
// Reading the optimizer's run file (docs/run-file-format.md): the final pattern from
// /pattern/final with the /pattern group's width, height and shapes attributes, and the guide
// it was optimized against. Only what animate needs; the writer is framework/track.
#include <filesystem>
#include <string>

#include "framework/pattern/pattern.h"

namespace lp {

struct RunInput {
  Pattern pattern;
  std::string guide_path;  // root attribute guide_path ("" if absent)
  std::string status;      // root attribute status
};

// InputError naming the file for anything missing or malformed, or a run with no final pattern
// yet (still running, or failed).
RunInput load_run_input(const std::filesystem::path& path);

// True if the file starts with the HDF5 signature (so a RUN.h5 is recognised by content).
bool is_hdf5_file(const std::filesystem::path& path);

}  // namespace lp
