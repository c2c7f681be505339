// The loop's accept step for several disjoint candidates (framework/optimize/stochastic_loop_accept.h):
// applied one after another they give what the merged change gives, bit for bit (pattern, ids,
// z, residual tiles and every later score), under mean_abs, density and in_motion; and the
// reference is rebuilt from the pattern after them and the instances they replaced or removed.
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/residual_tiles.h"
#include "framework/optimize/stochastic_loop_accept.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

// Up to 6 changes of one instance each (moved, replaced, removed, or one added), no instance in two.
std::vector<ChangeSet> disjoint_one_instance_changes(Stream& rng, const Pattern& p, int shapes) {
  std::vector<ChangeSet> out(1 + rng.below(6));
  std::set<std::int32_t> used;
  for (ChangeSet& c : out) {
    const auto n = static_cast<std::uint32_t>(p.instances.size());
    const std::uint32_t kind = rng.below(4);
    const auto i = n > 0 ? static_cast<std::int32_t>(rng.below(n)) : 0;
    if (kind == 0 || n == 0 || used.count(i)) {
      c.added.push_back(test::random_instance(rng, p.width, p.height, shapes));
      continue;
    }
    used.insert(i);
    if (kind == 1) {
      c.removed.push_back(i);
      continue;
    }
    Instance in =
        kind == 2 ? p.instances[static_cast<std::size_t>(i)] : test::random_instance(rng, p.width, p.height, shapes);
    in.x += rng.normal(0, 3);
    c.replaced.emplace_back(i, in);
  }
  return out;
}

std::unique_ptr<Objective> accept_test_objective(int which, const Image& guide, const ShapeSet& shapes,
                                                 std::uint64_t seed) {
  if (which == 0) return std::make_unique<MeanAbsDifference>(guide, shapes);
  if (which == 1) return std::make_unique<DensityObjective>(guide, shapes, 1.5);
  const AnimationOptions m = test::lively_motion(seed);
  return std::make_unique<InMotionObjective>(std::make_unique<MeanAbsDifference>(guide, shapes), guide_groups(guide, m),
                                             m, 24, in_motion_times(3, 24, InMotionObjective::Sampling::Even, seed));
}

TEST(LoopAccept, ChangesAppliedInTurnEqualTheMergedChangeUnderEveryObjective) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int compared = 0, refused = 0;
  for (std::uint64_t seq = 0; seq < 300; ++seq) {
    const int w = 41 + static_cast<int>(seq % 5) * 11, h = 33 + static_cast<int>(seq % 3) * 13;
    const Image guide = test::random_guide(w, h, seq);
    const auto obj = accept_test_objective(static_cast<int>(seq % 3), guide, shapes, seq);
    Stream rng(seq, 3, 0, Purpose::Test);
    const Pattern ref = test::random_pattern_with_ids(rng, w, h, ns);
    const std::vector<ChangeSet> changes = disjoint_one_instance_changes(rng, ref, ns);
    std::vector<const ChangeSet*> taken;
    for (const auto& c : changes) taken.push_back(&c);
    if (!can_apply_in_turn(ref, taken)) {
      ++refused;
      continue;
    }
    ChangeSet merged = changes[0];
    for (std::size_t t = 1; t < changes.size(); ++t) merge_changes(merged, changes[t]);
    const auto scratch = obj->make_scratch();
    auto merged_state = obj->make_reference(ref, *scratch), turn_state = obj->make_reference(ref, *scratch);
    Pattern merged_pattern = ref, turn_pattern = ref;
    obj->apply_change(*merged_state, merged_pattern, merged, *scratch);
    apply_change(merged_pattern, merged);
    ChangeSet remapped;
    apply_in_turn(*obj, *turn_state, turn_pattern, taken, *scratch, remapped);
    ASSERT_EQ(turn_pattern.instances, merged_pattern.instances) << "sequence " << seq;
    // The reference again from the pattern after and the instances the changes replaced or removed.
    TakenInstances saved;
    save_taken(ref, taken, saved);
    Pattern rebuilt;
    rebuild_reference(turn_pattern, saved, rebuilt);
    ASSERT_EQ(rebuilt.instances, ref.instances) << "sequence " << seq;
    ASSERT_EQ(turn_state->z, merged_state->z) << "sequence " << seq;
    if (const ResidualTiles* t = obj->residual_tiles(*turn_state)) {
      EXPECT_EQ(t->sum, obj->residual_tiles(*merged_state)->sum) << "sequence " << seq;
    }
    for (int k = 0; k < 5; ++k) {
      const ChangeSet next = test::random_change(rng, turn_pattern, ns);
      EXPECT_EQ(obj->evaluate_change(*turn_state, turn_pattern, next, *scratch),
                obj->evaluate_change(*merged_state, merged_pattern, next, *scratch))
          << "sequence " << seq << " change " << k;
    }
    ++compared;
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(refused, 0);  // some remove the highest id
}

TEST(LoopAccept, NotInTurnWithoutIdsOrWhenTheHighestIdLeaves) {
  Pattern p;
  p.width = p.height = 20;
  p.has_ids = true;
  for (std::uint64_t id : {4, 9, 2}) p.instances.push_back(Instance{.id = id});
  ChangeSet remove_top, remove_other, add;
  remove_top.removed = {1};
  remove_other.removed = {0};
  add.added.push_back(Instance{});
  const std::vector<const ChangeSet*> ok = {&remove_other, &add}, top = {&add, &remove_top};
  EXPECT_TRUE(can_apply_in_turn(p, ok));
  EXPECT_FALSE(can_apply_in_turn(p, top));
  p.has_ids = false;
  EXPECT_FALSE(can_apply_in_turn(p, ok));
}

}  // namespace
}  // namespace lp
