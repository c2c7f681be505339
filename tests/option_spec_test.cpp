// The option machinery (framework/core/option_*.h): one describe() read by OptionReader and
// listed by SpecCollector, on a made-up Options struct holding every kind of option.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"

namespace lp {
namespace {

enum class Mode { Fast, Slow };

struct Inner {
  double rate = 0.5;
  std::int64_t length = 100;
  template <class V>
  void describe(V& v) {
    v.number("rate", rate, open_range(0, 1), "a rate");
    v.integer("length", length, at_least(1), "a length", {.says_integer = false});
  }
};

struct Sample {
  int count = 12;
  double sigma = 2.0;
  float opacity = 1.0f;
  double t0 = 0.0;  // 0: estimated
  std::uint64_t seed = 1;
  bool flag = true;
  std::string name = "frame";
  std::string format = "png";
  Mode mode = Mode::Fast;
  std::array<double, 3> triple{6, 6, 8};
  Inner inner;

  template <class V>
  void describe(V& v) {
    v.integer("count", count, Range{1, 4096}, "K, candidates per iteration");
    v.number("sigma", sigma, at_least(0), "Gaussian sigma", {.unit = "pixels", .note = "0: none"});
    v.number("opacity", opacity, open_closed(0, 1), "opacity");
    v.number("t0", t0, above(0), "starting temperature",
             {.note = "leave it out to estimate it", .absent = "estimated"});
    v.integer("seed", seed, at_least(0), "seed");
    v.boolean("flag", flag, "a flag");
    v.string("name", name, "a name");
    v.choice("format", format, {"png", "exr"}, "file format");
    v.choice("mode", mode, {{"fast", Mode::Fast}, {"slow", Mode::Slow}}, "speed",
             {.refusal = "'{}': expected fast or slow"});
    v.custom({.key = "triple", .type = OptionType::Array, .default_value = Json(triple), .help = "x, y, z"},
             [&](const Json& value, const OptionAt& at) {
               if (!value.is_array() || value.size() != 3) at.fail("must be [x, y, z]");
               for (int k = 0; k < 3; ++k)
                 triple[k] = read_finite(value[k], at.source(), pointer_join(at.pointer(), k));
             });
    v.object("inner", inner, "nested options");
  }
};

std::string refusal(const std::string& json) {
  try {
    read_options<Sample>(Json::parse(json), "c.json", "/block", {"type"});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionReader, AbsentKeysKeepTheDefaultsAndGivenOnesAreStored) {
  const Sample d = read_options<Sample>(Json::object(), "c.json", "/block");
  EXPECT_EQ(d.count, 12);
  EXPECT_EQ(d.t0, 0.0);
  EXPECT_EQ(d.mode, Mode::Fast);
  EXPECT_EQ(d.inner.length, 100);
  const Sample s = read_options<Sample>(
      Json::parse(R"({"type": "x", "count": 7, "sigma": 0, "opacity": 0.25, "t0": 0.5, "seed": 9, "flag": false,
                      "name": "n", "format": "exr", "mode": "slow", "triple": [1, 2, 3], "inner": {"rate": 0.1, "length": 5.0}})"),
      "c.json", "/block", {"type"});
  EXPECT_EQ(s.count, 7);
  EXPECT_EQ(s.sigma, 0.0);
  EXPECT_EQ(s.opacity, 0.25f);
  EXPECT_EQ(s.t0, 0.5);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_FALSE(s.flag);
  EXPECT_EQ(s.name, "n");
  EXPECT_EQ(s.format, "exr");
  EXPECT_EQ(s.mode, Mode::Slow);
  EXPECT_EQ(s.triple, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(s.inner.rate, 0.1);
  EXPECT_EQ(s.inner.length, 5);
}

TEST(OptionReader, EveryRefusalNamesTheFileThePointerAndTheRule) {
  EXPECT_EQ(refusal(R"({"count": 0})"), "c.json: /block/count = 0: must be an integer in [1, 4096]");
  EXPECT_EQ(refusal(R"({"count": 5000})"), "c.json: /block/count = 5000: must be an integer in [1, 4096]");
  EXPECT_EQ(refusal(R"({"count": 1.5})"), "c.json: /block/count = 1.5: must be an integer, not a number");
  EXPECT_EQ(refusal(R"({"count": 3e10})"), "c.json: /block/count = 30000000000.0: must be an integer in [1, 4096]");
  EXPECT_EQ(refusal(R"({"sigma": -1})"), "c.json: /block/sigma = -1: must be >= 0 (0: none)");
  EXPECT_EQ(refusal(R"({"sigma": "a"})"), "c.json: /block/sigma = \"a\": must be a number, not a string");
  EXPECT_EQ(refusal(R"({"opacity": 0})"), "c.json: /block/opacity = 0: must be in (0, 1]");
  EXPECT_EQ(refusal(R"({"opacity": 1.5})"), "c.json: /block/opacity = 1.5: must be in (0, 1]");
  EXPECT_EQ(refusal(R"({"t0": 0})"), "c.json: /block/t0 = 0: must be > 0 (leave it out to estimate it)");
  EXPECT_EQ(refusal(R"({"seed": -1})"), "c.json: /block/seed = -1: must be an integer >= 0");
  EXPECT_EQ(refusal(R"({"flag": 1})"), "c.json: /block/flag = 1: must be true or false, not a number");
  EXPECT_EQ(refusal(R"({"name": 1})"), "c.json: /block/name = 1: must be a string, not a number");
  EXPECT_EQ(refusal(R"({"format": "gif"})"), "c.json: /block/format = \"gif\": must be \"png\" or \"exr\"");
  EXPECT_EQ(refusal(R"({"mode": "medium"})"), "c.json: /block/mode = \"medium\": 'medium': expected fast or slow");
  EXPECT_EQ(refusal(R"({"triple": 3})"), "c.json: /block/triple = 3: must be [x, y, z]");
  EXPECT_EQ(refusal(R"({"triple": [1, "b", 3]})"), "c.json: /block/triple/1 = \"b\": must be a number, not a string");
  EXPECT_EQ(refusal(R"({"inner": 3})"), "c.json: /block/inner = 3: must be an object, not a number");
  EXPECT_EQ(refusal(R"({"inner": {"rate": 1}})"), "c.json: /block/inner/rate = 1: must be in (0, 1)");
  EXPECT_EQ(refusal(R"({"inner": {"length": 0}})"), "c.json: /block/inner/length = 0: must be >= 1");
  EXPECT_EQ(refusal(R"({"inner": {"lenght": 3}})"),
            "c.json: /block/inner/lenght: unknown key (expected one of: length, rate)");
  EXPECT_EQ(
      refusal(R"({"cuont": 3})"),
      "c.json: /block/cuont: unknown key (expected one of: count, flag, format, inner, mode, name, opacity, seed, "
      "sigma, t0, triple, type)");
  EXPECT_EQ(refusal("[]"), "c.json: /block = []: must be an object, not an array");
}

TEST(OptionReader, AFloatFieldIsCheckedAsStored) {
  // 1 + 1e-9 is above 1 as a double but rounds to 1.0f, the value the field keeps.
  EXPECT_EQ(read_options<Sample>(Json::parse(R"({"opacity": 1.000000001})"), "c", "").opacity, 1.0f);
}

TEST(SpecCollector, ListsEveryOptionWithTheDefaultsOfADefaultStruct) {
  const auto sections = collect_sections<Sample>({.id = "sample", .pointer = "/block", .title = "Sample", .help = "h"});
  ASSERT_EQ(sections.size(), 2u);
  const SectionSpec& s = sections[0];
  EXPECT_EQ(s.id, "sample");
  ASSERT_EQ(s.options.size(), 11u);
  EXPECT_EQ(s.options[0].key, "count");
  EXPECT_EQ(s.options[0].type, OptionType::Integer);
  EXPECT_EQ(s.options[0].default_value, Json(12));
  EXPECT_EQ(s.options[0].range.min, 1);
  EXPECT_EQ(s.options[0].range.max, 4096);
  EXPECT_EQ(s.options[0].help, "K, candidates per iteration");
  EXPECT_EQ(s.options[1].unit, "pixels");
  EXPECT_EQ(s.options[1].note, "0: none");
  EXPECT_TRUE(s.options[3].default_value.is_null());  // t0: absent means estimated
  EXPECT_EQ(s.options[3].absent, "estimated");
  EXPECT_EQ(s.options[8].choices, (std::vector<std::string>{"fast", "slow"}));
  EXPECT_EQ(s.options[8].default_value, Json("fast"));
  EXPECT_EQ(s.options[9].default_value, Json::parse("[6.0, 6.0, 8.0]"));
  EXPECT_EQ(s.options[10].type, OptionType::Object);
  EXPECT_EQ(s.options[10].section, "sample/inner");
  EXPECT_EQ(s.options[10].default_value, Json::parse(R"({"rate": 0.5, "length": 100})"));
  EXPECT_EQ(sections[1].id, "sample/inner");
  EXPECT_EQ(sections[1].pointer, "/block/inner");
  EXPECT_EQ(sections[1].options.size(), 2u);
}

TEST(SpecCollector, DefaultsReadBackAreAcceptedAndUnchanged) {
  const auto sections = collect_sections<Sample>({.id = "sample", .pointer = "/block"});
  Json block = Json::object();
  for (const OptionSpec& o : sections[0].options)
    if (!o.default_value.is_null()) block[o.key] = o.default_value;
  const Sample s = read_options<Sample>(block, "c", "/block");
  EXPECT_EQ(s.count, 12);
  EXPECT_EQ(s.t0, 0.0);
  EXPECT_EQ(s.triple, (std::array<double, 3>{6, 6, 8}));
  EXPECT_EQ(s.inner.length, 100);
}

TEST(OptionsJson, HasTheDocumentedShape) {
  const Json j =
      sections_json(collect_sections<Sample>({.id = "sample", .pointer = "/block", .title = "T", .help = "H"}));
  EXPECT_EQ(j["version"], 1);
  ASSERT_EQ(j["sections"].size(), 2u);
  const Json& s = j["sections"][0];
  EXPECT_EQ(s["id"], "sample");
  EXPECT_EQ(s["pointer"], "/block");
  const Json& count = s["options"][0];
  EXPECT_EQ(count, Json::parse(R"({"key": "count", "type": "integer", "default": 12, "min": 1, "max": 4096,
      "min_exclusive": false, "max_exclusive": false, "choices": [], "unit": "", "note": "", "help": "K, candidates per iteration",
      "absent": "", "section": "", "shorthand": ""})"));
  const Json& opacity = s["options"][2];
  EXPECT_EQ(opacity["min"], 0.0);
  EXPECT_TRUE(opacity["min_exclusive"].get<bool>());
  EXPECT_FALSE(opacity["max_exclusive"].get<bool>());
  EXPECT_TRUE(s["options"][1]["max"].is_null());  // sigma: no upper bound
  EXPECT_EQ(Json::parse(j.dump()), j);
}

TEST(RangeText, ReadsAsTheRefusalsDo) {
  EXPECT_EQ(range_text(Range{1, 4096}, true), "[1, 4096]");
  EXPECT_EQ(range_text(closed_open(0, 90), false), "[0, 90)");
  EXPECT_EQ(range_text(open_closed(0, 1), false), "(0, 1]");
  EXPECT_EQ(range_text(above(0), false), "> 0");
  EXPECT_EQ(range_text(at_least(0.5), false), ">= 0.5");
  EXPECT_EQ(range_text(any_value(), false), "");
  EXPECT_EQ(range_refusal(OptionType::Integer, at_least(0), {.note = "0: never"}),
            "must be an integer >= 0 (0: never)");
  EXPECT_EQ(range_refusal(OptionType::Integer, Range{1, 64}, {.says_integer = false}), "must be in [1, 64]");
  EXPECT_EQ(range_refusal(OptionType::Number, Range{0, 1000}, {.refusal = "must be > 0 and <= 1000"}),
            "must be > 0 and <= 1000");
}

}  // namespace
}  // namespace lp
