#pragma once
// What a config option is, as data: its key, type, default, range, choices, unit and help. An
// Options struct declares its options once, in a `template <class V> void describe(V& v)` member;
// OptionReader (option_reader.h) visits it to read and check a JSON block, SpecCollector
// (option_collector.h) to list the options with the defaults of a default-constructed struct.
// `lightplan options`, docs/options.md and the studio are made from these lists.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace lp {

using Json = nlohmann::json;

enum class OptionType { Integer, Number, Boolean, String, Choice, Array, Object };
const char* option_type_name(OptionType t);  // "integer", "number", ... as in the JSON listing

// An interval of allowed values; an infinite end is no bound. Range{1, 4096} is [1, 4096].
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false, max_exclusive = false;

  bool has_min() const { return min > -std::numeric_limits<double>::infinity(); }
  bool has_max() const { return max < std::numeric_limits<double>::infinity(); }
  bool contains(double v) const;
};

inline constexpr Range any_value() { return {}; }
inline constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
inline constexpr Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
inline constexpr Range open_range(double lo, double hi) { return {lo, hi, true, true}; }    // (lo, hi)
inline constexpr Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)
inline constexpr Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]

// The optional parts of an option's declaration, by name: {.unit = "pixels", .note = "0: none"}.
struct Details {
  // Every member has an initializer, so GCC 12 does not warn about the ones a declaration omits.
  std::string_view unit{};     // "pixels", "degrees", "s", ...
  std::string_view note{};     // said after a range refusal and in the listing: "0: no limit"
  std::string_view refusal{};  // replaces the generated "must be ..."; "{}" stands for the given string
  bool says_integer = true;    // integer refusals read "must be an integer in [1, 64]" (false: "must be in [1, 64]")
  std::string_view absent{};   // what leaving the key out means when no value stands for it (default null)
};

struct OptionSpec {
  std::string key{};
  OptionType type = OptionType::Number;
  Json default_value{};  // null: see `absent`
  Range range{};         // integer and number options
  std::vector<std::string> choices{};
  std::string unit{}, note{}, help{}, absent{};
  std::string section{};    // object options: the id of the section listing the object's own keys
  std::string shorthand{};  // a string value stands for {shorthand: value} (the guide's path)
};

struct SectionSpec {
  std::string id{};       // "strategy/cell_heuristic", "strategy/simulated_annealing/schedule"
  std::string pointer{};  // where the block is in a config: "/strategy"
  std::string title{}, help{};
  Json select{};  // keys that pick this section among others at the same pointer: {"type": "cell_heuristic"}
  std::vector<OptionSpec> options{};
  // Keys not listed are read by another section, chosen by the value of `rest_key`:
  // {"random": "strategy/random_search", ...} (simulated annealing's moves).
  std::string rest_key{};
  std::vector<std::pair<std::string, std::string>> rest_sections{};
};

// The refusal for a value outside `range`: "must be an integer in [1, 4096]", "must be >= 0 (0: no
// limit)" (the note in brackets), or details.refusal. Integer bounds print as integers, number
// bounds in the shortest round-trip form.
std::string range_refusal(OptionType type, const Range& range, const Details& details);
// The refusal for a string that is none of the choices: `must be "a", "b" or "c"`, or
// details.refusal with "{}" replaced by the string given.
std::string choice_refusal(const std::string& given, const std::vector<std::string>& choices, const Details& details);
// "[1, 4096]", "(0, 1]", ">= 0", "> 0" or "" (no bound), as the listing shows a range.
std::string range_text(const Range& range, bool integer);

// {"version": 1, "sections": [...]}: the documented format of `lightplan options --json`
// (docs/options.md).
Json sections_json(const std::vector<SectionSpec>& sections);
inline constexpr int kOptionsFormatVersion = 1;

}  // namespace lp
