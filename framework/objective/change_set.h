#pragma once
// A candidate described as a change of the reference pattern rather than as a whole pattern, so
// an objective can score it from the changed instances alone (objective.h).
//
// Applied in this order: each replaced instance takes its new value in place, the removed
// instances leave (the others keep their order), the added ones are appended. Indices refer to
// the reference before the change; each list ascends, and no index is both replaced and removed.
// Identities (Pattern::has_ids): a replacement keeps the replaced instance's id, additions get
// fresh ones counted up from the reference's next_instance_id, removals renumber nobody; the
// ids a change's instances carry are ignored.
#include <cstdint>
#include <utility>
#include <vector>

#include "framework/pattern/pattern.h"

namespace lp {

struct ChangeSet {
  std::vector<std::pair<std::int32_t, Instance>> replaced;  // (reference index, new value), ascending
  std::vector<std::int32_t> removed;                        // reference indices, ascending, distinct
  std::vector<Instance> added;

  void clear() {
    replaced.clear();
    removed.clear();
    added.clear();
  }
  bool empty() const { return replaced.empty() && removed.empty() && added.empty(); }
  // Instances to rasterize when the change is scored incrementally: old and new of each
  // replacement, each removal, each addition.
  std::size_t touched_instances() const { return 2 * replaced.size() + removed.size() + added.size(); }
};

// Whether to score `c` from its instances alone (evaluate_change) rather than by a whole
// evaluation: a change costs about one pass over the pixels of each instance it touches (old and
// new of a replacement), a whole evaluation one pass over every instance's, and the incremental
// bookkeeping grows faster than linearly in the change's size (100,000 additions took 19.7 s
// where a whole evaluation took 0.04 s). Both give the same value, so this only decides speed.
inline bool score_change_incrementally(const ChangeSet& c, std::size_t reference_size) {
  return 2 * c.touched_instances() <= reference_size + 16;
}

// `reference` with `change` applied, into `out` (which may hold a stale pattern: its capacity is
// reused). Throws std::invalid_argument on an index out of range, a list out of order, or an
// index both replaced and removed.
void apply_change(const Pattern& reference, const ChangeSet& change, Pattern& out);
// The same, in place.
void apply_change(Pattern& pattern, const ChangeSet& change);

// Whether two changes of one reference name a common instance (replaced or removed by both).
bool share_instances(const ChangeSet& a, const ChangeSet& b);

// Appends `b` to `a` (both changes of the same reference, sharing no instance): applying the
// result equals applying both, `b`'s additions after `a`'s.
void merge_changes(ChangeSet& a, const ChangeSet& b);

}  // namespace lp
