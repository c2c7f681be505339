#pragma once
// Random instances and change sets for the differential tests of incremental scoring.
#include "framework/core/rng.h"
#include "framework/objective/change_set.h"
#include "framework/pattern/pattern.h"

namespace lp::test {

// Instances anywhere from well inside to well outside the frame, large and tiny, tilted or flat.
Instance random_instance(Stream& rng, int w, int h, int shapes);

// Up to 13 random instances on a w x h frame with ids 0, 5, 10, ... (has_ids).
Pattern random_pattern_with_ids(Stream& rng, int w, int h, int shapes);

// A random change of `p`: replacements, removals (sometimes all, sometimes the last one) and
// additions, with the lists ascending and disjoint as ChangeSet asks.
ChangeSet random_change(Stream& rng, const Pattern& p, int shapes);

}  // namespace lp::test
