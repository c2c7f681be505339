// The paper's claim at the paper's budget (issue 26, item 6): cell_heuristic with its default λ
// ends 300 iterations below random_search, at equal evaluations (both K = 12), on a grey ramp
// under the default objective. The bundled guides' figures are in benchmarks/RESULTS.md
// (scripts/lambda_whole_run.sh); this is their small, fast stand-in, which fails with the λ the
// experiment ranked last (checked below, so the test can tell good λ from bad).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "framework/objective/density.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "strategies/random_search/random_search.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

constexpr std::int64_t kPaperIterations = 300;

// 0 at the left to 1 at the right, the bundled ramp's kind at a third of its size.
Image claim_ramp(int w, int h) {
  Image g(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at(x, y) = static_cast<float>(x) / static_cast<float>(w - 1);
  return g;
}

double z_after_paper_budget(Strategy& strategy, std::uint64_t seed) {
  const Image guide = claim_ramp(171, 64);
  const ShapeSet shapes = test::builtin_shapes();
  DensityObjective objective(guide, shapes, DensityObjective::Options{});
  Pattern p = test::empty_frame(guide.width, guide.height);
  Budget b;
  b.max_iterations = kPaperIterations;
  test::RunLog log;
  return strategy.run(Problem{objective, guide, shapes, seed}, p, b, {&log}).z_final;
}

// The bundled guides' shape scales and lattice at the ramp's third of their size.
template <class O>
O at_claim_scale(O o) {
  o.scale_min = 8.0 / 3, o.scale_max = 40.0 / 3;
  return o;
}

const std::uint64_t kClaimSeeds[] = {1, 2};

std::vector<double> heuristic_z(CellHeuristicOptions o) {
  o = at_claim_scale(o);
  o.cell_size = 11;
  std::vector<double> z;
  for (std::uint64_t seed : kClaimSeeds) {
    CellHeuristic s(o);
    z.push_back(z_after_paper_budget(s, seed));
  }
  return z;
}

const std::vector<double>& random_z() {
  static const std::vector<double> z = [] {
    std::vector<double> out;
    for (std::uint64_t seed : kClaimSeeds) {
      RandomSearch s(at_claim_scale(RandomSearchOptions{}));
      out.push_back(z_after_paper_budget(s, seed));
    }
    return out;
  }();
  return z;
}

// Measured: the default λ 0.087-0.089 against random_search's 0.144-0.152; the last λ 0.170-0.187.
TEST(CellHeuristicClaim, DefaultLambdasBeatRandomSearchAtThePapersBudgetOnAGreyRamp) {
  ASSERT_EQ(CellHeuristicOptions{}.candidates, RandomSearchOptions{}.candidates);  // equal evaluations
  const std::vector<double> mine = heuristic_z(CellHeuristicOptions{});
  for (std::size_t i = 0; i < mine.size(); ++i) EXPECT_LT(mine[i], random_z()[i]) << "seed " << kClaimSeeds[i];
}

TEST(CellHeuristicClaim, TheExperimentsLastLambdasDoNot) {
  CellHeuristicOptions worst;
  worst.lambda_cre = 0.5, worst.lambda_inc = 0.05, worst.lambda_rec = -0.05, worst.lambda_del = -0.5;
  const std::vector<double> bad = heuristic_z(worst);
  for (std::size_t i = 0; i < bad.size(); ++i) EXPECT_GT(bad[i], random_z()[i]) << "seed " << kClaimSeeds[i];
}

}  // namespace
}  // namespace lp
