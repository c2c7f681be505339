// The swappable strategies (issue #4): random search, simulated annealing, Ceres refinement and
// pipelines, in process. Determinism at 1 and 2 threads, monotone references for the greedy ones,
// the Metropolis rule on its own, and Ceres recovering deliberately shrunk scales.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/error.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "strategies/ceres_refine/ceres_refine.h"
#include "strategies/random_search/random_search.h"
#include "strategies/registry.h"
#include "strategies/simulated_annealing/simulated_annealing.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

using test::same_bits;
using test::same_pattern;
using Log = test::RunLog;
using Outcome = test::StrategyRun;

Image blob(int w, int h) { return test::soft_guide(w, h, 0.45, 0.2); }

Outcome run(const std::string& block, int threads, std::int64_t iterations, std::uint64_t seed = 5) {
  auto strategy = make_pipeline(Json::parse(block), "t.json", "/strategy");
  return test::run_strategy(*strategy, blob(96, 96), threads, iterations, seed);
}

const char* const kSmall = R"("scale_min": 4, "scale_max": 14)";

class EveryStrategy : public ::testing::TestWithParam<std::string> {};

std::string strategy_case_name(const ::testing::TestParamInfo<std::string>& info) {
  static const char* const names[] = {"random_search", "annealing_random", "annealing_cells", "cells_then_ceres"};
  return names[info.index];
}

TEST_P(EveryStrategy, SameSeedIsBitIdenticalAtOneAndTwoThreads) {
  const std::string block = GetParam();
  const Outcome one = run(block, 1, 60), two = run(block, 2, 60);
  ASSERT_FALSE(one.log.z_all.empty());
  EXPECT_TRUE(same_bits(one.log.z_all, two.log.z_all));
  EXPECT_TRUE(same_bits(one.log.z_reference, two.log.z_reference));
  EXPECT_TRUE(same_bits(one.log.columns, two.log.columns));
  EXPECT_TRUE(same_bits(one.log.log_rows.empty() ? std::vector<double>{} : std::vector<double>{one.log.log_rows[1]},
                        two.log.log_rows.empty() ? std::vector<double>{} : std::vector<double>{two.log.log_rows[1]}));
  EXPECT_TRUE(same_pattern(one.pattern, two.pattern));
  EXPECT_LT(one.summary.z_final, one.summary.z_initial);
  // The pattern handed back is the one whose z was reported.
  MeanAbsDifference objective(blob(96, 96), test::builtin_shapes());
  EXPECT_EQ(objective.evaluate(one.pattern), one.summary.z_final);
}

INSTANTIATE_TEST_SUITE_P(
    All, EveryStrategy,
    ::testing::Values(std::string(R"({"type": "random_search", )") + kSmall + "}",
                      std::string(R"({"type": "simulated_annealing", )") + kSmall + "}",
                      std::string(R"({"type": "simulated_annealing", "moves": "cell_heuristic", "cell_size": 16, )") +
                          kSmall + "}",
                      std::string(R"([{"type": "cell_heuristic", "cell_size": 16, "max_iterations": 40, )") + kSmall +
                          R"(}, {"type": "ceres_refine", "refine_offsets": true}])"),
    strategy_case_name);

TEST(RandomSearch, ReferenceZNeverRises) {
  const Outcome o = run(std::string(R"({"type": "random_search", )") + kSmall + "}", 2, 150);
  for (std::size_t i = 1; i < o.log.z_reference.size(); ++i) EXPECT_LE(o.log.z_reference[i], o.log.z_reference[i - 1]);
  EXPECT_EQ(o.summary.z_final, o.log.z_reference.back());
}

TEST(Metropolis, AcceptsWorseMovesAtHighTemperatureAndNoneAtZero) {
  EXPECT_EQ(metropolis_probability(-0.1, 0.0), 1.0);
  EXPECT_EQ(metropolis_probability(0.0, 0.0), 1.0);
  EXPECT_EQ(metropolis_probability(0.01, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(metropolis_probability(0.01, 0.01), std::exp(-1.0));
  int hot = 0, warm = 0, cold = 0, better = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    hot += metropolis_accept(1e-3, 1.0, 11, i);      // p = exp(-0.001) ~ 1
    warm += metropolis_accept(1e-3, 1e-3, 11, i);    // p = exp(-1)
    cold += metropolis_accept(1e-12, 0.0, 11, i);    // T = 0: never a worse move
    better += metropolis_accept(-1e-3, 0.0, 11, i);  // better or equal: always
  }
  EXPECT_GT(hot, n * 99 / 100);
  EXPECT_NEAR(warm / double(n), std::exp(-1.0), 0.03);
  EXPECT_EQ(cold, 0);
  EXPECT_EQ(better, n);
  // The uniform is the Stream for (seed, iteration, 0, Accept): a pure function of its inputs.
  EXPECT_EQ(metropolis_accept(1e-3, 1e-3, 11, 7), metropolis_accept(1e-3, 1e-3, 11, 7));
}

TEST(SimulatedAnnealing, ReferenceMayRiseButTheBestIsReturnedAndTemperatureRecorded) {
  const Outcome o =
      run(std::string(R"({"type": "simulated_annealing", "schedule": {"t0": 0.002, "cooling": 0.98}, )") + kSmall + "}",
          2, 200);
  bool rose = false;
  for (std::size_t i = 1; i < o.log.z_reference.size(); ++i) rose |= o.log.z_reference[i] > o.log.z_reference[i - 1];
  EXPECT_TRUE(rose);  // worse moves were accepted while hot
  double best = o.summary.z_initial;
  for (double z : o.log.z_reference) best = std::min(best, z);
  EXPECT_EQ(o.summary.z_final, best);
  ASSERT_EQ(o.log.columns.size(), o.log.z_reference.size());
  EXPECT_DOUBLE_EQ(o.log.columns[0], 0.002);
  EXPECT_DOUBLE_EQ(o.log.columns[10], 0.002 * std::pow(0.98, 10));
}

TEST(SimulatedAnnealing, EstimatesTheStartingTemperatureAfterTheWarmup) {
  const Outcome o =
      run(std::string(R"({"type": "simulated_annealing", "schedule": {"warmup": 10}, )") + kSmall + "}", 1, 60);
  ASSERT_EQ(o.log.columns.size(), 60u);
  EXPECT_TRUE(std::isnan(o.log.columns[0]));
  EXPECT_TRUE(std::isnan(o.log.columns[9]));
  const double t = o.log.columns.back();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 0.1);
}

// A pattern and a guide that is exactly its render: z = 0 at the true scales.
struct Truth {
  Pattern pattern = test::random_pattern(160, 160, 14, 14, 26, 21, true);
  ShapeSet shapes = test::builtin_shapes();
  Image guide;
  Truth() {
    RasterScratch rs;
    const auto mask = render_mask(pattern, shapes, rs);
    guide = Image(160, 160, 1);
    for (std::size_t i = 0; i < mask.size(); ++i) guide.data[i] = mask[i];
  }
};

TEST(CeresRefine, RecoversScalesShrunkByTwentyPercent) {
  Truth t;
  MeanAbsDifference objective(t.guide, t.shapes);
  Pattern shrunk = t.pattern;
  for (auto& in : shrunk.instances) in.scale *= 0.8;
  const double z_shrunk = objective.evaluate(shrunk);
  CeresRefine refine(CeresRefine::Options::from_json(Json::object(), "t", "/strategy"));
  Log log;
  Pattern p = shrunk;
  const RunSummary r = refine.run(Problem{objective, t.guide, t.shapes, 1}, p, Budget{}, {&log});
  EXPECT_EQ(r.z_initial, z_shrunk);
  EXPECT_LT(r.z_final, 0.5 * z_shrunk) << "z " << z_shrunk << " -> " << r.z_final;
  EXPECT_EQ(objective.evaluate(p), r.z_final);
  double err = 0;
  for (std::size_t i = 0; i < p.instances.size(); ++i)
    err += std::abs(p.instances[i].scale / t.pattern.instances[i].scale - 1);
  // From 20% off to within 10% on average: overlapped instances' scales are barely observable.
  EXPECT_LT(err / p.instances.size(), 0.1) << "z " << z_shrunk << " -> " << r.z_final;
  ASSERT_GE(log.log_rows.size(), 8u * 2);  // Ceres' iteration summaries, 8 columns a row
  EXPECT_EQ(log.log_rows.size() % 8, 0u);
}

TEST(CeresRefine, NeverReturnsAHigherZThanItsInput) {
  const ShapeSet shapes = test::builtin_shapes();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Image guide = blob(128, 128);
    MeanAbsDifference objective(guide, shapes);
    Pattern p = test::random_pattern(128, 128, 30, 6, 30, seed);
    const double z_in = objective.evaluate(p);
    CeresRefine refine(CeresRefine::Options::from_json(
        Json::parse(R"({"refine_offsets": true, "solver": {"max_num_iterations": 5}})"), "t", "/strategy"));
    const RunSummary r = refine.run(Problem{objective, guide, shapes, 1}, p, Budget{}, {});
    EXPECT_LE(r.z_final, z_in);
    EXPECT_EQ(objective.evaluate(p), r.z_final);
  }
}

TEST(Pipeline, StagesContinueOneRunAndMergeColumns) {
  const Outcome o = run(std::string(R"([{"type": "cell_heuristic", "cell_size": 16, "max_iterations": 15, )") + kSmall +
                            R"(}, {"type": "simulated_annealing", "max_iterations": 10, "schedule": {"t0": 1e-4}, )" +
                            kSmall + R"(}, {"type": "ceres_refine"}])",
                        1, 0);
  ASSERT_EQ(o.log.stages.size(), 26u);
  EXPECT_EQ(o.log.stage_starts, (std::vector<std::int32_t>{0, 1, 2}));
  for (std::size_t i = 0; i < o.log.iterations.size(); ++i)
    EXPECT_EQ(o.log.iterations[i], static_cast<std::int64_t>(i));
  EXPECT_EQ(o.log.stages[14], 0);
  EXPECT_EQ(o.log.stages[15], 1);
  EXPECT_EQ(o.log.stages[25], 2);
  EXPECT_TRUE(std::isnan(o.log.columns[0]));  // the cell heuristic has no temperature
  EXPECT_DOUBLE_EQ(o.log.columns[15], 1e-4);  // the annealing stage's first
  EXPECT_EQ(o.summary.iterations, 26);
}

std::string pipeline_error(const std::string& json) {
  try {
    make_pipeline(Json::parse(json), "c.json", "/strategy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Pipeline, BadInputNamesTheField) {
  EXPECT_NE(pipeline_error(R"({"type": "tabu"})").find("c.json: /strategy/type = \"tabu\": unknown strategy"),
            std::string::npos);
  EXPECT_NE(pipeline_error(R"([{"type": "cell_heuristic", "max_seconds": 2}, {"type": "random_search"}])")
                .find("c.json: /strategy/1: stage \"random_search\" has no budget"),
            std::string::npos);
  EXPECT_EQ(pipeline_error(R"([{"type": "cell_heuristic", "max_seconds": 2}, {"type": "ceres_refine"}])"), "");
  EXPECT_NE(pipeline_error(R"([])").find("/strategy: must list at least one"), std::string::npos);
  EXPECT_NE(pipeline_error(R"({"type": "simulated_annealing", "schedule": {"t0": 0}})")
                .find("/strategy/schedule/t0 = 0: must be > 0"),
            std::string::npos);
  EXPECT_NE(
      pipeline_error(R"({"type": "simulated_annealing", "schedule": {"t0": -1}})").find("/strategy/schedule/t0 = -1"),
      std::string::npos);
  EXPECT_NE(pipeline_error(R"({"type": "simulated_annealing", "schedule": {"cooling": 1}})")
                .find("/strategy/schedule/cooling = 1: must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(pipeline_error(R"({"type": "simulated_annealing", "schedule": {"cooling": 0}})")
                .find("/strategy/schedule/cooling"),
            std::string::npos);
  EXPECT_NE(pipeline_error(R"({"type": "simulated_annealing", "moves": "cells"})").find("/strategy/moves"),
            std::string::npos);
  EXPECT_NE(
      pipeline_error(R"({"type": "simulated_annealing", "lambda_cre": 0.2})").find("/strategy/lambda_cre: unknown key"),
      std::string::npos);  // a cell-heuristic option with blind moves
  EXPECT_NE(
      pipeline_error(R"({"type": "random_search", "delete_probability": 2})").find("/strategy/delete_probability = 2"),
      std::string::npos);
  const std::string ceres = pipeline_error(R"({"type": "ceres_refine", "solver": {"max_num_iterations": -1}})");
  EXPECT_NE(ceres.find("c.json: /strategy/solver: Ceres rejects these options: "), std::string::npos) << ceres;
  EXPECT_NE(ceres.find("max_num_iterations"), std::string::npos) << ceres;
  EXPECT_NE(pipeline_error(R"({"type": "ceres_refine", "solver": {"linear_solver_type": "MAGIC"}})")
                .find("/strategy/solver/linear_solver_type"),
            std::string::npos);
  EXPECT_NE(pipeline_error(R"([{"type": "random_search", "max_seconds": -1}])").find("/strategy/0/max_seconds = -1"),
            std::string::npos);
}

// The move options are read and checked by one MoveOptions: every stochastic strategy, and
// annealing with either kind of move, rejects a bad one with the very same line.
TEST(MoveOptions, EveryStrategyRejectsABadSharedFieldAlike) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"("initial_count": 30, "max_instances": 20)",
       "c.json: /strategy/initial_count = 30: must be <= max_instances (20)"},
      {R"("initial_count": -1)", "c.json: /strategy/initial_count = -1: must be an integer in [0, 1000000]"},
      {R"("max_instances": 0)", "c.json: /strategy/max_instances = 0: must be an integer in [1, 1000000]"},
      {R"("scale_min": 0)", "c.json: /strategy/scale_min = 0: must be > 0"},
      {R"("scale_max": 5)", "c.json: /strategy/scale_max = 5: must be >= scale_min (8)"},
      {R"("scale_step": 1)", "c.json: /strategy/scale_step = 1: must be in [0, 1)"},
      {R"("offset_sigma": -1)", "c.json: /strategy/offset_sigma = -1: must be >= 0"},
      {R"("rotation_sigma": -0.5)", "c.json: /strategy/rotation_sigma = -0.5: must be >= 0"},
      {R"("tilt_sigma": -2)", "c.json: /strategy/tilt_sigma = -2: must be >= 0"},
      {R"("tilt_max": 90)", "c.json: /strategy/tilt_max = 90: must be in [0, 90)"},
      {R"("perturb_probability": 1.5)", "c.json: /strategy/perturb_probability = 1.5: must be in [0, 1]"},
  };
  const std::vector<std::string> strategies = {R"("type": "cell_heuristic")", R"("type": "random_search")",
                                               R"("type": "simulated_annealing")",
                                               R"("type": "simulated_annealing", "moves": "cell_heuristic")"};
  for (const auto& [fields, message] : bad)
    for (const auto& type : strategies)
      EXPECT_EQ(pipeline_error("{" + type + ", " + fields + "}"), message) << type << ", " << fields;
}

TEST(MoveOptions, DefaultsAreTheSameInEveryStrategy) {
  for (const MoveOptions& o : {MoveOptions(CellHeuristic::Options::from_json(Json::object(), "c.json", "/strategy")),
                               MoveOptions(RandomSearch::Options::from_json(Json::object(), "c.json", "/strategy"))}) {
    EXPECT_EQ(o.initial_count, 20);
    EXPECT_EQ(o.max_instances, 5000);
    EXPECT_EQ(o.scale_min, 8.0);
    EXPECT_EQ(o.scale_max, 40.0);
    EXPECT_EQ(o.scale_step, 0.1);
    EXPECT_EQ(o.offset_sigma, 1.0);
    EXPECT_EQ(o.rotation_sigma, 3.0);
    EXPECT_EQ(o.tilt_sigma, 1.0);
    EXPECT_EQ(o.tilt_max, 30.0);
    EXPECT_EQ(o.perturb_probability, 1.0);
  }
}

}  // namespace
}  // namespace lp
