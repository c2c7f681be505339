#pragma once
// The final pattern of an optimizer run file (docs/run-file-format.md, "/pattern"), for the
// commands that take RUN.h5 where they take PATTERN.json (export, and animate once it uses it).
// The file is input like any other: its schema, its row type and every value are checked, the
// last by the pattern file's own reader, so errors read like the pattern file's:
//   "run.h5: /pattern/final: /instances/3/scale = -2: must be > 0".
#include <filesystem>
#include <string>
#include <vector>

#include "framework/pattern/pattern.h"
#include "framework/pattern/pattern_io.h"
#include "framework/track/hdf5_util.h"

namespace lp {

// Fails (InputError) on a file that is not a lightplan run file of schema version 1 to 3, on a
// run that has not finished (/pattern/final is written at its end), on a layered run (use
// load_run_layer or load_run_layers), and on any bad value. Relative shape paths resolve
// against the run file's folder.
Pattern load_run_pattern(const std::filesystem::path& path, const PatternLimits& limits = {});

// Every member has an initializer: a layer made from a bare pattern names only that
// (RunLayer{.pattern = ...}) and GCC 12's -Wmissing-field-initializers stays quiet.
struct RunLayer {
  std::string name{};  // "" for a flat run
  Pattern pattern{};
  std::string guide_path{};  // the guide the layer was optimized against ("" if not recorded)
  // The objective block it was optimized under: its config's "objective", else {"type": the
  // file's objective attribute} (files written before the config named it); null if neither.
  Json objective{};
  Json config{};  // the config it was optimized with, as recorded (null if none)
};

// Every layer of a layered run (/layers/<k>, in compositing order), or the one flat run. With
// `unfinished`, a layered run stopped or killed before its last layer gives its finished layers
// (at least the first, whose errors are reported as without it) and the names of the others.
std::vector<RunLayer> load_run_layers(const std::filesystem::path& path, const PatternLimits& limits = {},
                                      std::vector<std::string>* unfinished = nullptr);

// Rows of a run's instance table as a pattern, checked as a pattern file is (errors name `where`),
// with their ids when the table has them (`with_ids`): "run.h5: /pattern/final: /instances/4/id
// = 7: duplicate of /instances/1/id".
Pattern pattern_from_rows(const std::vector<h5::InstanceRow>& rows, std::int64_t width, std::int64_t height,
                          const Json& shapes, const std::string& where, const std::filesystem::path& base_dir,
                          const PatternLimits& limits = {}, bool with_ids = false);

// One layer by name or index ("" for a flat run; InputError listing the layers otherwise).
RunLayer load_run_layer(const std::filesystem::path& path, const std::string& layer, const PatternLimits& limits = {});

}  // namespace lp
