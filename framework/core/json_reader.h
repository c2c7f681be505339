#pragma once
// Strict reading of JSON inputs (configs, pattern files, experiment definitions). Every error
// names the file and the JSON pointer of the field: "cfg.json: /strategy/k = 0: must be >= 1".
// Unknown keys are errors too (finish()), so a misspelt option never silently falls back to its
// default. Documents are parsed by framework/core/json_document.h (limits, duplicate keys).
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>

#include "framework/core/json_document.h"

namespace lp {

// Compact text of a JSON value for error messages, at most about 60 characters: only that much
// of the value is ever written out, however large it is.
std::string json_excerpt(const Json& v);

class ObjectReader {
 public:
  // `pointer` is the JSON pointer of `obj` inside its file ("" for the root).
  ObjectReader(const Json& obj, std::string source, std::string pointer);

  bool has(const std::string& key) const;
  const Json* find(const std::string& key);  // marks the key as known; nullptr if absent

  double number(const std::string& key, double fallback);
  double number(const std::string& key);  // required
  long long integer(const std::string& key, long long fallback);
  long long integer(const std::string& key);
  // An integer in [0, 2^64 - 1] (seeds): "must be an integer in [0, 18446744073709551615]".
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string string(const std::string& key);
  ObjectReader object(const std::string& key);  // required object member

  // Marks keys as known without reading them (read elsewhere).
  void allow(std::initializer_list<const char*> keys);
  // Fails on the first key that nothing asked for, listing the known ones.
  void finish() const;

  std::string pointer(const std::string& key) const;
  const std::string& source() const { return source_; }
  const Json& json() const { return obj_; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const Json& obj_;
  std::string source_;
  std::string pointer_;
  std::set<std::string> known_;
};

// "/a/b" + "c" -> "/a/b/c", escaping '~' and '/' as RFC 6901 asks.
std::string pointer_join(const std::string& base, const std::string& key);
std::string pointer_join(const std::string& base, std::size_t index);

// Reads a number at `where`, failing if it is not a finite number.
double read_finite(const Json& v, const std::string& source, const std::string& pointer);

}  // namespace lp
