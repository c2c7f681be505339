#pragma once
// The one way lightplan reads a JSON document: every config, pattern and experiment file, every
// --set value, every JSON text kept in a run file's attributes and every request body of the
// studio goes through parse_json_text (or parse_json_file, which reads the file and calls it).
// Nothing else calls nlohmann's parser on outside text.
//
// What it refuses, each as an InputError "<source>: <what>" (exit code 2), before the values
// would be built (the limits in docs/limits.md):
//   - text longer than JsonLimits::max_bytes (a file: from its size, before it is read);
//   - arrays and objects nested deeper than max_depth (a 100,000-deep array once crashed the
//     program in nlohmann's recursive dump of the kept config);
//   - documents whose parsed values would take more than max_value_bytes of memory (counted
//     value by value while parsing, so a huge file stops early instead of exhausting memory);
//   - a key given twice in one object ("/seed: duplicate key"), which nlohmann would silently
//     resolve to the last one;
//   - anything after the document, a NUL byte included (nlohmann stops reading at a NUL);
//   - malformed JSON, with line and column: "malformed JSON at line 3, column 7: ...".
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace lp {

using Json = nlohmann::json;

struct JsonLimits {
  std::uint64_t max_bytes = 0;        // of the text
  int max_depth = 64;                 // arrays and objects inside one another
  std::uint64_t max_value_bytes = 0;  // estimated memory of the parsed values
};

// max_bytes = budget / 8, max_value_bytes = budget / 2, max_depth = 64 (docs/limits.md).
JsonLimits default_json_limits();

// Parses text that came from `source` (a file name, a flag, "request body").
Json parse_json_text(const std::string& text, const std::string& source,
                     const JsonLimits& limits = default_json_limits());

// Reads and parses a file; a missing file, a folder, a symbolic-link loop or an unreadable file
// is an InputError naming the path and the reason.
Json parse_json_file(const std::filesystem::path& path, const JsonLimits& limits = default_json_limits());

// For values that may be JSON or plain text (--set key=VALUE): the parsed value, or nullopt when
// `text` is not JSON at all. Text that is JSON but breaks a limit or repeats a key still throws.
std::optional<Json> parse_json_if_json(const std::string& text, const std::string& source,
                                       const JsonLimits& limits = default_json_limits());

// Depth of arrays and objects in `v` (0 for a scalar), counted without recursion.
int json_depth(const Json& v);

}  // namespace lp
