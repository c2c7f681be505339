#include "app/jobs/option_sections.h"

#include <algorithm>
#include <array>

#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/core/error.h"
#include "framework/export/export_options.h"
#include "framework/objective/objective_registry.h"
#include "framework/optimize/config.h"
#include "framework/post/blur.h"
#include "strategies/registry.h"

namespace lp {

const std::vector<SectionSpec>& option_sections() {
  static const std::vector<SectionSpec> all = [] {
    std::vector<SectionSpec> out;
    for (auto list : {run_config_sections(), objective_option_sections(), strategy_option_sections(),
                      animation_sections(), frames_sections(), blur_sections(), export_sections()})
      for (auto& s : list) out.push_back(std::move(s));
    return out;
  }();
  return all;
}

std::vector<SectionSpec> select_sections(const std::vector<std::string>& ids) {
  const auto& all = option_sections();
  if (ids.empty()) return all;
  std::vector<SectionSpec> out;
  for (const std::string& id : ids) {
    bool found = false;
    for (const SectionSpec& s : all) {
      if (s.id != id && s.id.rfind(id + "/", 0) != 0) continue;
      found = true;
      if (std::none_of(out.begin(), out.end(), [&](const SectionSpec& o) { return o.id == s.id; })) out.push_back(s);
    }
    if (!found) {
      std::string known;
      for (const SectionSpec& s : all) known += (known.empty() ? "" : ", ") + s.id;
      fail_input("options", "'" + id + "': no such section (expected one of: " + known + ")");
    }
  }
  return out;
}

std::string default_text(const OptionSpec& o) {
  const Json& d = o.default_value;
  if (d.is_null()) return "-";
  if (d.is_number_float()) return quote_number(d.get<double>());
  if (d.is_array()) {
    std::string s;
    for (const Json& e : d)
      s += (s.empty() ? "" : ", ") + (e.is_number_float() ? quote_number(e.get<double>()) : e.dump());
    return "[" + s + "]";
  }
  if (d.is_object() && o.type == OptionType::Object) return "{}";
  return d.dump();
}

std::string range_column(const OptionSpec& o) {
  if (!o.choices.empty()) {
    std::string s;
    for (const auto& c : o.choices) s += (s.empty() ? "" : " | ") + c;
    return s;
  }
  return range_text(o.range, o.type == OptionType::Integer);
}

std::string help_column(const OptionSpec& o) {
  std::string h = o.help;
  if (!o.note.empty() && h.find(o.note) == std::string::npos && o.note != o.unit) h += " (" + o.note + ")";
  if (!o.absent.empty()) h += "; absent: " + o.absent;
  if (!o.section.empty()) h += " [section " + o.section + "]";
  return h;
}

namespace {

std::string where(const SectionSpec& s) {
  std::string w = s.pointer.empty() ? "the config's root" : s.pointer;
  for (auto it = s.select.begin(); it != s.select.end(); ++it) w += ", with \"" + it.key() + "\": " + it.value().dump();
  return w;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string rest_text(const SectionSpec& s) {
  std::string t;
  for (const auto& [value, id] : s.rest_sections) t += (t.empty() ? "" : ", ") + s.rest_key + " " + value + ": " + id;
  return "every other key is read by the section its \"" + s.rest_key + "\" picks (" + t + ")";
}

}  // namespace

std::string options_table(const std::vector<SectionSpec>& sections) {
  std::string out;
  for (const SectionSpec& s : sections) {
    if (!out.empty()) out += "\n";
    out += s.id + ": " + s.title + " (" + where(s) + ")\n";
    if (!s.help.empty()) out += "  " + s.help + "\n";
    std::vector<std::array<std::string, 6>> rows = {{"key", "type", "default", "range", "unit", "meaning"}};
    for (const OptionSpec& o : s.options)
      rows.push_back({o.key, option_type_name(o.type), default_text(o), range_column(o), o.unit, help_column(o)});
    std::array<std::size_t, 5> width{};
    for (const auto& r : rows)
      for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
    for (const auto& r : rows) {
      std::string line = " ";
      for (std::size_t c = 0; c < width.size(); ++c) {
        line += "  ";  // appended, not "literal" + string: GCC 12 warns (-Wrestrict) on the insert
        line += pad(r[c], width[c]);
      }
      out += line + "  " + r[5] + "\n";
    }
    if (!s.rest_key.empty()) out += "  " + rest_text(s) + "\n";
  }
  return out;
}

std::string options_markdown(const std::vector<SectionSpec>& sections) {
  auto cell = [](std::string t) {
    std::string o;
    for (char c : t) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
  };
  std::string out;
  for (const SectionSpec& s : sections) {
    out += "\n## `" + s.id + "`: " + s.title + "\n\n";
    out += "At " + (s.pointer.empty() ? std::string("the config's root") : "`" + s.pointer + "`");
    for (auto it = s.select.begin(); it != s.select.end(); ++it)
      out += ", with `\"" + it.key() + "\": " + it.value().dump() + "`";
    out += s.help.empty() ? ".\n\n" : ". " + s.help + "\n\n";
    if (s.options.empty()) out += "No options.\n";
    else out += "| key | type | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
    for (const OptionSpec& o : s.options)
      out += "| `" + o.key + "` | " + option_type_name(o.type) + " | `" + cell(default_text(o)) + "` | " +
             cell(range_column(o)) + " | " + o.unit + " | " + cell(help_column(o)) + " |\n";
    if (!s.rest_key.empty()) {
      out += '\n';  // appended, not "literal" + string: GCC 12 warns (-Wrestrict) on the insert
      out += cell(rest_text(s)) + ".\n";
    }
  }
  return out;
}

}  // namespace lp
