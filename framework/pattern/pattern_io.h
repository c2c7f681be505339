#pragma once
// Reading and writing pattern files (JSON). Reading validates every field and fails with one
// line naming the file and the JSON pointer: "p.json: /instances/3/scale = -2: must be > 0".
#include <filesystem>
#include <string>

#include "framework/core/json_reader.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct PatternLimits {
  int max_side = 16384;
  std::size_t max_instances = 1'000'000;
};

// Relative shape paths resolve against the pattern file's folder.
Pattern load_pattern(const std::filesystem::path& path, const PatternLimits& limits = {});
Pattern pattern_from_json(const Json& doc, const std::string& source, const std::filesystem::path& base_dir,
                          const PatternLimits& limits = {});

// Shape paths are written relative to `base_dir` (the folder the file will live in).
Json pattern_to_json(const Pattern& pattern, const std::filesystem::path& base_dir);
// Writes atomically (temporary name, then rename).
void save_pattern(const std::filesystem::path& path, const Pattern& pattern);

// The files a pattern was read from: `path` and its shape files (not the built-in shapes), for
// refuse_outputs_over_inputs.
std::vector<std::filesystem::path> pattern_inputs(const std::filesystem::path& path, const Pattern& pattern);

// Resolves a shape spec named in `source` against `base_dir`: builtins stay as they are, paths
// become absolute and normalised. Fails on an empty spec or an unknown builtin.
std::string resolve_shape_spec(const std::string& spec, const std::filesystem::path& base_dir, const std::string& source);

}  // namespace lp
