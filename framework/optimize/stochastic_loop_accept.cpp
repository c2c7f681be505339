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

namespace {

// The changes in turn, each with its indices moved down past the removals of those applied before
// it; `take(remapped)` applies it (returning true) or declines it.
template <class Take>
std::size_t in_turn(std::span<const ChangeSet* const> changes, ChangeSet& remapped, Take take) {
  std::vector<std::int32_t> gone;  // reference indices removed so far, ascending
  const auto moved = [&](std::int32_t i) {
    return i - static_cast<std::int32_t>(std::lower_bound(gone.begin(), gone.end(), i) - gone.begin());
  };
  std::size_t applied = 0;
  for (const ChangeSet* c : changes) {
    remapped.replaced = c->replaced;
    for (auto& r : remapped.replaced) r.first = moved(r.first);
    remapped.removed = c->removed;
    for (auto& i : remapped.removed) i = moved(i);
    remapped.added = c->added;
    if (!take(remapped)) continue;
    ++applied;
    for (std::int32_t i : c->removed) gone.insert(std::lower_bound(gone.begin(), gone.end(), i), i);
  }
  return applied;
}

}  // namespace

void apply_in_turn(const Objective& objective, ReferenceState& state, Pattern& pattern,
                   std::span<const ChangeSet* const> changes, ObjectiveScratch& scratch, ChangeSet& remapped) {
  in_turn(changes, remapped, [&](const ChangeSet& c) {
    objective.apply_change(state, pattern, c, scratch);
    apply_change(pattern, c);
    return true;
  });
}

std::size_t apply_improving_in_turn(const Objective& objective, ReferenceState& state, Pattern& pattern,
                                    std::span<const ChangeSet* const> changes, ObjectiveScratch& scratch,
                                    ChangeSet& remapped) {
  bool first = true;
  return in_turn(changes, remapped, [&](const ChangeSet& c) {
    if (!first && !(objective.evaluate_change(state, pattern, c, scratch) < state.z)) return false;
    first = false;
    objective.apply_change(state, pattern, c, scratch);
    apply_change(pattern, c);
    return true;
  });
}

void save_taken(const Pattern& reference, std::span<const ChangeSet* const> changes, TakenInstances& out) {
  out.old.clear();
  out.size = reference.instances.size();
  for (const ChangeSet* c : changes) {
    for (const auto& r : c->replaced)
      out.old.push_back({r.first, false, reference.instances[static_cast<std::size_t>(r.first)]});
    for (std::int32_t i : c->removed) out.old.push_back({i, true, reference.instances[static_cast<std::size_t>(i)]});
  }
  std::sort(out.old.begin(), out.old.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
}

void rebuild_reference(const Pattern& after, const TakenInstances& taken, Pattern& out) {
  out.width = after.width;
  out.height = after.height;
  out.has_ids = after.has_ids;
  out.shapes = after.shapes;
  out.groups = after.groups;
  out.instances.clear();
  out.instances.reserve(taken.size);
  std::size_t kept = 0, o = 0;  // the next kept instance of `after`, the next saved one
  for (std::size_t i = 0; i < taken.size; ++i) {
    if (o < taken.old.size() && static_cast<std::size_t>(taken.old[o].index) == i) {
      out.instances.push_back(taken.old[o].instance);
      kept += taken.old[o++].removed ? 0 : 1;  // a replaced instance holds its place in `after`
      continue;
    }
    out.instances.push_back(after.instances[kept++]);
  }
}

}  // namespace lp
