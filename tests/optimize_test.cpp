// The optimization framework and the paper's cell-heuristic strategy, in process (no files).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/optimize/config.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "strategies/registry.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

// Candidate k of `iteration` as a whole pattern (proposers write changes of the reference).
Pattern proposed(const Proposer& p, const Pattern& reference, std::int64_t iteration, int k) {
  ChangeSet c;
  p.propose(reference, iteration, k, c);
  Pattern out;
  apply_change(reference, c, out);
  return out;
}

using test::empty_frame;
using test::same_bits;
using test::same_pattern;
using Outcome = test::StrategyRun;

Image soft_guide(int w, int h) { return test::soft_guide(w, h, 0.4, 0.18); }

Outcome run_with_threads(int threads, std::int64_t iterations, std::uint64_t seed = 7) {
  CellHeuristic::Options o;
  o.cell_size = 16;
  o.scale_min = 4;
  o.scale_max = 16;
  CellHeuristic strategy(o);
  return test::run_strategy(strategy, soft_guide(128, 128), threads, iterations, seed);
}

TEST(StochasticLoop, SameSeedIsBitIdenticalAtOneTwoAndEightThreads) {
  const Outcome one = run_with_threads(1, 80), two = run_with_threads(2, 80), eight = run_with_threads(8, 80);
  ASSERT_EQ(one.log.z_all.size(), 80u * 12u);
  EXPECT_TRUE(same_bits(one.log.z_all, two.log.z_all));
  EXPECT_TRUE(same_bits(one.log.z_all, eight.log.z_all));
  EXPECT_TRUE(same_bits(one.log.z_reference, eight.log.z_reference));
  EXPECT_TRUE(same_pattern(one.pattern, two.pattern));
  EXPECT_TRUE(same_pattern(one.pattern, eight.pattern));
  EXPECT_GT(one.summary.accepted, 0);
  const Outcome other = run_with_threads(2, 80, 8);
  EXPECT_FALSE(same_bits(one.log.z_all, other.log.z_all));  // the seed matters
}

TEST(StochasticLoop, ReferenceZNeverRisesAndImproves) {
  const Outcome o = run_with_threads(2, 150);
  for (std::size_t i = 1; i < o.log.z_reference.size(); ++i) EXPECT_LE(o.log.z_reference[i], o.log.z_reference[i - 1]);
  EXPECT_LT(o.summary.z_final, o.summary.z_initial);
  EXPECT_EQ(o.summary.z_final, o.log.z_reference.back());
  // The pattern handed back is the one whose z was reported.
  const Image guide = soft_guide(128, 128);
  MeanAbsDifference objective(guide, test::builtin_shapes());
  EXPECT_EQ(objective.evaluate(o.pattern), o.summary.z_final);
}

TEST(StochasticLoop, StopsAtZ0AndOnInterrupt) {
  const Image guide = soft_guide(64, 64);
  const ShapeSet shapes = test::builtin_shapes();
  MeanAbsDifference objective(guide, shapes);
  CellHeuristic strategy({});
  Pattern p = empty_frame(64, 64);
  Budget b;
  b.z0 = 1.0;  // any pattern is good enough
  EXPECT_EQ(strategy.run(Problem{objective, guide, shapes, 1}, p, b, {}).reason, StopReason::Converged);
  std::atomic<bool> stop{true};
  Budget c;
  c.interrupt = &stop;
  Pattern q = empty_frame(64, 64);
  const RunSummary s = strategy.run(Problem{objective, guide, shapes, 1}, q, c, {});
  EXPECT_EQ(s.reason, StopReason::Interrupted);
  EXPECT_EQ(s.iterations, 0);
}

TEST(CellHeuristic, ProbabilityFormulasMatchThePaper) {
  EXPECT_DOUBLE_EQ(create_probability(0.65, 0.3), 0.5);  // (0.65 - 0.3) / (1 - 0.3)
  EXPECT_DOUBLE_EQ(create_probability(1.0, 0.3), 1.0);
  EXPECT_EQ(create_probability(0.3, 0.3), 0.0);  // only g > lambda_cre creates
  EXPECT_EQ(create_probability(-0.5, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(delete_probability(-0.65, -0.3), 0.5);  // (-0.65 + 0.3) / (-1 + 0.3)
  EXPECT_DOUBLE_EQ(delete_probability(-1.0, -0.3), 1.0);
  EXPECT_EQ(delete_probability(-0.3, -0.3), 0.0);
  EXPECT_EQ(delete_probability(0.5, -0.3), 0.0);
  EXPECT_NEAR(delete_probability(-0.55, -0.5), 0.1, 1e-12);
}

TEST(CellHeuristic, CreatesOnlyInTheCellThatNeedsLight) {
  Image guide(128, 128, 1, 0.0f);
  for (int y = 64; y < 96; ++y)
    for (int x = 32; x < 64; ++x) guide.at(x, y) = 1.0f;  // lattice cell (column 1, row 2) all white
  const ShapeSet shapes = test::builtin_shapes();
  CellHeuristic::Options o;  // cell_size 32
  o.offset_sigma = 0;
  const MeanAbsDifference proposer_objective(guide, shapes);
  CellHeuristicProposer proposer(o, proposer_objective, static_cast<int>(shapes.size()), 3);
  Pattern ref = empty_frame(128, 128);
  proposer.prepare(ref, 0.0, nullptr);
  EXPECT_DOUBLE_EQ(proposer.cells().lattice[2 * 4 + 1], 1.0);
  Pattern out = ref;
  for (int k = 0; k < 50; ++k) {
    out = proposed(proposer, ref, 0, k);
    ASSERT_EQ(out.instances.size(), 1u);  // p_cre = 1 there, 0 everywhere else
    const Instance& in = out.instances[0];
    EXPECT_GE(in.x, 32);
    EXPECT_LT(in.x, 64);
    EXPECT_GE(in.y, 64);
    EXPECT_LT(in.y, 96);
    EXPECT_GE(in.scale, o.scale_min);
    EXPECT_LE(in.scale, o.scale_max);
  }
}

TEST(CellHeuristic, CreationRateFollowsPCre) {
  Image guide(64, 64, 1, 0.65f);  // one 64-pixel cell with g = 0.65
  CellHeuristic::Options o;
  o.lambda_cre = 0.3;  // p_cre = (0.65 - 0.3) / (1 - 0.3) = 0.5
  o.cell_size = 64;
  const ShapeSet shapes = test::builtin_shapes();
  const MeanAbsDifference proposer_objective(guide, shapes);
  CellHeuristicProposer proposer(o, proposer_objective, static_cast<int>(shapes.size()), 5);
  Pattern ref = empty_frame(64, 64), out = ref;
  proposer.prepare(ref, 0.0, nullptr);
  int created = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    out = proposed(proposer, ref, 1, k);
    created += static_cast<int>(out.instances.size());
  }
  EXPECT_NEAR(created / double(n), 0.5, 0.05);
}

TEST(CellHeuristic, DeletesShrinksAndGrowsByInstanceCell) {
  Image guide(128, 128, 1, 0.0f);  // black: every covered pixel is too much light
  const ShapeSet shapes = test::builtin_shapes();
  CellHeuristic::Options o;
  o.offset_sigma = o.rotation_sigma = o.tilt_sigma = 0;
  Pattern ref = empty_frame(128, 128);
  Instance sq;  // a square fills its own instance cell: g = -1, p_del = 1
  sq.shape = 1;
  sq.x = 40;
  sq.y = 40;
  sq.scale = 20;
  ref.instances.push_back(sq);
  const MeanAbsDifference black_objective(guide, shapes);
  CellHeuristicProposer black(o, black_objective, static_cast<int>(shapes.size()), 1);
  black.prepare(ref, 0.0, nullptr);
  EXPECT_DOUBLE_EQ(black.cells().instance[0], -1.0);
  Pattern out = ref;
  for (int k = 0; k < 20; ++k) {
    out = proposed(black, ref, 0, k);
    EXPECT_TRUE(out.instances.empty());
  }
  // Grey guide: the covered cell has g = 0.5 - 1 = -0.5, above lambda_del = -0.6 (kept) and below lambda_rec
  // (shrunk). lambda_cre = 0.99 keeps the empty lattice cells (g = 0.5) from creating.
  Image grey(128, 128, 1, 0.5f);
  o.lambda_del = -0.6;
  o.lambda_cre = 0.99;
  const MeanAbsDifference half_objective(grey, shapes);
  CellHeuristicProposer half(o, half_objective, static_cast<int>(shapes.size()), 1);
  half.prepare(ref, 0.0, nullptr);
  for (int k = 0; k < 20; ++k) {
    out = proposed(half, ref, 0, k);
    ASSERT_EQ(out.instances.size(), 1u);
    EXPECT_LE(out.instances[0].scale, sq.scale);
  }
  // White guide: a circle leaves its cell's corners dark, so g > lambda_inc and it grows.
  Image white(128, 128, 1, 1.0f);
  Pattern ref2 = empty_frame(128, 128);
  Instance c = sq;
  c.shape = 2;
  ref2.instances.push_back(c);
  o.max_instances = 1;  // the white lattice cells would create: the cap stops them
  const MeanAbsDifference grow_objective(white, shapes);
  CellHeuristicProposer grow(o, grow_objective, static_cast<int>(shapes.size()), 1);
  grow.prepare(ref2, 0.0, nullptr);
  EXPECT_GT(grow.cells().instance[0], o.lambda_inc);
  for (int k = 0; k < 20; ++k) {
    out = proposed(grow, ref2, 0, k);
    ASSERT_EQ(out.instances.size(), 1u);
    EXPECT_GE(out.instances[0].scale, c.scale);
  }
}

TEST(CellHeuristic, HeuristicsAreComputedOncePerReference) {
  // Proposals for one reference depend only on (seed, iteration, candidate): re-proposing gives the same candidate.
  const Image guide = soft_guide(96, 96);
  const ShapeSet shapes = test::builtin_shapes();
  CellHeuristic strategy({});
  const Pattern ref = strategy.random_start(empty_frame(96, 96), 3, 9);
  const MeanAbsDifference p_objective(guide, shapes);
  CellHeuristicProposer p(strategy.options(), p_objective, static_cast<int>(shapes.size()), 9);
  p.prepare(ref, 0.0, nullptr);
  Pattern a = ref, b = ref;
  a = proposed(p, ref, 4, 2);
  b = proposed(p, ref, 4, 2);
  EXPECT_TRUE(same_pattern(a, b));
  b = proposed(p, ref, 5, 2);
  EXPECT_FALSE(same_pattern(a, b));
}

std::string option_error(const std::string& json) {
  try {
    CellHeuristic::Options::from_json(Json::parse(json), "config.json", "/strategy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CellHeuristic, OptionsAreValidatedWithTheFieldNamed) {
  EXPECT_EQ(
      option_error(R"({"lambda_del": 0.3})"),
      "config.json: /strategy/lambda_del = 0.3: must satisfy -1 < lambda_del <= lambda_rec <= 0 (lambda_rec = -0.05)");
  EXPECT_NE(option_error(R"({"lambda_del": -1})").find("/strategy/lambda_del = -1"), std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_rec": 0.1})").find("/strategy/lambda_rec = 0.1"), std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_inc": -0.1})").find("/strategy/lambda_inc = -0.1"), std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_inc": 0.5})").find("/strategy/lambda_inc = 0.5"), std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_cre": 1})").find("/strategy/lambda_cre = 1"), std::string::npos);
  EXPECT_NE(option_error(R"({"candidates": 0})").find("/strategy/candidates = 0"), std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_cre": "nan"})").find("/strategy/lambda_cre = \"nan\": must be a number"),
            std::string::npos);
  EXPECT_NE(option_error(R"({"lambda_creat": 0.3})").find("/strategy/lambda_creat: unknown key"), std::string::npos);
  EXPECT_NE(option_error(R"({"scale_min": 10, "scale_max": 5})").find("/strategy/scale_max"), std::string::npos);
  EXPECT_EQ(option_error(R"({"type": "cell_heuristic", "lambda_del": -1e-9, "lambda_rec": 0, "lambda_inc": 0,
                             "lambda_cre": 0.999})"),
            "");
}

TEST(Registry, MakesStrategiesByNameAndRejectsUnknownTypes) {
  auto s = make_strategy(Json::parse(R"({"type": "cell_heuristic", "candidates": 5})"), "c.json", "/strategy");
  EXPECT_EQ(s->name(), "cell_heuristic");
  EXPECT_EQ(s->candidates(), 5);
  EXPECT_EQ(make_strategy(Json::object(), "c.json", "/strategy")->name(), "local_search");  // the default
  EXPECT_EQ(make_strategy(Json::object(), "c.json", "/strategy")->candidates(), 128);
  try {
    make_strategy(Json::parse(R"({"type": "genetic"})"), "c.json", "/strategy");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("/strategy/type = \"genetic\": unknown strategy (expected one of: cell_heuristic, "
                                   "random_search, simulated_annealing, local_search, ceres_refine)"),
        std::string::npos);
  }
}

TEST(RunConfig, OverridesAndDefaults) {
  Json doc = Json::object();
  apply_override(doc, "strategy.lambda_cre=0.4");
  apply_override(doc, "stop.max_seconds=2");
  apply_override(doc, "guide.path=plan.png");
  apply_override(doc, "metadata.note=hello world");
  EXPECT_EQ(doc["strategy"]["lambda_cre"], 0.4);
  EXPECT_EQ(doc["guide"]["path"], "plan.png");
  EXPECT_EQ(doc["metadata"]["note"], "hello world");  // not JSON: taken as a string
  const RunConfig c = read_run_config(doc, "c.json", "/base");
  EXPECT_EQ(c.guide_path, "/base/plan.png");
  EXPECT_EQ(c.stop.max_seconds, 2.0);
  EXPECT_EQ(c.shapes.size(), 3u);
  EXPECT_THROW(apply_override(doc, "novalue"), InputError);
  EXPECT_THROW(apply_override(doc, "guide.path.x=1"), InputError);
  int w = 0, h = 0;
  default_render_size(1024, 768, 512, w, h);
  EXPECT_EQ(w, 512);
  EXPECT_EQ(h, 384);
  default_render_size(300, 200, 512, w, h);
  EXPECT_EQ(w, 300);
}

std::string config_error(const std::string& json) {
  try {
    read_run_config(Json::parse(json), "c.json", "/");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, ASeedBuiltInCodeIsReadLikeAParsedOne) {
  // Parsed text keeps 7 unsigned; a document built in code (the studio's) keeps it signed.
  const Json built = {{"seed", 7}}, parsed = Json::parse(R"({"seed": 7})");
  ASSERT_TRUE(built["seed"].is_number_integer() && !built["seed"].is_number_unsigned());
  EXPECT_EQ(read_run_config(built, "c.json", "/").seed, 7u);
  EXPECT_EQ(read_run_config(parsed, "c.json", "/").seed, 7u);
  EXPECT_NE(config_error(R"({"seed": -1})").find("/seed = -1"), std::string::npos);
  try {
    read_run_config(Json{{"seed", -1}}, "c.json", "/");
    ADD_FAILURE() << "a negative seed built in code was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/seed = -1"), std::string::npos) << e.what();
  }
}

TEST(RunConfig, BadValuesNameTheirField) {
  EXPECT_NE(config_error(R"({"sede": 1})").find("c.json: /sede: unknown key"), std::string::npos);
  EXPECT_NE(config_error(R"({"seed": "one"})").find("/seed"), std::string::npos);
  EXPECT_NE(config_error(R"({"stop": {"max_seconds": -1}})").find("/stop/max_seconds = -1"), std::string::npos);
  EXPECT_NE(config_error(R"({"stop": {"max_iterations": -5}})").find("/stop/max_iterations"), std::string::npos);
  EXPECT_NE(config_error(R"({"size": [0, 10]})").find("/size"), std::string::npos);
  EXPECT_NE(config_error(R"({"track": {"flush_every_s": 5}})").find("/track/flush_every_s"), std::string::npos);
  EXPECT_EQ(config_error(R"({"animation": {}, "metadata": {"anything": 1}})"), "");  // other commands' sections
}

}  // namespace
}  // namespace lp

namespace lp {
namespace {

// An objective with no difference image: counts lit pixels' absence, nothing else.
class NoResidualObjective final : public Objective {
 public:
  std::string name() const override { return "blind"; }
  int width() const override { return 8; }
  int height() const override { return 8; }
  std::unique_ptr<ObjectiveScratch> make_scratch() const override { return std::make_unique<ObjectiveScratch>(); }
  double evaluate(const Pattern& p, ObjectiveScratch&) const override { return 1.0 / (1.0 + p.instances.size()); }
  double lower_bound() const override { return 0.0; }
};

TEST(CheckObjective, AStrategyThatReadsRRefusesAnObjectiveWithoutOne) {
  const NoResidualObjective blind;
  const auto cells = make_strategy(Json::parse(R"({"type": "cell_heuristic"})"), "c.json", "/strategy");
  try {
    check_objective(*cells, blind, "c.json");
    FAIL() << "cell_heuristic accepted an objective without R";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "c.json: /objective/type = \"blind\": strategy cell_heuristic reads the difference image R, "
                 "which this objective does not have");
  }
  const auto annealing_cells = make_strategy(
      Json::parse(R"({"type": "simulated_annealing", "moves": "cell_heuristic"})"), "c.json", "/strategy");
  EXPECT_THROW(check_objective(*annealing_cells, blind, "c.json"), InputError);
  // Strategies that do not read R take it.
  for (const char* ok :
       {R"({"type": "random_search"})", R"({"type": "local_search"})", R"({"type": "simulated_annealing"})"})
    EXPECT_NO_THROW(check_objective(*make_strategy(Json::parse(ok), "c.json", "/strategy"), blind, "c.json")) << ok;
}

}  // namespace
}  // namespace lp
