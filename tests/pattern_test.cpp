// The pattern file format: round trip, and one clear error per kind of bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "framework/core/error.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

const char* kGood = R"({"format": "lightplan-pattern", "version": 1, "width": 64, "height": 32,
  "shapes": ["builtin:circle", "leaf.glb"],
  "instances": [{"x": 10.5, "y": 4, "scale": 12, "rotation": [0, 10, 45], "shape": 1, "color": [1, 0.5, 0]},
                {"x": 30, "y": 20, "scale": 3}]})";

TEST(Pattern, LoadsFieldsAndResolvesPathsAgainstTheFile) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kGood);
  const Pattern p = load_pattern(dir / "p.json");
  EXPECT_EQ(p.width, 64);
  EXPECT_EQ(p.height, 32);
  ASSERT_EQ(p.shapes.size(), 2u);
  EXPECT_EQ(p.shapes[0], "builtin:circle");
  EXPECT_EQ(p.shapes[1], (dir.path() / "leaf.glb").lexically_normal().string());
  ASSERT_EQ(p.instances.size(), 2u);
  EXPECT_EQ(p.instances[0].x, 10.5);
  EXPECT_EQ(p.instances[0].rotation[2], 45);
  EXPECT_EQ(p.instances[0].shape, 1);
  EXPECT_EQ(p.instances[0].color[1], 0.5f);
  EXPECT_EQ(p.instances[1].color[0], 1.0f);  // default white
}

TEST(Pattern, RoundTripsExactlyAndRewritesRelativePaths) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  test::write_text(dir / "p.json", kGood);
  Pattern p = load_pattern(dir / "p.json");
  p.instances[0].x = 0.1 + 0.2;  // not representable in short decimal: must survive
  save_pattern(dir / "sub" / "q.json", p);
  const std::string text = test::read_text(dir / "sub" / "q.json");
  EXPECT_THAT(text, HasSubstr("\"../leaf.glb\""));
  const Pattern q = load_pattern(dir / "sub" / "q.json");
  EXPECT_EQ(q.shapes, p.shapes);
  ASSERT_EQ(q.instances.size(), p.instances.size());
  EXPECT_EQ(q.instances[0].x, p.instances[0].x);
  EXPECT_EQ(q.instances[0].scale, p.instances[0].scale);
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expected;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class PatternBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(PatternBadInput, FailsWithOneLineNamingFileAndField) {
  test::TempDir dir;
  test::write_text(dir / "bad.json", GetParam().text);
  try {
    load_pattern(dir / "bad.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("bad.json"));
    EXPECT_THAT(msg, HasSubstr(GetParam().expected));
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

std::string with_instance(const std::string& inst) {
  return R"({"width": 8, "height": 8, "shapes": ["builtin:square"], "instances": [)" + inst + "]}";
}

INSTANTIATE_TEST_SUITE_P(
    All, PatternBadInput,
    ::testing::Values(
        BadCase{"malformed", R"({"width": 8,, })", "malformed JSON at line 1, column"},
        BadCase{"malformed_line", "{\n\"width\": 8,\n  oops}", "line 3"},
        BadCase{"not_object", "[1, 2]", "must be an object"},
        BadCase{"width_type", R"({"width": "8", "height": 8, "shapes": ["builtin:square"], "instances": []})",
                "/width"},
        BadCase{"width_zero", R"({"width": 0, "height": 8, "shapes": ["builtin:square"], "instances": []})",
                "/width = 0"},
        BadCase{"too_big", R"({"width": 100000, "height": 8, "shapes": ["builtin:square"], "instances": []})",
                "/width = 100000"},
        BadCase{"no_shapes", R"({"width": 8, "height": 8, "shapes": [], "instances": []})", "/shapes"},
        BadCase{"bad_builtin", R"({"width": 8, "height": 8, "shapes": ["builtin:hexagon"], "instances": []})",
                "builtin:hexagon"},
        BadCase{"negative_scale", with_instance(R"({"x": 1, "y": 1, "scale": -2})"),
                "/instances/0/scale = -2: must be > 0"},
        BadCase{"far_x", with_instance(R"({"x": 1e300, "y": 1, "scale": 2})"),
                "/instances/0/x = 1e+300: must be within +-1000000 (pixels)"},
        BadCase{"far_y", with_instance(R"({"x": 1, "y": -1000001, "scale": 2})"),
                "/instances/0/y = -1000001: must be within +-1000000"},
        BadCase{"huge_scale", with_instance(R"({"x": 1, "y": 1, "scale": 1e7})"),
                "/instances/0/scale = 10000000.0: must be <= 1000000"},
        BadCase{"nan_scale", with_instance(R"({"x": 1, "y": 1, "scale": NaN})"), "malformed JSON"},
        BadCase{"string_x", with_instance(R"({"x": "1", "y": 1, "scale": 2})"), "/instances/0/x"},
        BadCase{"missing_y", with_instance(R"({"x": 1, "scale": 2})"), "/instances/0/y: required"},
        BadCase{"shape_index", with_instance(R"({"x": 1, "y": 1, "scale": 2, "shape": 3})"), "/instances/0/shape = 3"},
        BadCase{"rotation_len", with_instance(R"({"x": 1, "y": 1, "scale": 2, "rotation": [1, 2]})"),
                "/instances/0/rotation"},
        BadCase{"color_range", with_instance(R"({"x": 1, "y": 1, "scale": 2, "color": [1, 2, 0]})"),
                "/instances/0/color/1 = 2"},
        BadCase{"unknown_key", with_instance(R"({"x": 1, "y": 1, "scale": 2, "sclae": 3})"),
                "/instances/0/sclae: unknown key"},
        BadCase{"version", R"({"version": 9, "width": 8, "height": 8, "shapes": ["builtin:square"], "instances": []})",
                "/version = 9"},
        BadCase{"empty_file", "", "malformed JSON"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Pattern, MissingFileAndDirectoryAreClearErrors) {
  test::TempDir dir;
  EXPECT_THROW(
      {
        try {
          load_pattern(dir / "nope.json");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("nope.json: no such file"));
          throw;
        }
      },
      InputError);
  EXPECT_THROW(load_pattern(dir.path()), InputError);
}

}  // namespace
}  // namespace lp
