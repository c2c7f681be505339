#pragma once
// The loop's accept step for several disjoint candidates at once (stochastic_loop.cpp,
// LoopSettings::accept_disjoint): applied one after another, each a small change the objective
// moves its state by cheaply, rather than merged into one large change, which costs the
// superlinear bookkeeping of a many-instance change or, past half the instances, a new reference
// (under in_motion T of each). The result is the merged change's, bit for bit: the same pattern
// and ids, and a state that scores exactly (objective.h), so every later value is the same.
#include <cstdint>
#include <span>
#include <vector>

#include "framework/objective/objective.h"

namespace lp {

// Whether `changes` (changes of `reference` sharing no instance, in the order taken) applied one
// after another give the pattern merge_changes() of them gives. Not without ids (an objective that
// keys its state by index, as in_motion does then, would rebuild it per change) nor when one removes
// the instance with the highest id: a later addition would get a lower fresh id than merged.
bool can_apply_in_turn(const Pattern& reference, std::span<const ChangeSet* const> changes);

// Applies `changes` in turn to `state` and to `pattern`, which it records: each change's indices
// moved down past the earlier changes' removals. `remapped` is working memory.
void apply_in_turn(const Objective& objective, ReferenceState& state, Pattern& pattern,
                   std::span<const ChangeSet* const> changes, ObjectiveScratch& scratch, ChangeSet& remapped);

// apply_in_turn() where changes' gains need not add (Objective::disjoint_changes_add() false): the
// first change, which lowers z, as it is; each later one scored again against the state the earlier
// ones left and applied only if it still lowers z, so z falls at every step and every value is
// exact. Returns how many were applied.
std::size_t apply_improving_in_turn(const Objective& objective, ReferenceState& state, Pattern& pattern,
                                    std::span<const ChangeSet* const> changes, ObjectiveScratch& scratch,
                                    ChangeSet& remapped);

// The instances `changes` replace or remove, as the reference held them: what the pattern after
// apply_in_turn() needs to become the reference again, a few instances rather than a copy of all.
struct TakenInstances {
  struct Old {
    std::int32_t index;
    bool removed;
    Instance instance;
  };
  std::vector<Old> old;  // ascending index
  std::size_t size = 0;  // the reference's instances
};
void save_taken(const Pattern& reference, std::span<const ChangeSet* const> changes, TakenInstances& out);
// The reference's instances again, from the pattern after apply_in_turn() of the saved changes:
// its kept instances keep their order, and the additions follow them.
void rebuild_reference(const Pattern& after, const TakenInstances& taken, Pattern& out);

}  // namespace lp
