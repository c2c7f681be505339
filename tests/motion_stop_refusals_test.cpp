// The "Bad input" lists of issues 25 (in_motion) and 26 (the convergence rule, density's sigma),
// through optimize and animate as a user meets them: one line naming the file and the field,
// exit 2, and nothing written, not even the output's folder. Tiny guides and two iterations.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/track/hdf5_read.h"
#include "tests/support/hostile.h"
#include "tests/support/in_motion_run.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

std::vector<double> motion_refusals_doubles(const fs::path& file, const char* name) {
  h5::Handle f = h5::open_reader(file);
  return h5::read_vector<double>(f, name, H5T_NATIVE_DOUBLE);
}

class MotionStopRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    write_image(dir / "guide.png", Image(32, 24, 1, 0.5f));
    const std::string stop = R"({"stop": {"max_iterations": 2, "max_seconds": 0}, "track": {"preview": false}})";
    test::write_text(dir / "c.json", stop);
    ASSERT_EQ(test::run_cli(optimize("c.json")).exit_code, 0);
    fs::remove(dir / "c.json");
  }
  std::string d(const std::string& name) const { return (dir / name).string(); }
  std::vector<std::string> optimize(const std::string& config) const {
    return {"optimize", d(config), "--guide", d("guide.png"), "--quiet", "--force", "-o", d("run/r.h5")};
  }
  std::vector<std::string> animate(const std::string& config) const {
    return {"animate", d("run/r.h5"), d(config),       "--guide", d("guide.png"),  "--frames",
            "2",       "-o",          d("out/frames"), "--video", d("out/v/a.mp4")};
  }
  // Each config refused by `args(c.json)` with `starts` (after "c.json: ") and nothing changed.
  void expect_refused(const std::string& config, const std::string& message,
                      const std::vector<std::string>& args) const {
    test::write_text(dir / "c.json", config);
    const test::Snapshot before = test::snapshot(dir.path());
    test::expect_error(test::run_cli(args), 2, d("c.json") + ": " + message, "");
    EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty()) << config;
  }
  void expect_refused_by_both(const std::string& config, const std::string& message) const {
    expect_refused(config, message, optimize("c.json"));
    expect_refused(config, message, animate("c.json"));
  }
  test::TempDir dir;
};

TEST_F(MotionStopRefusals, InMotionFramesOutsideOneToTheLoop) {
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "frames": 0}})",
                         "/objective/frames = 0: must be an integer in [1, 1024]");
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "frames": -3}})",
                         "/objective/frames = -3: must be an integer in [1, 1024]");
  // animate read the block but not the loop it must fit in, and played a config optimize refuses
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "frames": 20, "loop": 10}})",
                         "/objective/frames = 20: must be at most the loop's 10 frames (/objective/loop)");
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "frames": 151}})",
                         "/objective/frames = 151: must be at most the loop's 150 frames (/objective/loop)");
}

TEST_F(MotionStopRefusals, InMotionBaseThatIsNoObjectiveOfOneFrame) {
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "base": {"type": "nope"}}})",
                         "/objective/base/type = \"nope\": unknown objective (expected one of: mean_abs, density, "
                         "in_motion)");
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "base": "mean_abs"}})",
                         "/objective/base = \"mean_abs\": must be an object");
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "base": {"type": "in_motion"}}})",
                         "/objective/base = {\"type\":\"in_motion\"}: must be an objective of one frame");
  expect_refused_by_both(R"({"objective": {"type": "in_motion", "base": {"type": "density", "sigma": 0}}})",
                         "/objective/base/sigma = 0: must be in [0.25, 64]");
}

TEST_F(MotionStopRefusals, DensitySigmaAtOrBelowZeroOrTooLargeForTheRender) {
  expect_refused_by_both(R"({"objective": {"type": "density", "sigma": 0}})",
                         "/objective/sigma = 0: must be in [0.25, 64]");
  for (const char* sigma : {"-1", "1e-200"})
    expect_refused(R"({"objective": {"type": "density", "sigma": )" + std::string(sigma) + "}}",
                   "/objective/sigma = " + std::string(sigma) + ": must be in [0.25, 64]", optimize("c.json"));
  expect_refused(R"({"objective": {"type": "density", "sigma": 1e9}})", "/objective/sigma = 1000000000",
                 optimize("c.json"));
  // Inside the range, but a radius of 3 sigma wider than this 32x24 render.
  expect_refused_by_both(R"({"objective": {"type": "density", "sigma": 30}})",
                         "/objective/sigma = 30: must be at most 10.666666666666666 for a 32x24 render");
  expect_refused_by_both(
      R"({"objective": {"type": "in_motion", "frames": 2, "loop": 10, "base": {"type": "density", "sigma": 11}}})",
      "/objective/base/sigma = 11: must be at most 10.666666666666666 for a 32x24 render");
}

TEST_F(MotionStopRefusals, ConvergenceWindowAndThresholdOutOfRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"stop": {"converge_window_s": 0}})", "/stop/converge_window_s = 0: must be > 0"},
      {R"({"stop": {"converge_window_s": -2}})", "/stop/converge_window_s = -2: must be > 0"},
      {R"({"stop": {"converge_threshold": 1}})", "/stop/converge_threshold = 1: must be in [0, 1)"},
      {R"({"stop": {"converge_threshold": -0.01}})", "/stop/converge_threshold = -0.01: must be in [0, 1)"},
      {R"({"stop": {"converge_threshold": 1e300}})", "/stop/converge_threshold = 1e+300: must be in [0, 1)"},
  };
  for (const auto& [config, message] : cases) expect_refused(config, message, optimize("c.json"));
  // A flag's value is blamed on the flag, with the field it set.
  test::write_text(dir / "c.json", "{}");
  const test::Snapshot before = test::snapshot(dir.path());
  std::vector<std::string> args = optimize("c.json");
  args.insert(args.end(), {"--set", "stop.converge_threshold=1"});
  test::expect_error(test::run_cli(args), 2, "--set stop.converge_threshold=1: /stop/converge_threshold = 1",
                     "must be in [0, 1)");
  EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
}

// No animation block: in_motion scores the default motion (docs/animation.md says so), and
// animate, given no config, plays the run's recorded one, so the run's z is its frames' mean.
TEST_F(MotionStopRefusals, InMotionWithoutAnAnimationBlockScoresTheDefaultMotion) {
  test::write_text(dir / "m.json", R"({"objective": {"type": "in_motion", "base": {"type": "mean_abs"},
      "frames": 2, "loop": 4}, "stop": {"max_iterations": 2, "max_seconds": 0}, "track": {"preview": false}})");
  const test::CliResult r = test::run_cli(optimize("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::CliResult a = test::run_cli({"animate", d("run/r.h5"), "--frames", "4", "-o", d("m")});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.err, ::testing::Not(::testing::HasSubstr("another motion")));
  const std::vector<double> z = motion_refusals_doubles(dir / "m/animation.h5", "/animation/z_frame");
  ASSERT_EQ(z.size(), 4u);
  EXPECT_EQ(test::in_motion_frames_mean(dir / "run/r.h5", {z[0], z[2]}), test::in_motion_run_final_z(dir / "run/r.h5"));
}

}  // namespace
}  // namespace lp
