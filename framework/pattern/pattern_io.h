#pragma once
// Reading and writing pattern files (JSON). Reading validates every field and fails with one
// line naming the file and the JSON pointer: "p.json: /instances/3/scale = -2: must be > 0".
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/pattern/pattern.h"

namespace lp {

// What one instance may cost once read (its parsed JSON, about 1 KiB) and used (the pattern, the
// renderer's and the motion's state): the instance limit is the memory budget over this, 786,432
// instances at the default budget (docs/limits.md).
inline constexpr std::size_t kBytesPerInstance = 2048;
std::size_t default_max_instances();

// The largest |x|, |y| and scale a pattern file may give an instance, in pixels.
inline constexpr double kMaxPlacement = 1e6;

struct PatternLimits {
  int max_side = 16384;
  std::size_t max_instances = default_max_instances();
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
std::string resolve_shape_spec(const std::string& spec, const std::filesystem::path& base_dir,
                               const std::string& source);

}  // namespace lp
