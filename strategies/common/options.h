#pragma once
// Reading and checking strategy options the same way in every strategy: integers within a range,
// and validation failures as "<source>: <pointer>/<key> = <value>: <what>".
#include <string>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"

namespace lp {

inline int read_int_in(ObjectReader& r, const char* key, int fallback, long long lo, long long hi) {
  const long long v = r.integer(key, fallback);
  if (v < lo || v > hi) r.fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

[[noreturn]] inline void fail_option(const std::string& source, const std::string& pointer, const char* key, double value,
                                     const std::string& what) {
  fail_input(source, pointer_join(pointer, key) + " = " + quote_number(value) + ": " + what);
}

// A copy of `block` without `keys`, for handing the rest to another Options::from_json.
inline Json without_keys(const Json& block, std::initializer_list<const char*> keys) {
  Json rest = block;
  if (rest.is_object())
    for (const char* k : keys) rest.erase(k);
  return rest;
}

}  // namespace lp
