// local_search's split (the scale move's share "split", where the objective blurs): one instance
// becomes two of half its area, 0.7 x its scale apart, the light's centre kept; never where pixels
// are scored unblurred (those runs keep their bits), never past the cap or below scale_min.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/local_search/local_search.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

LocalSearch::Options scale_moves_only(double split) {
  LocalSearch::Options o;
  o.moves.w = {0, 0, 0, 0, 0, 1, 0};
  o.mix = LocalSearch::Options::Mix::Fixed;
  o.split = split;
  return o;
}

Pattern one_instance(double scale) {
  Pattern p = test::empty_frame(96, 80);
  Instance in;
  in.x = 48, in.y = 40, in.scale = scale;
  p.instances.push_back(in);
  return p;
}

TEST(LocalSearchSplit, OneInstanceBecomesTwoOfHalfItsAreaAboutItsCentre) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const DensityObjective density(guide, test::builtin_shapes(), 3.0);
  const LocalSearch::Options o = scale_moves_only(1.0);
  LocalMoveProposer p(o, density, 3, 7);
  const Pattern ref = one_instance(10.0);
  for (int k = 0; k < 20; ++k) {
    ChangeSet c;
    p.propose(ref, 0, k, c);
    ASSERT_EQ(c.added.size(), 1u);
    ASSERT_EQ(c.replaced.size(), 1u);
    const Instance& a = c.replaced[0].second;
    const Instance& b = c.added[0];
    EXPECT_NEAR(a.scale * a.scale + b.scale * b.scale, 100.0, 1e-9);
    EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 7.0, 1e-9);
    EXPECT_NEAR((a.x + b.x) / 2, 48.0, 1e-9);
    EXPECT_NEAR((a.y + b.y) / 2, 40.0, 1e-9);
  }
  // Half the area below scale_min (3 where density blurs): a plain scale move.
  ChangeSet small;
  p.propose(one_instance(4.0), 0, 0, small);
  EXPECT_TRUE(small.added.empty());
}

TEST(LocalSearchSplit, NeverWherePixelsAreScoredUnblurredOrWithSplitZero) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const MeanAbsDifference mean_abs(guide, test::builtin_shapes());
  const DensityObjective density(guide, test::builtin_shapes(), 3.0);
  const LocalSearch::Options one = scale_moves_only(1.0), none = scale_moves_only(0.0);
  LocalMoveProposer unblurred(one, mean_abs, 3, 7), off(none, density, 3, 7);
  for (int k = 0; k < 20; ++k) {
    ChangeSet a, b;
    unblurred.propose(one_instance(10.0), 0, k, a);
    off.propose(one_instance(10.0), 0, k, b);
    EXPECT_TRUE(a.added.empty());
    EXPECT_TRUE(b.added.empty());
  }
}

}  // namespace
}  // namespace lp
