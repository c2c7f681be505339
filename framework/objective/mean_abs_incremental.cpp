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

namespace {

// gain and loss of rows [y0, y1) from the count (mean_abs_state.h).
void rebuild_prefix_rows(MeanAbsState& st, const std::int32_t* weight, int width, int y0, int y1) {
  if (st.gain.empty()) return;
  const std::size_t stride = static_cast<std::size_t>(width) + 1;
  for (int y = y0; y < y1; ++y) {
    const std::int32_t* c = st.count.data() + static_cast<std::size_t>(y) * width;
    const std::int32_t* w = weight + static_cast<std::size_t>(y) * width;
    std::int32_t* g = st.gain.data() + static_cast<std::size_t>(y) * stride;
    std::int32_t* l = st.loss.data() + static_cast<std::size_t>(y) * stride;
    std::int32_t sg = 0, sl = 0;
    g[0] = l[0] = 0;
    for (int x = 0; x < width; ++x) {
      sg += c[x] == 0 ? w[x] : 0;
      sl += c[x] == 1 ? w[x] : 0;
      g[x + 1] = sg;
      l[x + 1] = sl;
    }
  }
}

// v added to p[0, n), four lanes at a time.
void add_to_range(std::int32_t* p, std::ptrdiff_t n, std::int32_t v) {
  if (v != 0 && n > 0) coverage::add_to_span(p, 0, static_cast<int>(n), v);
}

// The prefix sums after pixels' gain and loss values changed: an edit at x changes every sum
// right of it, so each row's edits (ascending x, as the change walk reports runs) add running
// totals to the segments between them, up to the row's end.
void apply_prefix_edits(MeanAbsState& st, int width, const std::vector<MeanAbsScratch::PrefixEdit>& edits) {
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width) + 1;
  for (std::size_t i = 0; i < edits.size();) {
    const int y = edits[i].y;
    std::int32_t* const g = st.gain.data() + y * stride;
    std::int32_t* const l = st.loss.data() + y * stride;
    std::int32_t rg = 0, rl = 0;
    std::ptrdiff_t from = edits[i].x + 1;
    for (; i < edits.size() && edits[i].y == y; ++i) {
      const std::ptrdiff_t to = edits[i].x + 1;
      add_to_range(g + from, to - from, rg);
      add_to_range(l + from, to - from, rl);
      rg += edits[i].gain;
      rl += edits[i].loss;
      from = to;
    }
    add_to_range(g + from, stride - from, rg);
    add_to_range(l + from, stride - from, rl);
  }
}

}  // namespace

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
  if (width_ <= kPrefixMaxWidth) {
    const std::size_t rows = static_cast<std::size_t>(width_ + 1) * height_;
    state->gain.assign(rows, 0);
    state->loss.assign(rows, 0);
    rebuild_prefix_rows(*state, weight_.data(), width_, 0, height_);
  }
  state->z = z_of(state->numerator);
  return state;
}

double MeanAbsDifference::evaluate_change(const ReferenceState& state, const Pattern& /*reference*/,
                                          const ChangeSet& change, ObjectiveScratch& scratch, Footprint* touched) const {
  const auto& st = static_cast<const MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  Footprint f;
  if (!st.gain.empty()) {
    std::int64_t delta = 0;
    const std::size_t stride = static_cast<std::size_t>(width_) + 1;
    auto by_prefix = [&](int y, int x0, int x1, int d) {  // d = +-1 here
      const std::int32_t* p = (d > 0 ? st.gain.data() : st.loss.data()) + static_cast<std::size_t>(y) * stride;
      delta += d * static_cast<std::int64_t>(p[x1] - p[x0]);
    };
    if (for_each_run_of_one_instance(st.cache, change, shapes_, width_, height_, s.raster, f, by_prefix)) {
      if (touched) *touched = f;
      return z_of(st.numerator + delta);
    }
  }
  coverage::FlipSum flips(width_);
  auto run = [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    flips.add(st.count.data() + row, weight_.data() + row, x0, x1, d);
  };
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
  const bool prefix = !st.gain.empty();
  s.prefix_edits.clear();
  for_each_run(s, change, split, f, [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    for (int x = x0; x < x1; ++x) {
      const std::size_t p = row + x;
      const std::int32_t before = st.count[p];
      const std::int32_t after = st.count[p] += d;
      if (prefix) {
        const std::int32_t w = weight_[p];
        const std::int32_t dg = ((after == 0) - (before == 0)) * w, dl = ((after == 1) - (before == 1)) * w;
        if (dg != 0 || dl != 0) s.prefix_edits.push_back({y, x, dg, dl});
      }
      if ((before > 0) == (after > 0)) continue;
      st.numerator += after > 0 ? weight_[p] : -weight_[p];
      st.tiles.sum[static_cast<std::size_t>(st.tiles.index(x, y))] += after > 0 ? -kGuideUnit : kGuideUnit;
    }
  });
  st.z = z_of(st.numerator);
  apply_prefix_edits(st, width_, s.prefix_edits);
  update_span_cache(st.cache, change, s);
}

}  // namespace lp
