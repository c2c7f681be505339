// in_motion's batch of changes scored frame by frame (in_motion_objective.h): every change of the
// batch posed in frame k and scored against frame k's state before frame k + 1's, so one frame's
// state and posed reference stay in cache for the whole batch instead of T states taking turns
// for every change. Each change's frame values are summed in frame order, as evaluate_change()
// sums them, so each z is the same bits. On W1 it measured no faster than one change at a time
// (benchmarks/RESULTS.md): local_search's candidates move unrelated instances, so a frame's state
// is not reused between them; an objective whose batch shares more could still gain here.
#include <algorithm>

#include "framework/animate/in_motion_objective.h"
#include "framework/animate/in_motion_state.h"

namespace lp {

void InMotionObjective::evaluate_changes(const ReferenceState& state, const Pattern& reference,
                                         std::span<const ChangeSet> changes, ObjectiveScratch& scratch,
                                         std::span<double> z, std::span<Footprint> touched) const {
  if (!reference.has_ids) {  // scored whole, one by one (evaluate_change())
    Objective::evaluate_changes(state, reference, changes, scratch, z, touched);
    return;
  }
  const auto& st = static_cast<const in_motion_detail::InMotionState&>(state);
  in_motion_detail::InMotionScratch& s = in_motion_detail::in_motion_scratch(scratch);
  const std::size_t n = changes.size();
  if (s.batch_keys.size() < n) s.batch_keys.resize(n);
  if (s.batch_posed.size() < n) s.batch_posed.resize(n);
  s.batch_z.resize(n);
  s.batch_sum.assign(n, 0.0);
  s.batch_touched.resize(touched.empty() ? 0 : n);
  const bool adds = std::any_of(changes.begin(), changes.end(), [](const ChangeSet& c) { return !c.added.empty(); });
  const std::uint64_t first_new_id = adds ? next_instance_id(reference) : 0;
  for (std::size_t c = 0; c < n; ++c)
    in_motion_detail::change_keys(motion_, reference, changes[c], first_new_id, s.batch_keys[c]);
  std::fill(touched.begin(), touched.end(), Footprint{});
  const std::span<const ChangeSet> posed(s.batch_posed.data(), n);
  auto accumulate = [&] {
    for (std::size_t c = 0; c < n; ++c) s.batch_sum[c] += s.batch_z[c];
    for (std::size_t c = 0; c < touched.size(); ++c) touched[c].unite(s.batch_touched[c]);
  };
  for (std::size_t k = 0; k < times_.size(); ++k) {
    for (std::size_t c = 0; c < n; ++c) pose_change(changes[c], k, s.batch_posed[c], s.batch_keys[c]);
    base_->evaluate_changes(*st.frames[k], st.posed[k], posed, *s.base, s.batch_z, s.batch_touched);
    accumulate();
  }
  if (st.rest) {
    base_->evaluate_changes(*st.rest, reference, changes, *s.base, s.batch_z, s.batch_touched);
    for (std::size_t c = 0; c < touched.size(); ++c) touched[c].unite(s.batch_touched[c]);
    for (std::size_t c = 0; c < n; ++c) z[c] = blend(s.batch_sum[c], s.batch_z[c]);
    return;
  }
  for (std::size_t c = 0; c < n; ++c) z[c] = blend(s.batch_sum[c], 0.0);
}

}  // namespace lp
