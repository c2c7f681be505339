// The stochastic loop's deciding steps alone (framework/optimize/loop_steps.h), on hand-made
// candidates.
#include <gtest/gtest.h>

#include "framework/optimize/loop_steps.h"

namespace lp {
namespace {

TEST(LoopSteps, TheBestIsTheLowestZAndTiesGoToTheLowerIndex) {
  const Choice c = choose_best({0.5, 0.2, 0.7, 0.2});
  EXPECT_EQ(c.pick, 1);
  EXPECT_EQ(c.z_max, 0.7);
  EXPECT_EQ(choose_best({0.3}).pick, 0);
}

// Five candidates against a reference at z 0.5: 0 replaces instance 0 at the top left, 1 adds
// one at the top right, 2 replaces instance 0 elsewhere (shares it with 0), 3 meets 0's
// footprint, 4 does not improve.
CandidateSlots five() {
  CandidateSlots c(5);
  c.z = {0.40, 0.42, 0.41, 0.43, 0.55};
  c.changes[0].replaced.emplace_back(0, Instance{});
  c.changes[1].added.push_back(Instance{});
  c.changes[2].replaced.emplace_back(0, Instance{});
  c.changes[3].replaced.emplace_back(3, Instance{});
  c.changes[4].replaced.emplace_back(4, Instance{});
  c.touched[0] = {0, 0, 10, 10};
  c.touched[1] = {50, 0, 60, 10};
  c.touched[2] = {20, 40, 30, 50};
  c.touched[3] = {5, 5, 15, 15};
  c.touched[4] = {80, 80, 90, 90};
  return c;
}

TEST(LoopSteps, DisjointImprovementsSkipSharedInstancesMeetingFootprintsAndNonImprovers) {
  const CandidateSlots c = five();
  EXPECT_EQ(disjoint_improvements(c, 0, 0.5, 10, 0), (std::vector<int>{0, 1}));
  // Against a reference at 0.415 only candidates below it count: 0 alone beside... 0.41 (2) shares.
  EXPECT_EQ(disjoint_improvements(c, 0, 0.415, 10, 0), (std::vector<int>{0}));
}

TEST(LoopSteps, DisjointImprovementsKeepTheInstanceCap) {
  CandidateSlots c = five();
  EXPECT_EQ(disjoint_improvements(c, 0, 0.5, 10, 10), (std::vector<int>{0}));  // 1 would make 11
  EXPECT_EQ(disjoint_improvements(c, 0, 0.5, 10, 11), (std::vector<int>{0, 1}));
  c.whole[1] = 1;  // evaluated whole: its footprint is the frame, never accepted beside another
  EXPECT_EQ(disjoint_improvements(c, 0, 0.5, 10, 0), (std::vector<int>{0}));
}

}  // namespace
}  // namespace lp
