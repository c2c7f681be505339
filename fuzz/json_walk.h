// The walk of fuzz/json_fuzzer.cpp, shared with tests/fuzz_regressions_test.cpp so a json
// finding replays through exactly the readers that found it: ObjectReader over every object,
// asking each key for each type, finish() for the unknown-key message, json_excerpt of every value.
#pragma once

#include <string>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"

namespace lp::fuzz {

namespace json_walk_detail {

template <class F>
inline void expect_input_error(F&& f) {
  try {
    f();
  } catch (const lp::InputError&) {
  }
}

}  // namespace json_walk_detail

// Every reader and message path over `v` and its children (depth and breadth capped).
inline void walk_json(const lp::Json& v, const std::string& pointer = "", int depth = 0) {
  using json_walk_detail::expect_input_error;
  (void)lp::json_excerpt(v);
  if (depth > 32) return;
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && i < 64; ++i) walk_json(v[i], lp::pointer_join(pointer, i), depth + 1);
    return;
  }
  if (!v.is_object()) {
    expect_input_error([&] { (void)lp::read_finite(v, "fuzz.json", pointer); });
    expect_input_error([&] { lp::ObjectReader(v, "fuzz.json", pointer); });
    return;
  }
  std::size_t n = 0;
  for (auto it = v.begin(); it != v.end() && n < 64; ++it, ++n) {
    const std::string& key = it.key();
    lp::ObjectReader r(v, "fuzz.json", pointer);
    expect_input_error([&] { (void)r.number(key); });
    expect_input_error([&] { (void)r.number(key, 0.5); });
    expect_input_error([&] { (void)r.integer(key); });
    expect_input_error([&] { (void)r.boolean(key, false); });
    expect_input_error([&] { (void)r.string(key); });
    expect_input_error([&] { (void)r.object(key); });
    expect_input_error([&] { r.fail(key, "fuzz"); });
    walk_json(it.value(), r.pointer(key), depth + 1);
  }
  lp::ObjectReader r(v, "fuzz.json", pointer);
  r.allow({"a", "b"});
  expect_input_error([&] { r.finish(); });
}

}  // namespace lp::fuzz
