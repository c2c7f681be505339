// in_motion's rest_weight (framework/animate/in_motion_objective.h): z blends the frames' mean with
// the pattern at rest, its changes equal full evaluation bit for bit under both bases, and its
// bad values are refused naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change_run.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<InMotionObjective> resting_in_motion(std::unique_ptr<Objective> base, const Image& guide,
                                                     std::uint64_t seed, int frames, double weight) {
  const AnimationOptions o = test::lively_motion(seed);
  return std::make_unique<InMotionObjective>(std::move(base), guide_groups(guide, o), o, 24,
                                             in_motion_times(frames, 24, InMotionObjective::Sampling::Even, seed),
                                             weight);
}

TEST(InMotionRestWeight, ZIsTheWeightedFramesMeanAndThePatternAtRest) {
  const Image guide = test::random_guide(80, 60, 4);
  const ShapeSet shapes = test::builtin_shapes();
  Pattern p = test::random_pattern(80, 60, 30, 4, 12, 2);
  p.has_ids = true;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = i;
  const auto moving = resting_in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, 3, 5, 0.0);
  const auto resting = resting_in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, 3, 5, 0.25);
  const double still = MeanAbsDifference(guide, shapes).evaluate(p);
  const double frames = moving->evaluate(p);
  EXPECT_NE(frames, still);  // the frames move: the blend is not either term
  EXPECT_EQ(resting->evaluate(p), 0.75 * frames + 0.25 * still);
  EXPECT_EQ(resting->frame_z(p), moving->frame_z(p));  // the frames are the motion's, whatever the weight
}

TEST(InMotionRestWeight, TwoThousandRandomChangesEqualFullEvaluationUnderBothBases) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int changes = 0;
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    const int w = 41 + static_cast<int>(seq % 5) * 11, h = 33 + static_cast<int>(seq % 3) * 13;
    const Image guide = test::random_guide(w, h, seq);
    std::unique_ptr<Objective> base;
    if (seq % 2) base = std::make_unique<MeanAbsDifference>(guide, shapes);
    else base = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    const auto obj = resting_in_motion(std::move(base), guide, seq, 1 + static_cast<int>(seq % 4), 0.1 + 0.02 * seq);
    Stream rng(seq, 2, 0, Purpose::Test);
    test::expect_random_changes_equal_full_evaluation(*obj, w, h, ns, rng, 50, seq);
    if (HasFatalFailure()) return;
    changes += 50;
  }
  EXPECT_EQ(changes, 2000);
}

std::string rest_config(const std::string& weight, const std::string& extra = "") {
  return R"({"guide": ")" + (test::source_dir() / "experiments/assets/strokes.png").string() +
         R"(", "size": [96, 72], "objective": {"type": "in_motion", "frames": 4, "loop": 60, "rest_weight": )" +
         weight + "}" + extra + "}";
}

TEST(InMotionRestWeight, SameSeedSameBitsAtOneTwoAndEightThreads) {
  test::TempDir dir;
  std::string first;
  for (const char* threads : {"1", "2", "8"}) {
    test::write_text(dir / "c.json", rest_config("0.3", R"(, "threads": )" + std::string(threads) +
                                                            R"(, "stop": {"max_iterations": 150})"));
    const auto r =
        test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string(), "--force", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string pattern = test::read_text(dir / "r.pattern.json");
    if (first.empty()) first = pattern;
    EXPECT_EQ(pattern, first) << threads << " threads";
  }
}

TEST(InMotionRestWeight, BadWeightsAreOneLineNamingTheFieldAndWriteNothing) {
  test::TempDir dir;
  for (const char* weight : {"-0.1", "0.96", "1", "\"half\""}) {
    test::write_text(dir / "c.json", rest_config(weight));
    const auto r = test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << weight;
    EXPECT_THAT(r.err, HasSubstr("/objective/rest_weight")) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::count_files(dir.path()), 1) << weight;
  }
}

}  // namespace
}  // namespace lp
