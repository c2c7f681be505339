#pragma once
// Lists an Options struct's options by visiting its describe() (option_reader.h shows one) on a
// default-constructed struct, so every default in the listing is the one the reader keeps.
//
//   std::vector<SectionSpec> s = collect_sections<CellHeuristic::Options>(
//       {.id = "strategy/cell_heuristic", .pointer = "/strategy", .title = "...", .help = "..."});
//
// An object option adds a section of its own after its parent: "<id>/<key>" at "<pointer>/<key>"
// ("<key>" for an object at the root).
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/option_spec.h"

namespace lp {

class SpecCollector {
 public:
  // Fills `out[index]`, appending the sections of nested objects to `out`.
  SpecCollector(std::vector<SectionSpec>& out, std::size_t index) : out_(out), index_(index) {}

  template <class T>
  void integer(const std::string& key, T& field, Range range, std::string_view help, Details d = {}) {
    add(spec(key, OptionType::Integer, Json(field), help, d, range));
  }
  template <class T>
  void number(const std::string& key, T& field, Range range, std::string_view help, Details d = {}) {
    add(spec(key, OptionType::Number, Json(static_cast<double>(field)), help, d, range));
  }
  void boolean(const std::string& key, bool& field, std::string_view help, Details d = {}) {
    add(spec(key, OptionType::Boolean, Json(field), help, d));
  }
  void string(const std::string& key, std::string& field, std::string_view help, Details d = {}) {
    add(spec(key, OptionType::String, Json(field), help, d));
  }
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*> names,
              std::string_view help, Details d = {}) {
    OptionSpec s = spec(key, OptionType::Choice, Json(field), help, d);
    s.choices.assign(names.begin(), names.end());
    add(std::move(s));
  }
  template <class E>
  void choice(const std::string& key, E& field, std::initializer_list<std::pair<const char*, E>> choices,
              std::string_view help, Details d = {}) {
    OptionSpec s = spec(key, OptionType::Choice, Json(), help, d);
    for (const auto& [n, e] : choices) {
      s.choices.emplace_back(n);
      if (e == field && s.default_value.is_null() && d.absent.empty()) s.default_value = n;
    }
    add(std::move(s));
  }
  template <class O>
  void object(const std::string& key, O& nested, std::string_view help, Details d = {}) {
    const SectionSpec& self = out_[index_];
    // The root's objects are sections of their own name ("track"), deeper ones keep the path.
    SectionSpec child{.id = self.pointer.empty() ? key : self.id + "/" + key,
                      .pointer = self.pointer + "/" + key,
                      .title = std::string(help)};
    out_.push_back(std::move(child));
    const std::size_t at = out_.size() - 1;
    SpecCollector inner(out_, at);
    nested.describe(inner);
    OptionSpec s = spec(key, OptionType::Object, Json::object(), help, d);
    for (const OptionSpec& o : out_[at].options)
      if (!o.default_value.is_null()) s.default_value[o.key] = o.default_value;
    s.section = out_[at].id;
    add(std::move(s));
  }
  template <class F>
  void custom(const OptionSpec& s, F&&) {
    add(s);
  }
  void rest(const std::string& key, std::initializer_list<std::pair<const char*, const char*>> sections) {
    out_[index_].rest_key = key;
    for (const auto& [value, id] : sections) out_[index_].rest_sections.emplace_back(value, id);
  }
  void allow(std::initializer_list<const char*>) {}

 private:
  static OptionSpec spec(const std::string& key, OptionType type, Json def, std::string_view help, const Details& d,
                         Range range = {}) {
    OptionSpec s;
    s.range = range;
    s.key = key;
    s.type = type;
    s.default_value = d.absent.empty() ? std::move(def) : Json();
    // Strings made from the views, not assigned them: GCC 12 at -O3 sees an overlapping memcpy
    // in string::assign(string_view) that cannot happen (-Wrestrict, GCC bug 105329).
    s.help = std::string(help);
    s.unit = std::string(d.unit);
    s.note = std::string(d.note);
    s.absent = std::string(d.absent);
    return s;
  }
  void add(OptionSpec s) { out_[index_].options.push_back(std::move(s)); }

  std::vector<SectionSpec>& out_;
  std::size_t index_;
};

// The section `head` (id, pointer, title, help, select) filled from O's describe(), then the
// sections of its nested objects.
template <class O>
std::vector<SectionSpec> collect_sections(SectionSpec head) {
  std::vector<SectionSpec> out{std::move(head)};
  O o{};
  SpecCollector c(out, 0);
  o.describe(c);
  return out;
}

}  // namespace lp
