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
    std::uint32_t* g = st.gain.data() + static_cast<std::size_t>(y) * stride;
    std::uint32_t* l = st.loss.data() + static_cast<std::size_t>(y) * stride;
    std::int32_t sg = 0, sl = 0;
    for (int x = 0; x < width; ++x) {
      sg += c[x] == 0 ? w[x] : 0;
      sl += c[x] == 1 ? w[x] : 0;
      g[x + 1] = static_cast<std::uint32_t>(sg);
      l[x + 1] = static_cast<std::uint32_t>(sl);
    }
  }
}

// v added to p[from, to), four lanes at a time.
void add_to_range(std::uint32_t* p, std::ptrdiff_t from, std::ptrdiff_t to, std::uint32_t v) {
  if (v != 0 && to > from) coverage::add_to_span(p + from, 0, static_cast<int>(to - from), v);
}

// The prefix sums after pixels' gain and loss values changed. An edit at x changes every sum
// right of it; adding the same constant to a whole row changes no difference, so a row whose
// edits lie right of its middle instead takes each edit off every sum at or left of it. Either
// way the stretches between a row's edits (ascending x, as the change walk reports runs) get
// running totals: the move's own pixels, plus the shorter of the row's two ends.
void apply_prefix_edits(MeanAbsState& st, int width, const std::vector<MeanAbsScratch::PrefixEdit>& edits) {
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width) + 1;
  for (std::size_t i = 0; i < edits.size();) {
    const int y = edits[i].y;
    std::uint32_t* const g = st.gain.data() + y * stride;
    std::uint32_t* const l = st.loss.data() + y * stride;
    std::size_t end = i;
    std::uint32_t tg = 0, tl = 0;  // the row's totals
    for (; end < edits.size() && edits[end].y == y; ++end) {
      tg += static_cast<std::uint32_t>(edits[end].gain);
      tl += static_cast<std::uint32_t>(edits[end].loss);
    }
    const std::ptrdiff_t first = edits[i].x + 1, last = edits[end - 1].x + 1;
    // Moving the head [0, first) by -total instead leaves the tail [last, stride) unmoved.
    const bool left = first < stride - last;
    std::uint32_t rg = left ? 0u - tg : 0u, rl = left ? 0u - tl : 0u;
    add_to_range(g, 0, first, rg);
    add_to_range(l, 0, first, rl);
    for (; i < end; ++i) {
      rg += static_cast<std::uint32_t>(edits[i].gain);
      rl += static_cast<std::uint32_t>(edits[i].loss);
      const std::ptrdiff_t from = edits[i].x + 1, to = i + 1 < end ? edits[i + 1].x + 1 : stride;
      add_to_range(g, from, to, rg);  // the last stretch adds 0 when the head moved
      add_to_range(l, from, to, rl);
    }
  }
}

// The change of the covered pixels' sum of w as a run's count changes by d (mean_abs_state.h).
// A struct holding the state by pointer rather than a lambda capturing the state, its stride
// and `this` by reference: fewer values live in the inlined one-instance walk, so fewer spills
// (7,202 -> 7,104 instructions a move, benchmarks/RESULTS.md). `Caller` only tells its users'
// walks apart, so that each is a template of one caller, which the compiler inlines.
template <int Caller>
struct MeanAbsRunSum {
  const MeanAbsState* st;
  const std::int32_t* weight;
  std::size_t width;
  std::int64_t delta;
  void operator()(int y, int x0, int x1, int d) {
    if (d > 0 || d == -1) {
      const std::uint32_t* p = (d > 0 ? st->gain.data() : st->loss.data()) + static_cast<std::size_t>(y) * (width + 1);
      delta += static_cast<std::int32_t>(d > 0 ? p[x1] - p[x0] : p[x0] - p[x1]);
    } else {
      const std::size_t row = static_cast<std::size_t>(y) * width;
      delta -= coverage::sum_where_count_is(st->count.data() + row, weight + row, x0, x1, -d);
    }
  }
};

// The numerator after `change`, for evaluate_change() (Caller 0) and evaluate_change_sum() (1):
// one walk shared by both was inlined into neither, and the one-frame move paid 118 instructions
// for it (6,980 -> 7,098).
template <int Caller>
std::int64_t mean_abs_change_numerator(const MeanAbsState& st, const ChangeSet& change, const ShapeSet& shapes,
                                       const std::int32_t* weight, int width, int height, MeanAbsScratch& s,
                                       Footprint* touched) {
  Footprint f;
  MeanAbsRunSum<Caller> sum{&st, weight, static_cast<std::size_t>(width), 0};
  for_each_run(st.cache, change, shapes, width, height, s, f, sum);
  if (touched) *touched = f;
  return st.numerator + sum.delta;
}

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

std::int64_t MeanAbsDifference::reference_sum(const ReferenceState& state) const {
  return static_cast<const MeanAbsState&>(state).numerator;
}

std::int64_t MeanAbsDifference::evaluate_change_sum(const ReferenceState& state, const Pattern& /*reference*/,
                                                    const ChangeSet& change, ObjectiveScratch& scratch,
                                                    Footprint* touched) const {
  return mean_abs_change_numerator<1>(static_cast<const MeanAbsState&>(state), change, shapes_, weight_.data(), width_,
                                      height_, static_cast<MeanAbsScratch&>(scratch), touched);
}

double MeanAbsDifference::evaluate_change(const ReferenceState& state, const Pattern& /*reference*/,
                                          const ChangeSet& change, ObjectiveScratch& scratch,
                                          Footprint* touched) const {
  return z_of(mean_abs_change_numerator<0>(static_cast<const MeanAbsState&>(state), change, shapes_, weight_.data(),
                                           width_, height_, static_cast<MeanAbsScratch&>(scratch), touched));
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
