#pragma once
// The loop's accept step for several disjoint candidates at once (stochastic_loop.cpp,
// LoopSettings::accept_disjoint): applied one after another, each a small change the objective
// moves its state by cheaply, rather than merged into one large change, which costs the
// superlinear bookkeeping of a many-instance change or, past half the instances, a new reference
// (under in_motion T of each). The result is the merged change's, bit for bit: the same pattern
// and ids, and a state that scores exactly (objective.h), so every later value is the same.
#include <span>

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

}  // namespace lp
