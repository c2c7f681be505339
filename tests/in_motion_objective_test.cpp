// The objective of the pattern in motion (framework/animate/in_motion_objective.h): incremental
// scoring equals full evaluation, animate plays the frames it scores, the same bits at any thread
// count, and its bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "framework/animate/animator.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/animate/motion.h"
#include "framework/core/error.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/track/hdf5_read.h"
#include "tests/support/in_motion_run.h"
#include "tests/support/incremental_program.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::unique_ptr<InMotionObjective> in_motion(std::unique_ptr<Objective> base, const Image& guide,
                                             const AnimationOptions& o, long long loop, int frames,
                                             InMotionObjective::Sampling sampling) {
  return std::make_unique<InMotionObjective>(std::move(base), guide_groups(guide, o), o, loop,
                                             in_motion_times(frames, loop, sampling, o.seed));
}

Pattern with_ids(Pattern p) {
  p.has_ids = true;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = 3 * i + 1;
  return p;
}

TEST(InMotion, TenThousandRandomChangesEqualFullEvaluationUnderBothBases) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int changes = 0;
  for (std::uint64_t seq = 0; seq < 200; ++seq) {
    const int w = 41 + static_cast<int>(seq % 5) * 11, h = 33 + static_cast<int>(seq % 3) * 13;
    const Image guide = test::random_guide(w, h, seq);
    std::unique_ptr<Objective> base;
    if (seq % 2) base = std::make_unique<MeanAbsDifference>(guide, shapes);
    else base = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    const auto obj = in_motion(std::move(base), guide, test::lively_motion(seq), 24, 1 + static_cast<int>(seq % 4),
                               seq % 3 ? InMotionObjective::Sampling::Even : InMotionObjective::Sampling::Stratified);
    Stream rng(seq, 1, 0, Purpose::Test);
    Pattern ref = test::random_pattern_with_ids(rng, w, h, ns);
    const auto scratch = obj->make_scratch();
    auto state = obj->make_reference(ref, *scratch);
    ASSERT_EQ(state->z, obj->evaluate(ref, *scratch));
    for (int step = 0; step < 50; ++step, ++changes) {
      const ChangeSet c = test::random_change(rng, ref, ns);
      Pattern changed;
      apply_change(ref, c, changed);
      const double full = obj->evaluate(changed, *scratch);
      ASSERT_EQ(obj->evaluate_change(*state, ref, c, *scratch), full) << "sequence " << seq << " step " << step;
      if (rng.uniform() < 0.6) {
        obj->apply_change(*state, ref, c, *scratch);
        ref = changed;
        ASSERT_EQ(state->z, full) << "sequence " << seq << " step " << step;
      }
    }
    EXPECT_EQ(obj->make_reference(ref, *scratch)->z, state->z);
  }
  EXPECT_EQ(changes, 10000);
}

TEST(InMotion, ItIsTheMeanOfItsFramesAndTheFramesMove) {
  const Image guide = test::random_guide(80, 60, 4);
  const ShapeSet shapes = test::builtin_shapes();
  const Pattern p = with_ids(test::random_pattern(80, 60, 30, 4, 12, 2));
  const auto obj = in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, test::lively_motion(3), 30, 5,
                             InMotionObjective::Sampling::Even);
  EXPECT_EQ(obj->times(), (std::vector<long long>{0, 6, 12, 18, 24}));
  const std::vector<double> z = obj->frame_z(p);
  // The frames' integer sums (z x divisor, exact at this size) added and divided once.
  std::int64_t sum = 0;
  for (double v : z) sum += std::llround(v * obj->base().z_divisor());
  EXPECT_EQ(obj->evaluate(p), static_cast<double>(sum) / (5 * obj->base().z_divisor()));
  EXPECT_NE(z[0], z[2]);  // the frames differ: the motion is not the still
  EXPECT_EQ(obj->lower_bound(), MeanAbsDifference(guide, shapes).lower_bound());  // every frame is a binary render
}

TEST(InMotion, AnimatePlaysTheFramesItScoresBitForBit) {
  const Image guide = test::random_guide(96, 72, 8);
  const ShapeSet shapes = test::builtin_shapes();
  const AnimationOptions o = test::lively_motion(5);
  Pattern p = with_ids(test::random_pattern(96, 72, 40, 4, 14, 6));
  p.groups = guide_groups(guide, o);  // as optimize stores them
  MeanAbsDifference frame_objective(guide, shapes);
  const auto obj = in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, o, 40, 6,
                             InMotionObjective::Sampling::Stratified);
  // The poses Motion plays at the sampled times are the objective's.
  Motion m(p, o, 40);
  Pattern played, scored;
  std::size_t k = 0;
  for (long long t = 0; t < 40; ++t) {
    m.next(played);
    if (k < obj->times().size() && obj->times()[k] == t) {
      obj->pose(p, k++, scored);
      ASSERT_EQ(played.instances, scored.instances) << "frame " << t;
    }
  }
  ASSERT_EQ(k, obj->times().size());
  // And animate's per-frame z at those times is the objective's.
  AnimationJob job;
  job.layers.emplace_back(&p, &shapes, o, FrameStyle{}, &frame_objective);
  job.frames = 40;
  job.loop = true;
  const AnimationResult r = run_animation(job);
  const std::vector<double> z = obj->frame_z(p);
  for (std::size_t j = 0; j < z.size(); ++j)
    EXPECT_EQ(r.z[static_cast<std::size_t>(obj->times()[j])], z[j]) << "sample " << j;
}

TEST(InMotion, TheDifferentialFuzzProgramFindsNothingInItsInMotionInputs) {
  // fuzz/incremental_fuzzer.cpp's program, its in_motion bit set (byte 2, bit 6), with and
  // without instance ids (byte 3, bit 5).
  Stream rng(77, 0, 0, Purpose::Test);
  for (int k = 0; k < 400; ++k) {
    std::vector<std::uint8_t> bytes(64 + rng.below(400));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng.below(256));
    bytes[2] |= 0x40;
    ASSERT_EQ(test::run_incremental_program(bytes.data(), bytes.size()), "") << "input " << k;
  }
}

TEST(InMotion, APatternWithoutIdsScoresEachChangeWhole) {
  // Keyed by index (a removal moves every later instance), a change is scored by evaluating the
  // changed pattern, and its footprint is the whole frame.
  const ShapeSet shapes = test::builtin_shapes();
  const Image guide = test::random_guide(60, 48, 3);
  const AnimationOptions motion = test::lively_motion(3);
  const InMotionObjective obj(std::make_unique<MeanAbsDifference>(guide, shapes), guide_groups(guide, motion), motion,
                              24, in_motion_times(3, 24, InMotionObjective::Sampling::Even, motion.seed));
  Stream rng(9, 2, 0, Purpose::Test);
  Pattern ref;
  ref.width = 60;
  ref.height = 48;
  for (int i = 0; i < 8; ++i) ref.instances.push_back(test::random_instance(rng, 60, 48, 3));
  const auto scratch = obj.make_scratch();
  const auto state = obj.make_reference(ref, *scratch);
  for (int c = 0; c < 12; ++c) {
    const ChangeSet change = test::random_change(rng, ref, 3);
    Footprint f;
    const double z = obj.evaluate_change(*state, ref, change, *scratch, &f);
    Pattern changed;
    apply_change(ref, change, changed);
    EXPECT_EQ(z, obj.evaluate(changed, *scratch)) << c;
    EXPECT_EQ(f.x1, 60);
    EXPECT_EQ(f.y1, 48);
  }
}

// A config of the moving pattern for the CLI tests.
std::string config(const std::string& objective, const std::string& extra = "") {
  return R"({"guide": ")" + (test::source_dir() / "experiments/assets/strokes.png").string() +
         R"(", "size": [96, 72], "objective": )" + objective + extra + "}";
}

TEST(InMotionCli, SameSeedSameBitsAtOneTwoAndEightThreads) {
  test::TempDir dir;
  std::string first;
  for (const char* threads : {"1", "2", "8"}) {
    test::write_text(dir / "c.json",
                     config(R"({"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 4, "loop": 60})",
                            R"(, "threads": )" + std::string(threads) + R"(, "stop": {"max_iterations": 150})"));
    const auto r =
        test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string(), "--force", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string pattern = test::read_text(dir / "r.pattern.json");
    if (first.empty()) first = pattern;
    EXPECT_EQ(pattern, first) << threads << " threads";
  }
}

TEST(InMotionCli, BadValuesAreOneLineNamingTheFieldAndWriteNothing) {
  test::TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {config(R"({"type": "in_motion", "frames": 0})"), "/objective/frames"},
      {config(R"({"type": "in_motion", "frames": 200, "loop": 150})"),
       "/objective/frames = 200: must be at most the loop's 150"},
      {config(R"({"type": "in_motion", "loop": 0})"), "/objective/loop"},
      {config(R"({"type": "in_motion", "base": {"type": "nope"}})"), "/objective/base/type"},
      {config(R"({"type": "in_motion", "base": {"type": "in_motion"}})"), "/objective/base"},
      {config(R"({"type": "in_motion", "sampling": "some"})"), "/objective/sampling"},
      {config(R"({"type": "in_motion"})", R"(, "animation": {"loop": false})"), "/animation/loop = false"},
  };
  for (const auto& [text, field] : cases) {
    test::write_text(dir / "c.json", text);
    const auto r = test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_THAT(r.err, HasSubstr(field)) << text;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::count_files(dir.path()), 1) << text;  // the config alone
  }
  // T states that do not fit the memory budget are refused before any is made.
  test::write_text(dir / "c.json", config(R"({"type": "in_motion", "frames": 1024, "loop": 2000})")
                                       .replace(config("").find("[96, 72]"), 8, "[4096, 3072]"));
  const auto r = test::run_cli_env({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string()},
                                   {"LIGHTPLAN_MEMORY_BUDGET=2G"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/objective/frames = 1024: 1024 frames' states"));
  EXPECT_EQ(test::count_files(dir.path()), 1);
}

std::vector<double> read_doubles(const std::filesystem::path& file, const char* name) {
  h5::Handle f = h5::open_reader(file);
  return h5::read_vector<double>(f, name, H5T_NATIVE_DOUBLE);
}

TEST(InMotionCli, AnimateOfTheRunPlaysTheMotionItWasOptimizedIn) {
  // A motion of the config's own (seed, magnitudes): animate, given no config, takes it from the
  // run, so its frames at the sampled times average to the run's final z exactly.
  test::TempDir dir;
  test::write_text(
      dir / "c.json",
      config(R"({"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 3, "loop": 30})",
             R"(, "seed": 4, "animation": {"seed": 9, "group": {"major": 6}}, "stop": {"max_iterations": 200})"));
  ASSERT_EQ(test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string(), "--quiet"}).exit_code,
            0);
  const auto a = test::run_cli({"animate", (dir / "r.h5").string(), "--frames", "30", "-o", (dir / "a").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.err, Not(HasSubstr("another motion")));
  const std::vector<double> z = read_doubles(dir / "a/animation.h5", "/animation/z_frame");
  ASSERT_EQ(z.size(), 30u);
  EXPECT_EQ(test::in_motion_frames_mean(dir / "r.h5", {z[0], z[10], z[20]}), test::in_motion_run_final_z(dir / "r.h5"));
  // Another loop length is another motion: said, not refused.
  const auto b = test::run_cli({"animate", (dir / "r.h5").string(), "--frames", "31", "-o", (dir / "b").string()});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(
      b.err,
      HasSubstr("optimized in motion over a loop of 30 frames (/objective/loop); --frames 31 plays another motion"));
  // A config of another motion (another seed; another magnitude) plays frames the optimizer never
  // scored: said, not refused. The run's own config plays the same motion, silently. (Animating a
  // seed-2 demo run with experiments/demo.json, seed 1, played 0.94 x the still pattern's mean
  // frame instead of the 0.66 x it was optimized to.)
  const auto played = [&](const std::string& name, const std::string& json) {
    test::write_text(dir / (name + ".json"), json);
    return test::run_cli({"animate", (dir / "r.h5").string(), (dir / (name + ".json")).string(), "--frames", "30", "-o",
                          (dir / name).string()});
  };
  for (const auto& [name, json] :
       {std::pair<std::string, std::string>{"seed", R"({"seed": 4, "animation": {"seed": 8, "group": {"major": 6}}})"},
        {"major", R"({"seed": 4, "animation": {"seed": 9, "group": {"major": 5}}})"},
        {"none", R"({"seed": 9})"}}) {
    const auto c = played(name, json);
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_THAT(c.err, HasSubstr(": optimized in motion, and " + (dir / (name + ".json")).string() +
                                 " gives another motion (its \"animation\" and \"seed\")"))
        << name;
  }
  const auto same = played("same", R"({"seed": 4, "animation": {"seed": 9, "group": {"major": 6}}})");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_THAT(same.err, Not(HasSubstr("another motion")));
}

}  // namespace
}  // namespace lp
