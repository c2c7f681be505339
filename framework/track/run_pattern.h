#pragma once
// The final pattern of an optimizer run file (docs/run-file-format.md, "/pattern"), for the
// commands that take RUN.h5 where they take PATTERN.json (export, and animate once it uses it).
// The file is input like any other: its schema, its row type and every value are checked, the
// last by the pattern file's own reader, so errors read like the pattern file's:
//   "run.h5: /pattern/final: /instances/3/scale = -2: must be > 0".
#include <filesystem>

#include "framework/pattern/pattern.h"
#include "framework/pattern/pattern_io.h"

namespace lp {

// Fails (InputError) on a file that is not a lightplan run file of schema version 1, on a run
// that has not finished (/pattern/final is written at its end), and on any bad value. Relative
// shape paths resolve against the run file's folder.
Pattern load_run_pattern(const std::filesystem::path& path, const PatternLimits& limits = {});

}  // namespace lp
