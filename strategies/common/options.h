#pragma once
// Helpers for the rules between a strategy's options (validate()): failures as
// "<source>: <pointer>/<key> = <value>: <what>". Single options are declared, read and checked by
// each Options struct's describe() (framework/core/option_reader.h).
#include <string>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"

namespace lp {

[[noreturn]] inline void fail_option(const std::string& source, const std::string& pointer, const char* key,
                                     double value, const std::string& what) {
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
