// The strict JSON reader every config, pattern and experiment file goes through: parse_json_text
// (malformed-JSON messages with line and column), then ObjectReader over every object in the
// document, asking each key for each type (number, integer, boolean, string, object) so every
// type error and message path runs, and finish() for the unknown-key message. JSON pointers with
// '~' and '/' in keys, json_excerpt of every value.
#include "framework/core/json_reader.h"
#include "fuzz/fuzz_common.h"

namespace {

template <class F>
void expect_input_error(F&& f) {
  try {
    f();
  } catch (const lp::InputError&) {
  }
}

void walk(const lp::Json& v, const std::string& pointer, int depth) {
  (void)lp::json_excerpt(v);
  if (depth > 32) return;
  if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && i < 64; ++i) walk(v[i], lp::pointer_join(pointer, i), depth + 1);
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
    walk(it.value(), r.pointer(key), depth + 1);
  }
  lp::ObjectReader r(v, "fuzz.json", pointer);
  r.allow({"a", "b"});
  expect_input_error([&] { r.finish(); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const lp::Json doc = lp::parse_json_text(lp::fuzz::bytes(data, size), "fuzz.json");
    walk(doc, "", 0);
  });
}
