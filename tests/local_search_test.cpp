// local_search: determinism at 1, 2 and 8 threads, greedy acceptance never raising z, the
// returned pattern never worse than the start, several disjoint moves per iteration, the move
// generator's proposals, and its bad options.
#include <gtest/gtest.h>

#include <cstring>

#include <tbb/task_arena.h>

#include "framework/core/error.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/local_search/local_search.h"
#include "strategies/registry.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

using test::same_bits;
using test::same_pattern;

struct SearchRun {
  test::RunLog log;
  Pattern pattern;
  RunSummary summary;
  LoopTotals totals;
};

// Runs `block` in an arena of exactly `threads` threads (8 on a 2-core machine still runs 8).
// `blurred`: scored by density (sigma 3, blurred everywhere), where local_search starts from the guide.
SearchRun run_in_arena(const std::string& block, int threads, std::int64_t iterations, Pattern start = {},
                       bool blurred = false) {
  auto strategy = make_pipeline(Json::parse(block), "t.json", "/strategy");
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const ShapeSet shapes = test::builtin_shapes();
  const MeanAbsDifference mean_abs(guide, shapes);
  const DensityObjective density(guide, shapes, 3.0);
  const Objective& objective = blurred ? static_cast<const Objective&>(density) : mean_abs;
  SearchRun out;
  out.pattern = start.width ? start : test::empty_frame(96, 80);
  Budget b;
  b.max_iterations = iterations;
  tbb::task_arena arena(threads);
  arena.execute([&] { out.summary = strategy->run(Problem{objective, guide, shapes, 7}, out.pattern, b, {&out.log}); });
  return out;
}

TEST(LocalSearch, SameSeedIsBitIdenticalAtOneTwoAndEightThreads) {
  for (const char* block : {R"({"type": "local_search", "candidates": 64})",
                            R"({"type": "local_search", "candidates": 48, "acceptance": "annealed"})",
                            R"({"type": "local_search", "candidates": 32, "accept_disjoint": false})", R"({})"}) {
    const SearchRun one = run_in_arena(block, 1, 150), two = run_in_arena(block, 2, 150),
                    eight = run_in_arena(block, 8, 150);
    ASSERT_FALSE(one.log.z_all.empty());
    EXPECT_TRUE(same_bits(one.log.z_all, two.log.z_all)) << block;
    EXPECT_TRUE(same_bits(one.log.z_all, eight.log.z_all)) << block;
    EXPECT_TRUE(same_bits(one.log.z_reference, eight.log.z_reference)) << block;
    EXPECT_TRUE(same_bits(one.log.columns, eight.log.columns)) << block;
    EXPECT_TRUE(same_pattern(one.pattern, two.pattern)) << block;
    EXPECT_TRUE(same_pattern(one.pattern, eight.pattern)) << block;
    EXPECT_LT(one.summary.z_final, one.summary.z_initial) << block;
  }
  // From the guide start (density blurs): the start and the moves after it, past two updates of
  // the adaptive mix (every 200 iterations, learned from the candidates' z: move_mix.h).
  const SearchRun one = run_in_arena(R"({"candidates": 64})", 1, 450, {}, true),
                  two = run_in_arena(R"({"candidates": 64})", 2, 450, {}, true),
                  eight = run_in_arena(R"({"candidates": 64})", 8, 450, {}, true);
  EXPECT_TRUE(same_bits(one.log.z_all, two.log.z_all));
  EXPECT_TRUE(same_bits(one.log.z_all, eight.log.z_all));
  EXPECT_TRUE(same_pattern(one.pattern, two.pattern));
  EXPECT_TRUE(same_pattern(one.pattern, eight.pattern));
  EXPECT_GT(one.pattern.instances.size(), 100u);  // the guide start's instances
  // The start itself (diffused, relaxed and sized: guide_relax.h) before any move.
  EXPECT_EQ(std::memcmp(&one.summary.z_initial, &two.summary.z_initial, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&one.summary.z_initial, &eight.summary.z_initial, sizeof(double)), 0);
}

TEST(LocalSearch, GreedyNeverRaisesZAndReportsThePatternItReturns) {
  const SearchRun r = run_in_arena(R"({"type": "local_search", "candidates": 64})", 2, 300);
  for (std::size_t i = 1; i < r.log.z_reference.size(); ++i)
    ASSERT_LE(r.log.z_reference[i], r.log.z_reference[i - 1]) << i;
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  MeanAbsDifference objective(guide, test::builtin_shapes());
  EXPECT_EQ(objective.evaluate(r.pattern), r.summary.z_final);
  EXPECT_EQ(r.summary.z_final, r.log.z_reference.back());
  EXPECT_GT(r.pattern.instances.size(), 0u);
}

TEST(LocalSearch, AnnealedNeverReturnsWorseThanItsStart) {
  const Pattern start = test::random_pattern(96, 80, 40, 6, 20, 3, true);
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  MeanAbsDifference objective(guide, test::builtin_shapes());
  Pattern s = start;
  s.shapes = test::empty_frame(96, 80).shapes;
  const double z_start = objective.evaluate(s);
  const SearchRun r = run_in_arena(R"({"type": "local_search", "candidates": 2, "acceptance": "annealed",
                                 "schedule": {"t0": 0.01, "cooling": 0.999}})",
                                   2, 400, s);
  EXPECT_LE(r.summary.z_final, z_start);
  EXPECT_EQ(objective.evaluate(r.pattern), r.summary.z_final);
  // The hot schedule accepted uphill moves, so the reference rose at least once.
  bool rose = false;
  for (std::size_t i = 1; i < r.log.z_reference.size(); ++i)
    rose = rose || r.log.z_reference[i] > r.log.z_reference[i - 1];
  EXPECT_TRUE(rose);
}

TEST(LocalSearch, AcceptsSeveralDisjointMovesPerIterationAndScoresThemIncrementally) {
  MeanAbsDifference objective(test::soft_guide(96, 80, 0.4, 0.25), test::builtin_shapes());
  LocalSearch ls(LocalSearch::Options::from_json(Json::parse(R"({"candidates": 128})"), "t", "/strategy"));
  LocalMoveProposer moves(ls.options(), objective, 3, 7);
  LoopSettings settings{"local_search", 128, 7};
  settings.accept_disjoint = true;
  Pattern p = test::empty_frame(96, 80);
  Budget b;
  b.max_iterations = 40;
  LoopTotals totals;
  const RunSummary s = run_stochastic_loop(objective, moves, settings, p, b, {}, &totals);
  EXPECT_GT(totals.moves, s.accepted);  // more moves than accepting iterations
  EXPECT_EQ(totals.full, 0);            // every one-instance move scored from its pixels
  EXPECT_EQ(totals.incremental, 40 * 128);
  EXPECT_EQ(objective.evaluate(p), s.z_final);
}

TEST(LocalMoveProposer, AddsWhereTheResidualTilesLackLightAndRespectsTheWeights) {
  // Light only in the tile at column 2, row 1 (pixels [32, 48) x [16, 32)).
  Image guide(64, 48, 1, 0.0f);
  for (int y = 16; y < 32; ++y)
    for (int x = 32; x < 48; ++x) guide.at(x, y) = 1.0f;
  MeanAbsDifference objective(guide, test::builtin_shapes());
  LocalSearch::Options o = LocalSearch::Options::from_json(Json::parse(R"({"moves": {"add": 1, "delete": 0, "move": 0,
      "rotate": 0, "tilt": 0, "scale": 0, "shape": 0}})"),
                                                           "t", "/strategy");
  LocalMoveProposer p(o, objective, 3, 1);
  const Pattern ref = test::empty_frame(64, 48);
  const auto scratch = objective.make_scratch();
  const auto state = objective.make_reference(ref, *scratch);
  p.prepare(ref, state->z, state.get());
  ASSERT_EQ(p.add_weights().size(), 12u);
  for (int k = 0; k < 200; ++k) {
    ChangeSet c;
    p.propose(ref, 0, k, c);
    ASSERT_EQ(c.added.size(), 1u);
    EXPECT_GE(c.added[0].x, 32);
    EXPECT_LT(c.added[0].x, 48);
    EXPECT_GE(c.added[0].y, 16);
    EXPECT_LT(c.added[0].y, 32);
    EXPECT_GE(c.added[0].scale, p.scales()[0]);
    EXPECT_LE(c.added[0].scale, p.scales()[1]);
  }
  // Move weights 1 : 3 between delete and move: about a quarter deletes.
  o = LocalSearch::Options::from_json(Json::parse(R"({"moves": {"add": 0, "delete": 1, "move": 3, "rotate": 0,
      "tilt": 0, "scale": 0, "shape": 0}})"),
                                      "t", "/strategy");
  LocalMoveProposer q(o, objective, 3, 2);
  Pattern one = ref;
  one.instances.resize(5);
  q.prepare(one, 0.0, nullptr);
  int deletes = 0;
  for (int k = 0; k < 4000; ++k) {
    ChangeSet c;
    q.propose(one, 0, k, c);
    EXPECT_EQ(q.kind_of(0, k) == MoveKind::Delete, c.removed.size() == 1u);
    deletes += static_cast<int>(c.removed.size());
    EXPECT_TRUE(c.added.empty());
  }
  EXPECT_NEAR(deletes / 4000.0, 0.25, 0.03);
}

std::string option_error(const std::string& json) {
  try {
    make_pipeline(Json::parse(json), "c.json", "/strategy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LocalSearch, BadOptionsNameTheField) {
  EXPECT_EQ(option_error(R"({"type": "local_search", "candidates": 0})"),
            "c.json: /strategy/candidates = 0: must be an integer in [1, 65536]");
  EXPECT_EQ(option_error(R"({"type": "local_search", "moves": {"add": -1}})"),
            "c.json: /strategy/moves/add = -1: must be a weight in [0, 1e6]");
  EXPECT_EQ(option_error(R"({"type": "local_search", "moves": {"add": 0, "delete": 0, "move": 0, "rotate": 0,
                              "tilt": 0, "scale": 0, "shape": 0}})"),
            "c.json: /strategy/moves: the move weights are all 0 (give at least one a positive weight)");
  EXPECT_NE(option_error(R"({"type": "local_search", "moves": {"jump": 1}})").find("/strategy/moves/jump: unknown key"),
            std::string::npos);
  EXPECT_EQ(option_error(R"({"type": "local_search", "acceptance": "always"})"),
            "c.json: /strategy/acceptance = \"always\": must be \"greedy\" or \"annealed\"");
  EXPECT_NE(option_error(R"({"type": "local_search", "schedule": {"t0": -1}})").find("/strategy/schedule/t0"),
            std::string::npos);
  EXPECT_EQ(option_error(R"({"type": "local_search", "scale_min": -1})"),
            "c.json: /strategy/scale_min = -1: must be >= 0 (0: 1.5 where the objective scores pixels unblurred (it "
            "has a z_LB), else 3)");
  EXPECT_EQ(option_error(R"({"type": "local_search", "scale_min": 8, "scale_max": 5})"),
            "c.json: /strategy/scale_max = 5: must be >= scale_min (8)");
  EXPECT_EQ(option_error(R"({"type": "local_search", "lambda_cre": 1})"),
            "c.json: /strategy/lambda_cre = 1: must be in [0, 1)");
  EXPECT_EQ(option_error(R"({"type": "local_search", "max_instances": 10, "initial_count": 11})"),
            "c.json: /strategy/initial_count = 11: must be <= max_instances (10)");
  EXPECT_EQ(option_error(R"({"type": "local_search", "max_instances": 0, "initial_count": 6000})"), "");
}

TEST(LocalSearch, TheDefaultInstanceCapFollowsTheRenderArea) {
  LocalSearch::Options o;
  EXPECT_EQ(o.max_instances, 0);
  EXPECT_EQ(o.instance_cap(512, 384), 12288);  // one per 16 pixels
  EXPECT_EQ(o.instance_cap(256, 192), 5000);   // at least 5000
  EXPECT_EQ(o.instance_cap(16384, 16384), 1'000'000);
  o.max_instances = 7;
  EXPECT_EQ(o.instance_cap(512, 384), 7);
}

// The default scales follow the objective: [1.5, 20] px where it scores pixels unblurred (a z_LB
// exists: mean_abs, density on a black-and-white guide), [3, 40] where it blurs (density on grey);
// a value given is kept, and one side given moves the other's default only to keep the range whole.
TEST(LocalSearch, DefaultScalesFollowWhetherTheObjectiveBlurs) {
  const Image grey = test::soft_guide(96, 80, 0.4, 0.25);
  Image binary = grey;
  for (float& v : binary.data) v = v > 0.5f ? 1.0f : 0.0f;
  const ShapeSet shapes = test::builtin_shapes();
  const MeanAbsDifference mean_abs(grey, shapes);
  const DensityObjective blurred(grey, shapes, 3.0);
  const auto crisp = DensityObjective::make(binary, shapes, {});
  auto range = [](const char* block, const Objective& objective) {
    return LocalSearch::Options::from_json(Json::parse(block), "t", "/strategy").scale_range(objective);
  };
  using R = std::array<double, 2>;
  EXPECT_EQ(range("{}", mean_abs), (R{1.5, 20.0}));
  EXPECT_EQ(range("{}", *crisp), (R{1.5, 20.0}));
  EXPECT_EQ(range("{}", blurred), (R{3.0, 40.0}));
  EXPECT_EQ(range(R"({"scale_min": 4, "scale_max": 14})", mean_abs), (R{4.0, 14.0}));
  EXPECT_EQ(range(R"({"scale_min": 30})", mean_abs), (R{30.0, 30.0}));
  EXPECT_EQ(range(R"({"scale_max": 2})", blurred), (R{2.0, 2.0}));
  EXPECT_EQ(range(R"({"scale_max": 10})", blurred), (R{3.0, 10.0}));
}

}  // namespace
}  // namespace lp
