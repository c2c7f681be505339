// in_motion's visible-motion term (framework/animate/visible_motion_term.h, "motion_weight"): each
// pair's motion is animate's motion_frame bit for bit, z adds mu x max(0, floor - m) to the
// frames' mean, its changes equal full evaluation bit for bit (planes too), mu = 0 changes
// nothing, and its bad values and memory are refused naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "framework/animate/animator.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/animate/in_motion_state.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/incremental_program.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change_run.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<InMotionObjective> moving_in_motion(std::unique_ptr<Objective> base, const Image& guide,
                                                    const ShapeSet& shapes, std::uint64_t seed, long long loop,
                                                    int frames, double mu, double floor) {
  const AnimationOptions o = test::lively_motion(seed);
  auto term = mu > 0.0 ? std::make_shared<VisibleMotionTerm>(shapes, guide.width, guide.height, mu, floor) : nullptr;
  return std::make_unique<InMotionObjective>(std::move(base), guide_groups(guide, o), o, loop,
                                             in_motion_times(frames, loop, InMotionObjective::Sampling::Even, seed),
                                             0.0, std::move(term));
}

TEST(InMotionMotionTerm, EachPairIsAnimatesMotionFrameAndZAddsThePenalty) {
  const Image guide = test::random_guide(96, 72, 8);
  const ShapeSet shapes = test::builtin_shapes();
  const AnimationOptions o = test::lively_motion(5);
  Pattern p = test::random_pattern(96, 72, 40, 4, 14, 6);
  p.has_ids = true;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = 3 * i + 1;
  p.groups = guide_groups(guide, o);
  const long long loop = 40;
  // Frames 0, 10, 20 and 30, followed by 1, 11, 21 and 31; the wrap (t = 39 followed by frame 0)
  // is checked below with every frame sampled.
  const auto plain =
      moving_in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, shapes, 5, loop, 4, 0.0, 1.0);
  const double mu = 3.5, floor = 0.2;
  const auto obj =
      moving_in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, shapes, 5, loop, 4, mu, floor);
  MeanAbsDifference frame_objective(guide, shapes);
  AnimationJob job;
  job.layers.emplace_back(&p, &shapes, o, FrameStyle{}, &frame_objective);
  job.frames = loop;
  job.loop = true;
  const AnimationResult r = run_animation(job);
  const std::vector<double> m = obj->pair_motion(p);
  ASSERT_EQ(m.size(), 4u);
  const double pixels = 96.0 * 72.0;
  std::int64_t changed = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const double played = r.motion[static_cast<std::size_t>(obj->next_time(k))];
    EXPECT_EQ(m[k], played) << "pair " << k;
    EXPECT_GT(played, 0.0);  // the pairs move
    changed += std::llround(played * pixels);
  }
  const double motion = static_cast<double>(changed) / (4.0 * pixels);
  ASSERT_LT(motion, floor);  // the hinge is active
  EXPECT_EQ(obj->evaluate(p), plain->evaluate(p) + mu * (floor - motion));
  EXPECT_EQ(obj->z_divisor(), 0.0);  // z is no integer quotient any more
  EXPECT_TRUE(plain->pair_motion(p).empty());
  // Every frame sampled: the last pair is frame 39 into frame 0, which animate writes as frame 0's
  // motion in a finished loop.
  const auto every =
      moving_in_motion(std::make_unique<MeanAbsDifference>(guide, shapes), guide, shapes, 5, loop, 40, mu, floor);
  const std::vector<double> all = every->pair_motion(p);
  ASSERT_EQ(all.size(), 40u);
  ASSERT_EQ(every->next_time(39), 0);
  for (std::size_t k = 0; k < all.size(); ++k)
    EXPECT_EQ(all[k], r.motion[static_cast<std::size_t>(every->next_time(k))]) << "pair " << k;
}

TEST(InMotionMotionTerm, ThreeThousandRandomChangesEqualFullEvaluationUnderBothBases) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int changes = 0;
  for (std::uint64_t seq = 0; seq < 60; ++seq) {
    const int w = 41 + static_cast<int>(seq % 5) * 11, h = 33 + static_cast<int>(seq % 3) * 13;
    const Image guide = test::random_guide(w, h, seq);
    std::unique_ptr<Objective> base;
    if (seq % 2) base = std::make_unique<MeanAbsDifference>(guide, shapes);
    else base = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    // Linear (floor 1) and hinged floors, one to four pairs, the last frame's follower wrapping to 0.
    const double floor = seq % 3 == 0 ? 1.0 : 0.01 * static_cast<double>(seq % 7);
    const int frames = 1 + static_cast<int>(seq % 4);
    const long long loop = seq % 5 == 0 ? frames : 24;
    const auto obj = moving_in_motion(std::move(base), guide, shapes, seq, loop, frames, 0.5 + seq, floor);
    Stream rng(seq, 3, 0, Purpose::Test);
    test::expect_random_changes_equal_full_evaluation(
        *obj, w, h, ns, rng, 50, seq, [&](const ReferenceState& kept, const ReferenceState& fresh) {
          const auto& a = static_cast<const in_motion_detail::InMotionState&>(kept);
          const auto& b = static_cast<const in_motion_detail::InMotionState&>(fresh);
          ASSERT_EQ(a.pairs.size(), static_cast<std::size_t>(frames));
          for (std::size_t k = 0; k < a.pairs.size(); ++k) {
            EXPECT_EQ(a.pairs[k].changed, b.pairs[k].changed) << "sequence " << seq << " pair " << k;
            EXPECT_EQ(a.pairs[k].now, b.pairs[k].now) << "sequence " << seq << " pair " << k;
            EXPECT_EQ(a.pairs[k].next, b.pairs[k].next) << "sequence " << seq << " pair " << k;
          }
        });
    if (HasFatalFailure()) return;
    changes += 50;
  }
  EXPECT_EQ(changes, 3000);
}

// The differential fuzz target's program (fuzz/incremental_fuzzer.cpp) with the term on: in_motion
// (byte 2, bit 6) and its price on stillness (byte 3, bit 3), hinge or linear (bit 2), any shape
// of every fill path, instances leaving the frame, the last one removed.
TEST(InMotionMotionTerm, TheDifferentialFuzzProgramFindsNothingWithTheTermOn) {
  Stream rng(78, 0, 0, Purpose::Test);
  for (int k = 0; k < 300; ++k) {
    std::vector<std::uint8_t> bytes(64 + rng.below(400));
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng.below(256));
    bytes[2] |= 0x40;
    bytes[3] |= 0x08;
    ASSERT_EQ(test::run_incremental_program(bytes.data(), bytes.size()), "") << "input " << k;
  }
}

TEST(InMotionMotionTerm, BadWeightsAndFloorsAreRefusedByTheLibrary) {
  const ShapeSet shapes = test::builtin_shapes();
  for (double mu : {-1.0, std::nan(""), 1e7})
    EXPECT_THROW(VisibleMotionTerm(shapes, 8, 8, mu, 1.0), std::invalid_argument) << mu;
  for (double floor : {-0.1, std::nan(""), 1.5})
    EXPECT_THROW(VisibleMotionTerm(shapes, 8, 8, 1.0, floor), std::invalid_argument) << floor;
}

// A small loop's fields, then `more` (appended: no literal + temporary string).
std::string small_loop_fields(const std::string& more = "") {
  std::string s = R"(, "frames": 4, "loop": 60)";
  s += more;
  return s;
}

std::string term_config(const std::string& fields, const std::string& extra = "", const char* size = "[96, 72]") {
  return R"({"guide": ")" + (test::source_dir() / "experiments/assets/strokes.png").string() + R"(", "size": )" + size +
         R"(, "objective": {"type": "in_motion")" + fields + "}" + extra + "}";
}

std::string threads_stop(const std::string& stop, const char* threads) {
  std::string s = stop;
  s += R"(, "threads": )";
  s += threads;
  return s;
}

std::string optimized_pattern(test::TempDir& dir, const std::string& config) {
  test::write_text(dir / "c.json", config);
  const auto r =
      test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string(), "--force", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return test::read_text(dir / "r.pattern.json");
}

TEST(InMotionMotionTerm, WeightZeroIsBitIdenticalAndAWeightIsTheSameAtOneTwoAndEightThreads) {
  test::TempDir dir;
  const std::string stop = R"(, "stop": {"max_iterations": 150})";
  EXPECT_EQ(
      optimized_pattern(dir, term_config(small_loop_fields(R"(, "motion_weight": 0, "motion_floor": 0.3)"), stop)),
      optimized_pattern(dir, term_config(small_loop_fields(), stop)));
  std::string first;
  for (const char* threads : {"1", "2", "8"}) {
    const std::string p =
        optimized_pattern(dir, term_config(small_loop_fields(R"(, "motion_weight": 20)"), threads_stop(stop, threads)));
    if (first.empty()) first = p;
    EXPECT_EQ(p, first) << threads << " threads";
  }
  EXPECT_NE(first, optimized_pattern(dir, term_config(small_loop_fields(), stop)));  // the term moves the search
}

TEST(InMotionMotionTerm, BadValuesAndTooLittleMemoryAreOneLineNamingTheFieldAndWriteNothing) {
  test::TempDir dir;
  const std::pair<std::string, std::string> cases[] = {
      {R"(, "motion_weight": -0.5)", "/objective/motion_weight"},
      {R"(, "motion_weight": 1e9)", "/objective/motion_weight"},
      {R"(, "motion_weight": "much")", "/objective/motion_weight"},
      {R"(, "motion_weight": 2, "motion_floor": 1.5)", "/objective/motion_floor"},
      {R"(, "motion_weight": 2, "motion_floor": -0.1)", "/objective/motion_floor"},
  };
  for (const auto& [fields, field] : cases) {
    test::write_text(dir / "c.json", term_config(small_loop_fields(fields)));
    const auto r = test::run_cli({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string()});
    EXPECT_EQ(r.exit_code, 2) << fields;
    EXPECT_THAT(r.err, HasSubstr(field)) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::count_files(dir.path()), 1) << fields;
  }
  // 20 frames' states at 4096 x 3072 take 20.1 GB, their 40 coverage planes 2.0 GB more: a budget
  // of 21 GB holds the states, not the planes.
  test::write_text(dir / "c.json",
                   term_config(R"(, "frames": 20, "loop": 150, "motion_weight": 2)", "", "[4096, 3072]"));
  const auto r = test::run_cli_env({"optimize", (dir / "c.json").string(), "-o", (dir / "r.h5").string()},
                                   {"LIGHTPLAN_MEMORY_BUDGET=21000000000"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/objective/frames = 20: 20 frames' states and their visible motion's coverage planes "
                               "(/objective/motion_weight)"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::count_files(dir.path()), 1);
}

}  // namespace
}  // namespace lp
