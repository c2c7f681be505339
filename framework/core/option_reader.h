#pragma once
// Reads a JSON block into an Options struct through the struct's describe(): every declared key
// is type-checked (ObjectReader's messages), range-checked and stored; absent keys keep the
// struct's value; finish() refuses keys nothing declared. Errors name the file and the JSON
// pointer: "c.json: /strategy/candidates = 0: must be an integer in [1, 4096]".
//
//   struct Options {
//     int candidates = 12;
//     double sigma = 2.0;
//     template <class V> void describe(V& v) {
//       v.integer("candidates", candidates, Range{1, 4096}, "K, candidates per iteration");
//       v.number("sigma", sigma, above(0), "Gaussian sigma", {.unit = "pixels"});
//     }
//   };
//   Options o = read_options<Options>(block, "c.json", "/strategy", {"type"});
#include <concepts>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"

namespace lp {

// Where a custom option's value was found: for its own reading and messages.
struct OptionAt {
  ObjectReader& reader;
  const std::string& key;
  std::string pointer() const { return reader.pointer(key); }
  const std::string& source() const { return reader.source(); }
  [[noreturn]] void fail(const std::string& what) const { reader.fail(key, what); }
};

template <class E>
using Choices = std::initializer_list<std::pair<const char*, E>>;

class OptionReader {
 public:
  OptionReader(const Json& block, std::string source, std::string pointer)
      : r_(block, std::move(source), std::move(pointer)) {}

  template <std::integral T>
  void integer(const std::string& key, T& field, Range range, std::string_view, Details d = {}) {
    if (!r_.find(key)) return;
    if constexpr (std::is_same_v<T, std::uint64_t>) {
      // Seeds: all of [0, 2^64 - 1], past what a long long holds (nlohmann keeps them unsigned).
      const Json& j = *r_.find(key);
      const bool whole = j.is_number_unsigned() || (j.is_number_integer() && j.get<long long>() >= 0);
      if (!whole && !(j.is_number_float() && j.get<double>() >= 0 && j.get<double>() < 9e15 &&
                      j.get<double>() == static_cast<double>(static_cast<std::uint64_t>(j.get<double>()))))
        r_.fail(key, range_refusal(OptionType::Integer, range, d));
      const std::uint64_t v = r_.unsigned_integer(key, 0);
      if (!range.contains(static_cast<double>(v))) r_.fail(key, range_refusal(OptionType::Integer, range, d));
      field = v;
    } else {
      const long long v = r_.integer(key, 0);
      if (!range.contains(static_cast<double>(v)) || !fits<T>(v))
        r_.fail(key, range_refusal(OptionType::Integer, range, d));
      field = static_cast<T>(v);
    }
  }
  template <std::floating_point T>
  void number(const std::string& key, T& field, Range range, std::string_view, Details d = {}) {
    if (!r_.find(key)) return;
    const T v = static_cast<T>(r_.number(key, 0.0));  // checked as stored: a float's range holds for the float
    if (!range.contains(static_cast<double>(v))) r_.fail(key, range_refusal(OptionType::Number, range, d));
    field = v;
  }
  void boolean(const std::string& key, bool& field, std::string_view, Details = {}) { field = r_.boolean(key, field); }
  void string(const std::string& key, std::string& field, std::string_view, Details = {}) {
    field = r_.string(key, field);
  }
  // A string that must be one of `names`; the field holds the name.
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*> names, std::string_view,
              Details d = {}) {
    if (!r_.find(key)) return;
    const std::string v = r_.string(key, "");
    for (const char* n : names)
      if (v == n) return void(field = v);
    r_.fail(key, choice_refusal(v, {names.begin(), names.end()}, d));
  }
  // A string naming one of `choices`; the field holds its value.
  template <class E>
  void choice(const std::string& key, E& field, Choices<E> choices, std::string_view, Details d = {}) {
    if (!r_.find(key)) return;
    const std::string v = r_.string(key, "");
    std::vector<std::string> names;
    for (const auto& [n, e] : choices) {
      if (v == n) return void(field = e);
      names.emplace_back(n);
    }
    r_.fail(key, choice_refusal(v, names, d));
  }
  // An object with options of its own (O::describe), read with the same rules.
  template <class O>
  void object(const std::string& key, O& nested, std::string_view, Details d = {}) {
    const Json* v = r_.find(key);
    if (!v) return;
    if (!d.refusal.empty() && !v->is_object()) r_.fail(key, std::string(d.refusal));
    OptionReader inner(*v, r_.source(), r_.pointer(key));
    nested.describe(inner);
    inner.finish();
  }
  // Anything else: `spec` for the listing, `read(value, at)` when the key is present.
  template <class F>
  void custom(const OptionSpec& spec, F&& read) {
    if (const Json* v = r_.find(spec.key)) read(*v, OptionAt{r_, spec.key});
  }
  // Keys read by another section, picked by `key`'s value (the listing names them).
  void rest(const std::string&, std::initializer_list<std::pair<const char*, const char*>>) { rest_ = true; }

  bool has(const std::string& key) const { return r_.has(key); }
  void allow(std::initializer_list<const char*> keys) { r_.allow(keys); }
  // Refuses the first undeclared key, unless rest() handed the others to another reader.
  void finish() const {
    if (!rest_) r_.finish();
  }
  ObjectReader& reader() { return r_; }

 private:
  template <class T>
  static bool fits(long long v) {
    if constexpr (std::is_same_v<T, std::uint64_t>) return v >= 0;
    else
      return v >= static_cast<long long>(std::numeric_limits<T>::min()) &&
             v <= static_cast<long long>(std::numeric_limits<T>::max());
  }

  ObjectReader r_;
  bool rest_ = false;
};

// A default-constructed O with `block` read into it; `allowed` keys pass unread ("type").
template <class O>
O read_options(const Json& block, const std::string& source, const std::string& pointer,
               std::initializer_list<const char*> allowed = {}) {
  O o;
  OptionReader r(block, source, pointer);
  r.allow(allowed);
  o.describe(r);
  r.finish();
  return o;
}

}  // namespace lp
