// The strict JSON reader every config, pattern and experiment file goes through: parse_json_text
// (malformed-JSON messages with line and column), then ObjectReader over every object in the
// document, asking each key for each type (number, integer, boolean, string, object) so every
// type error and message path runs, and finish() for the unknown-key message. JSON pointers with
// '~' and '/' in keys, json_excerpt of every value.
#include "framework/core/json_reader.h"
#include "fuzz/fuzz_common.h"
#include "fuzz/json_walk.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const lp::Json doc = lp::parse_json_text(lp::fuzz::bytes(data, size), "fuzz.json");
    lp::fuzz::walk_json(doc);
  });
}
