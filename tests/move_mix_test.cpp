// local_search's adaptive move mix (move_mix.h): the shares it sets from hand-computed gains, the
// fixed mix never moving, and the proposer drawing the kinds its observed z paid for where the
// objective blurs, and not where pixels are scored unblurred (those runs keep their bits).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/local_search/local_search.h"
#include "strategies/local_search/move_mix.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

constexpr std::array<double, kMixKinds> kEqual = {1, 1, 1, 1, 1, 1, 1};

std::array<double, kMixKinds> shares(const MoveMix& m) {
  std::array<double, kMixKinds> out{};
  double before = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (m.cdf()[i] - before) / m.cdf().back(), before = m.cdf()[i];
  return out;
}

TEST(MoveMix, SharesFollowTheMeanGainPerProposalWithAFloor) {
  MoveMix m(kEqual, {.adaptive = true, .period = 2, .floor = 0.25});
  // Two iterations of 7 proposals each, one per kind: kind 2 gains 3 twice, kind 5 gains 1 once.
  for (int it = 0; it < 2; ++it)
    for (int k = 0; k < kMixKinds; ++k) m.record(k, k == 2 ? 3.0 : k == 5 && it == 0 ? 1.0 : 0.0);
  m.end_iteration(0);
  EXPECT_EQ(shares(m)[2], 1.0 / 7);  // not yet: the window is 2 iterations
  m.end_iteration(1);
  // Mean gain 7 / 14 = 0.5; kind 2: 3 per proposal (w 0.25 + 6), kind 5: 0.5 (0.25 + 1), others 0.25.
  const double total = 5 * 0.25 + 6.25 + 1.25;
  const auto s = shares(m);
  EXPECT_NEAR(s[2], 6.25 / total, 1e-12);
  EXPECT_NEAR(s[5], 1.25 / total, 1e-12);
  EXPECT_NEAR(s[0], 0.25 / total, 1e-12);
  // A window with no gain at all leaves the shares as they were; the next one starts afresh.
  for (int it = 2; it < 4; ++it) m.end_iteration(it);
  EXPECT_NEAR(shares(m)[2], 6.25 / total, 1e-12);
  for (int k = 0; k < kMixKinds; ++k) m.record(k, k == 0 ? 1.0 : 0.0);
  m.end_iteration(5);
  EXPECT_NEAR(shares(m)[0], (0.25 + 7) / (6 * 0.25 + 7.25), 1e-12);
}

TEST(MoveMix, AFixedMixKeepsTheWeights) {
  MoveMix m({3, 1, 2, 1, 0.5, 2, 0.5}, {.adaptive = false, .period = 1, .floor = 0.25});
  for (int k = 0; k < kMixKinds; ++k) m.record(k, k == 4 ? 1.0 : 0.0);
  m.end_iteration(0);
  EXPECT_EQ(shares(m)[0], 0.3);
  EXPECT_EQ(m.cdf().back(), 10.0);
}

// How many of `k` candidates of `iteration` draw `kind`.
int drawn(const LocalMoveProposer& p, std::int64_t iteration, int k, MoveKind kind) {
  int n = 0;
  for (int c = 0; c < k; ++c) n += p.kind_of(iteration, c) == kind;
  return n;
}

// One window of the default mix in which only rotations lower z; then the share of rotations drawn.
double rotations_after_a_window(const Objective& objective, const LocalSearch::Options& o) {
  LocalMoveProposer p(o, objective, 3, 7);
  constexpr int kCandidates = 512;
  const std::int64_t window = MoveMix::Settings{}.period;
  std::vector<double> z(kCandidates);
  for (std::int64_t it = 0; it < window; ++it) {
    for (int c = 0; c < kCandidates; ++c)
      z[static_cast<std::size_t>(c)] = p.kind_of(it, c) == MoveKind::Rotate ? 0.5 : 1.5;
    p.observe(it, z, 1.0);
  }
  return drawn(p, window, kCandidates, MoveKind::Rotate) / double{kCandidates};
}

TEST(MoveMix, TheProposerDrawsWhatPaidWhereTheObjectiveBlurs) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const DensityObjective density(guide, test::builtin_shapes(), 3.0);
  const MeanAbsDifference mean_abs(guide, test::builtin_shapes());
  LocalSearch::Options o;  // rotate: weight 1 of 10
  // Rotations gain 0.5 each, about 1 in 10 proposals: 0.1 + ~10 against 9 x 0.1 (~0.92).
  EXPECT_GT(rotations_after_a_window(density, o), 0.85);
  EXPECT_LT(rotations_after_a_window(mean_abs, o), 0.2);  // scored unblurred: the weights' 0.1
  o.mix = LocalSearch::Options::Mix::Fixed;
  EXPECT_LT(rotations_after_a_window(density, o), 0.2);
}

// observe() reads the kinds propose() recorded in the iteration begin_iteration() opened, else
// draws them again: the mix it learns is the same either way, kind for kind.
TEST(MoveMix, KindsKeptFromTheProposalsAreTheKindsDrawnAgain) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const DensityObjective density(guide, test::builtin_shapes(), 3.0);
  LocalSearch::Options o;
  LocalMoveProposer proposed(o, density, 3, 7), drawn_again(o, density, 3, 7);
  Pattern p = test::empty_frame(96, 80);
  Instance in;
  in.x = 40, in.y = 30, in.scale = 6;
  p.instances.assign(20, in);
  proposed.prepare(p, 1.0, nullptr);
  drawn_again.prepare(p, 1.0, nullptr);
  constexpr int kCandidates = 64;
  std::vector<double> z(kCandidates);
  const std::int64_t windows = 3 * MoveMix::Settings{}.period;
  for (std::int64_t it = 0; it < windows; ++it) {
    proposed.begin_iteration(p, it, kCandidates);
    for (int c = 0; c < kCandidates; ++c) {
      ChangeSet change;
      proposed.propose(p, it, c, change);
      // Gains that favour a kind which changes over the windows, so the mix moves.
      const MoveKind kind = drawn_again.kind_of(it, c);
      ASSERT_EQ(proposed.kind_of(it, c), kind);
      z[static_cast<std::size_t>(c)] = static_cast<int>(kind) == 2 + it / MoveMix::Settings{}.period ? 0.5 : 1.5;
    }
    proposed.observe(it, z, 1.0);
    drawn_again.observe(it, z, 1.0);
  }
  for (int kind = 0; kind < kMoveKinds; ++kind)
    EXPECT_EQ(drawn(proposed, windows, 512, static_cast<MoveKind>(kind)),
              drawn(drawn_again, windows, 512, static_cast<MoveKind>(kind)));
  EXPECT_GT(drawn(proposed, windows, 512, MoveKind::Tilt), 512 / 2);  // the last window's kind (4) paid
}

}  // namespace
}  // namespace lp
