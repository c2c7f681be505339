#pragma once
// The differential check of in_motion's tests: a random pattern with ids of up to 13 instances,
// then `steps` random changes, each scored incrementally against full evaluation and applied
// with probability 0.6 (GoogleTest assertions; the caller checks HasFatalFailure()). At the end
// the kept state's z is a fresh reference's, and `same_state`, if given, compares the rest.
#include <gtest/gtest.h>

#include <functional>

#include "framework/objective/objective.h"
#include "tests/support/random_change.h"

namespace lp::test {

inline void expect_random_changes_equal_full_evaluation(
    const Objective& obj, int w, int h, int shapes, Stream& rng, int steps, std::uint64_t seq,
    const std::function<void(const ReferenceState& kept, const ReferenceState& fresh)>& same_state = {}) {
  Pattern ref = random_pattern_with_ids(rng, w, h, shapes);
  const auto scratch = obj.make_scratch();
  auto state = obj.make_reference(ref, *scratch);
  ASSERT_EQ(state->z, obj.evaluate(ref, *scratch));
  for (int step = 0; step < steps; ++step) {
    const ChangeSet c = random_change(rng, ref, shapes);
    Pattern changed;
    apply_change(ref, c, changed);
    const double full = obj.evaluate(changed, *scratch);
    ASSERT_EQ(obj.evaluate_change(*state, ref, c, *scratch), full) << "sequence " << seq << " step " << step;
    if (rng.uniform() < 0.6) {
      obj.apply_change(*state, ref, c, *scratch);
      ref = changed;
      ASSERT_EQ(state->z, full) << "sequence " << seq << " step " << step;
    }
  }
  const auto fresh = obj.make_reference(ref, *scratch);
  EXPECT_EQ(fresh->z, state->z) << "sequence " << seq;
  if (same_state) same_state(*state, *fresh);
}

}  // namespace lp::test
