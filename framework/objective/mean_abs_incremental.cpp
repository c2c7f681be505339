// mean_abs's reference state and change scoring (mean_abs_difference.h explains the sums; the
// runs a change alters come from one_instance_runs.h or change_runs.h).
#include <algorithm>
#include <cstdint>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"
#include "framework/objective/one_instance_runs.h"

namespace lp {

std::unique_ptr<ReferenceState> MeanAbsDifference::make_reference(const Pattern& reference, ObjectiveScratch& scratch) const {
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  auto state = std::make_unique<MeanAbsState>();
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  state->count.assign(n + coverage::kSpanPad, 0);
  state->cache.build(reference, shapes_, width_, height_, s.raster);
  for (const auto& spans : state->cache.spans)
    for (const auto& sp : spans) coverage::add_to_span(state->count.data() + static_cast<std::size_t>(sp.y) * width_, sp.x0, sp.x1, 1);
  state->tiles.reset(width_, height_, kResidualTile, kGuideUnit);
  std::int64_t covered = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * width_ + x;
      const bool on = state->count[p] > 0;
      if (on) covered += weight_[p];
      state->tiles.sum[static_cast<std::size_t>(state->tiles.index(x, y))] += guide_units_[p] - (on ? kGuideUnit : 0);
    }
  state->numerator = sum_guide_ + covered;
  state->z = z_of(state->numerator);
  return state;
}

double MeanAbsDifference::evaluate_change(const ReferenceState& state, const Pattern& /*reference*/,
                                          const ChangeSet& change, ObjectiveScratch& scratch, Footprint* touched) const {
  const auto& st = static_cast<const MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  coverage::FlipSum flips(width_);
  auto run = [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    flips.add(st.count.data() + row, weight_.data() + row, x0, x1, d);
  };
  Footprint f;
  if (!for_each_run_of_one_instance(st.cache, change, shapes_, width_, height_, s.raster, f, run)) {
    const std::size_t split = collect_change(st.cache, change, shapes_, width_, height_, s, f);
    for_each_run(s, change, split, f, run);
  }
  if (touched) *touched = f;
  return z_of(st.numerator + flips.value());
}

void MeanAbsDifference::apply_change(ReferenceState& state, const Pattern& /*reference*/, const ChangeSet& change,
                                     ObjectiveScratch& scratch) const {
  auto& st = static_cast<MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  Footprint f;
  const std::size_t split = collect_change(st.cache, change, shapes_, width_, height_, s, f);
  for_each_run(s, change, split, f, [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    for (int x = x0; x < x1; ++x) {
      const std::size_t p = row + x;
      const bool before = st.count[p] > 0;
      st.count[p] += d;
      const bool after = st.count[p] > 0;
      if (before == after) continue;
      st.numerator += after ? weight_[p] : -weight_[p];
      st.tiles.sum[static_cast<std::size_t>(st.tiles.index(x, y))] += after ? -kGuideUnit : kGuideUnit;
    }
  });
  st.z = z_of(st.numerator);
  update_span_cache(st.cache, change, s);
}

}  // namespace lp
