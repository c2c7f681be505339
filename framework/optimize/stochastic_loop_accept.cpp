#include "framework/optimize/stochastic_loop_accept.h"

#include <algorithm>
#include <vector>

namespace lp {

bool can_apply_in_turn(const Pattern& reference, std::span<const ChangeSet* const> changes) {
  if (!reference.has_ids || reference.instances.empty()) return false;
  const auto top = std::max_element(reference.instances.begin(), reference.instances.end(),
                                    [](const Instance& a, const Instance& b) { return a.id < b.id; });
  const auto top_index = static_cast<std::int32_t>(top - reference.instances.begin());
  return std::none_of(changes.begin(), changes.end(), [&](const ChangeSet* c) {
    return std::binary_search(c->removed.begin(), c->removed.end(), top_index);
  });
}

void apply_in_turn(const Objective& objective, ReferenceState& state, Pattern& pattern,
                   std::span<const ChangeSet* const> changes, ObjectiveScratch& scratch, ChangeSet& remapped) {
  std::vector<std::int32_t> gone;  // reference indices removed so far, ascending
  const auto moved = [&](std::int32_t i) {
    return i - static_cast<std::int32_t>(std::lower_bound(gone.begin(), gone.end(), i) - gone.begin());
  };
  for (const ChangeSet* c : changes) {
    remapped.replaced = c->replaced;
    for (auto& r : remapped.replaced) r.first = moved(r.first);
    remapped.removed = c->removed;
    for (auto& i : remapped.removed) i = moved(i);
    remapped.added = c->added;
    objective.apply_change(state, pattern, remapped, scratch);
    apply_change(pattern, remapped);
    for (std::int32_t i : c->removed) gone.insert(std::lower_bound(gone.begin(), gone.end(), i), i);
  }
}

}  // namespace lp
