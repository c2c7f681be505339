#include "framework/core/option_spec.h"

#include "framework/core/error.h"

namespace lp {

const char* option_type_name(OptionType t) {
  switch (t) {
    case OptionType::Integer:
      return "integer";
    case OptionType::Number:
      return "number";
    case OptionType::Boolean:
      return "boolean";
    case OptionType::String:
      return "string";
    case OptionType::Choice:
      return "choice";
    case OptionType::Array:
      return "array";
    case OptionType::Object:
      return "object";
  }
  return "?";
}

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  return max_exclusive ? v < max : v <= max;
}

namespace {

std::string bound(double v, bool integer) {
  return integer ? std::to_string(static_cast<long long>(v)) : quote_number(v);
}

Json bound_json(double v, bool integer) { return integer ? Json(static_cast<long long>(v)) : Json(v); }

std::string with_note(std::string what, std::string_view note) {
  if (!note.empty()) what += " (" + std::string(note) + ")";
  return what;
}

}  // namespace

// Appended in order, never "literal" + a temporary string: that operator inserts at the front of
// the temporary, where GCC 12 at -O3 sees an overlapping memcpy that cannot happen (-Wrestrict,
// GCC bug 105329).
std::string range_text(const Range& r, bool integer) {
  std::string text;
  if (r.has_min() && r.has_max())
    text.append(r.min_exclusive ? "(" : "[")
        .append(bound(r.min, integer))
        .append(", ")
        .append(bound(r.max, integer))
        .append(r.max_exclusive ? ")" : "]");
  else if (r.has_min()) text.append(r.min_exclusive ? "> " : ">= ").append(bound(r.min, integer));
  else if (r.has_max()) text.append(r.max_exclusive ? "< " : "<= ").append(bound(r.max, integer));
  return text;
}

std::string range_refusal(OptionType type, const Range& range, const Details& d) {
  if (!d.refusal.empty()) return std::string(d.refusal);
  const bool integer = type == OptionType::Integer;
  std::string what = "must be";
  if (integer && d.says_integer) what += " an integer";
  const std::string text = range_text(range, integer);
  if (!text.empty()) what += (range.has_min() && range.has_max() ? " in " : " ") + text;
  return with_note(what, d.note);
}

std::string choice_refusal(const std::string& given, const std::vector<std::string>& choices, const Details& d) {
  if (!d.refusal.empty()) {
    std::string what(d.refusal);
    if (const auto at = what.find("{}"); at != std::string::npos) what.replace(at, 2, given);
    return what;
  }
  std::string what = "must be ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) what += i + 1 == choices.size() ? " or " : ", ";
    what += "\"" + choices[i] + "\"";
  }
  return with_note(what, d.note);
}

Json sections_json(const std::vector<SectionSpec>& sections) {
  Json list = Json::array();
  for (const SectionSpec& s : sections) {
    Json options = Json::array();
    for (const OptionSpec& o : s.options) {
      const bool integer = o.type == OptionType::Integer;
      options.push_back({{"key", o.key},
                         {"type", option_type_name(o.type)},
                         {"default", o.default_value},
                         {"min", o.range.has_min() ? bound_json(o.range.min, integer) : Json()},
                         {"max", o.range.has_max() ? bound_json(o.range.max, integer) : Json()},
                         {"min_exclusive", o.range.has_min() && o.range.min_exclusive},
                         {"max_exclusive", o.range.has_max() && o.range.max_exclusive},
                         {"choices", o.choices},
                         {"unit", o.unit},
                         {"note", o.note},
                         {"help", o.help},
                         {"absent", o.absent},
                         {"section", o.section},
                         {"shorthand", o.shorthand}});
    }
    Json rest = Json();
    if (!s.rest_key.empty()) {
      rest = {{"key", s.rest_key}, {"sections", Json::object()}};
      for (const auto& [value, id] : s.rest_sections) rest["sections"][value] = id;
    }
    list.push_back({{"id", s.id},
                    {"pointer", s.pointer},
                    {"title", s.title},
                    {"help", s.help},
                    {"select", s.select.is_null() ? Json::object() : s.select},
                    {"options", options},
                    {"rest", rest}});
  }
  return {{"version", kOptionsFormatVersion}, {"sections", list}};
}

}  // namespace lp
