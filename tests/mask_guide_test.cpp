// frames.mask draws black shapes on white, so the shapes are the shadows and must go where the
// guide (the light plan) is dark: with a mask the guide's invert defaults to true, and an
// explicit "invert": false beside a mask is refused (issue 16, item 8).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/optimize/config.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

RunConfig read(const char* text) { return read_run_config(Json::parse(text), "c.json", "/tmp"); }

TEST(MaskGuide, InvertFollowsTheMaskUnlessSaid) {
  EXPECT_TRUE(read(R"({"guide": "plan.png", "frames": {"mask": true}})").guide.invert);
  EXPECT_TRUE(read(R"({"guide": {"path": "plan.png"}, "frames": {"mask": true}})").guide.invert);
  EXPECT_TRUE(read(R"({"guide": {"path": "plan.png", "invert": true}, "frames": {"mask": true}})").guide.invert);
  EXPECT_FALSE(read(R"({"guide": "plan.png"})").guide.invert);
  EXPECT_FALSE(read(R"({"guide": "plan.png", "frames": {"mask": false}})").guide.invert);
  EXPECT_TRUE(read(R"({"guide": {"path": "plan.png", "invert": true}})").guide.invert);
  const std::string msg = test::message_of<InputError>(
      [] { read(R"({"guide": {"path": "plan.png", "invert": false}, "frames": {"mask": true}})"); });
  EXPECT_THAT(msg, HasSubstr("c.json: /guide/invert = false: contradicts /frames/mask = true"));
}

TEST(MaskGuide, OptimizeRefusesTheContradictionBeforeWriting) {
  test::TempDir dir;
  std::string pgm = "P5 16 16 255\n";
  pgm.append(256, '\xff');  // not "literal" + std::string(...): GCC 12's -Warray-bounds false positive
  test::write_text(dir / "g.pgm", pgm);
  test::write_text(dir / "c.json", R"({"guide": {"path": "g.pgm", "invert": false}, "frames": {"mask": true},
                                      "stop": {"max_iterations": 1}})");
  const auto r = test::run_cli({"optimize", (dir / "c.json").string(), "--quiet", "-o", (dir / "run.h5").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/guide/invert = false: contradicts /frames/mask = true"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "run.h5"));
}

}  // namespace
}  // namespace lp
