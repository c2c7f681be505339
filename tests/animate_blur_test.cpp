// `lightplan animate` with a "blur" block: soft shadows on every written frame, masks as black
// shapes on white, and bad blur input refused before anything is written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "framework/image/guide.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// One big square in the middle of a 64x48 frame: its edges are where blur must show.
Pattern square_pattern() {
  Pattern p;
  p.width = 64;
  p.height = 48;
  p.shapes = {"builtin:square"};
  Instance a;
  a.x = 32;
  a.y = 24;
  a.scale = 16;
  a.shape = 0;
  p.instances.push_back(a);
  return p;
}

class AnimBlur : public ::testing::Test {
 protected:
  void SetUp() override { save_pattern(dir / "p.json", square_pattern()); }
  fs::path config(const std::string& extra) {
    const fs::path p = dir / "c.json";
    // The first frame is the pattern as placed (motion starts at rest), so its edges are known.
    test::write_text(p, R"({"seed": 3, "frames": {"mask": true})" + extra + "}");
    return p;
  }
  test::CliResult animate(const fs::path& c) {
    return test::run_cli(
        {"animate", (dir / "p.json").string(), c.string(), "--frames", "2", "-o", (dir / "out").string()});
  }
  Image frame() { return load_guide_native(dir / "out" / "frame.0001.png"); }
  void expect_bad(const test::CliResult& r, const std::string& what) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
    EXPECT_THAT(r.err, HasSubstr(what));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << "something was written";
  }
  // Pixels strictly between black and white.
  static int intermediate(const Image& f) {
    int n = 0;
    for (float v : f.data) n += v > 0.02f && v < 0.98f;
    return n;
  }
  test::TempDir dir;
};

TEST_F(AnimBlur, MaskIsBlackShapesOnWhite) {
  const auto r = animate(config(""));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image f = frame();
  EXPECT_LT(f.at(32, 24), 0.02f);  // inside the square: shadow
  EXPECT_GT(f.at(2, 2), 0.98f);    // far outside: light
  EXPECT_GT(f.at(61, 45), 0.98f);
}

TEST_F(AnimBlur, BlurSoftensTheEdges) {
  ASSERT_EQ(animate(config("")).exit_code, 0);
  const Image sharp = frame();
  fs::remove_all(dir / "out");
  const auto r = animate(config(R"(, "blur": {"distance_px": 400, "theta_deg": 0.5})"));  // radius ~3.5 px
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image soft = frame();
  ASSERT_EQ(soft.width, 64);
  // Only antialiased edge pixels are grey when sharp; blurred, a band several pixels wide is.
  EXPECT_GT(intermediate(soft), 3 * intermediate(sharp) + 40) << intermediate(sharp);
  // Still a soft light mask: dark in the middle, light far away.
  EXPECT_LT(soft.at(32, 24), 0.02f);
  EXPECT_GT(soft.at(2, 2), 0.98f);
  // Deterministic.
  fs::remove_all(dir / "out");
  ASSERT_EQ(animate(config(R"(, "blur": {"distance_px": 400, "theta_deg": 0.5})")).exit_code, 0);
  EXPECT_EQ(frame().data, soft.data);
}

TEST_F(AnimBlur, BadBlurInputNamesTheFieldAndWritesNothing) {
  expect_bad(animate(config(R"(, "blur": {"distance_px": 0})")), "/blur/distance_px");
  expect_bad(animate(config(R"(, "blur": {"distance_px": -5})")), "/blur/distance_px");
  expect_bad(animate(config(R"(, "blur": {"filter_image": "missing.png"})")), "missing.png");
  std::string pgm = "P5 100 100 255\n" + std::string(100 * 100, static_cast<char>(200));
  test::write_text(dir / "big.pgm", pgm);
  expect_bad(animate(config(R"(, "blur": {"filter_image": "big.pgm"})")), "big.pgm");
}

}  // namespace
}  // namespace lp
