// mean_abs's reference state and change scoring (mean_abs_difference.h explains the sums; the
// runs a change alters come from change_runs.h).
#include <cstdint>
#include <stdexcept>
#include <string>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"

namespace lp {

namespace {

// gain and loss of every row from the count (mean_abs_state.h).
void build_prefix_sums(MeanAbsState& st, const std::int32_t* weight, int width, int height) {
  const std::size_t stride = static_cast<std::size_t>(width) + 1;
  st.gain.assign(stride * height, 0);
  st.loss.assign(stride * height, 0);
  for (int y = 0; y < height; ++y) {
    const std::int32_t* c = st.count.data() + static_cast<std::size_t>(y) * width;
    const std::int32_t* w = weight + static_cast<std::size_t>(y) * width;
    std::int32_t* g = st.gain.data() + static_cast<std::size_t>(y) * stride;
    std::int32_t* l = st.loss.data() + static_cast<std::size_t>(y) * stride;
    std::int32_t sg = 0, sl = 0;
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

// The change of the covered pixels' sum of w as a run's count changes by d (mean_abs_state.h).
// A struct holding the state by pointer rather than a lambda capturing the state, its stride
// and `this` by reference: fewer values live in the inlined one-instance walk, so fewer spills
// (7,202 -> 7,104 instructions a move, benchmarks/RESULTS.md).
struct MeanAbsRunSum {
  const MeanAbsState* st;
  const std::int32_t* weight;
  std::size_t width;
  std::int64_t delta;
  void operator()(int y, int x0, int x1, int d) {
    if (d > 0 || d == -1) {
      const std::int32_t* p = (d > 0 ? st->gain.data() : st->loss.data()) + static_cast<std::size_t>(y) * (width + 1);
      delta += d > 0 ? p[x1] - p[x0] : p[x0] - p[x1];
    } else {
      const std::size_t row = static_cast<std::size_t>(y) * width;
      delta -= coverage::sum_where_count_is(st->count.data() + row, weight + row, x0, x1, -d);
    }
  }
};

}  // namespace

std::unique_ptr<ReferenceState> MeanAbsDifference::make_reference(const Pattern& reference,
                                                                  ObjectiveScratch& scratch) const {
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  if (width_ > kPrefixMaxWidth)
    throw std::invalid_argument("mean_abs: a render " + std::to_string(width_) + " pixels wide is wider than " +
                                std::to_string(kPrefixMaxWidth) + ", the most its row sums hold");
  auto state = std::make_unique<MeanAbsState>();
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  state->count.assign(n + coverage::kSpanPad, 0);
  state->cache.build(reference, shapes_, width_, height_, s.raster);
  for (const auto& spans : state->cache.spans)
    for (const auto& sp : spans)
      coverage::add_to_span(state->count.data() + static_cast<std::size_t>(sp.y) * width_, sp.x0, sp.x1, 1);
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
  build_prefix_sums(*state, weight_.data(), width_, height_);
  state->z = z_of(state->numerator);
  return state;
}

double MeanAbsDifference::evaluate_change(const ReferenceState& state, const Pattern& /*reference*/,
                                          const ChangeSet& change, ObjectiveScratch& scratch,
                                          Footprint* touched) const {
  const auto& st = static_cast<const MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  Footprint f;
  MeanAbsRunSum sum{&st, weight_.data(), static_cast<std::size_t>(width_), 0};
  for_each_run(st.cache, change, shapes_, width_, height_, s, f, sum);
  if (touched) *touched = f;
  return z_of(st.numerator + sum.delta);
}

void MeanAbsDifference::apply_change(ReferenceState& state, const Pattern& /*reference*/, const ChangeSet& change,
                                     ObjectiveScratch& scratch) const {
  auto& st = static_cast<MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  Footprint f;
  s.prefix_edits.clear();
  for_each_run<true>(st.cache, change, shapes_, width_, height_, s, f, [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    for (int x = x0; x < x1; ++x) {
      const std::size_t p = row + x;
      const std::int32_t before = st.count[p];
      const std::int32_t after = st.count[p] += d;
      const std::int32_t w = weight_[p];
      const std::int32_t dg = ((after == 0) - (before == 0)) * w, dl = ((after == 1) - (before == 1)) * w;
      if (dg != 0 || dl != 0) s.prefix_edits.push_back({y, x, dg, dl});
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
