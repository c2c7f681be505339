// density's change scoring (density.h): the flips of the binary render a change makes, blurred
// alone and added to the reference's blurred render.
//
// What a move costs, and its floor: the blurred render can change only within the flips' bounds
// grown by the taps' radius r, P pixels, and each of those needs at least its 2r + 1 column taps
// and its score (benchmarks/RESULTS.md, "the density move at its floor"). The row pass adds each
// flipped segment's row blur from a table into pair rows, the column pass runs on SSE2 lanes two
// rows a multiply (density_pair_rows.h) and, when the change is only scored, its sums are scored
// as they are made, never stored.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_state.h"

namespace lp {

namespace {

// At least n elements, never fewer: resize() would zero again whatever a smaller change left.
template <class T>
void grow_to(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

// Whether c[x] == v over [x0, x1): a run whose pixels all flip (the common case) is one segment.
inline bool all_equal(const std::int32_t* c, int x0, int x1, std::int32_t v) {
  int x = x0;
#if defined(__SSE2__)
  const __m128i vv = _mm_set1_epi32(v);
  __m128i same = _mm_set1_epi32(-1);
  for (; x + 4 <= x1; x += 4)
    same = _mm_and_si128(same, _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + x)), vv));
  if (_mm_movemask_epi8(same) != 0xffff) return false;
#endif
  for (; x < x1; ++x)
    if (c[x] != v) return false;
  return true;
}

// The change's runs (change_runs.h) as the segments of them whose pixels' coverage turns on (+1)
// or off (-1) when a run adds d to `count`, into s.segments; `f` set to the change's footprint
// and `fb` to the segments' bounds; with Update, count takes the change (a pixel lies in one run
// at most, and the runs come from the span cache and the rasterizer, never from count).
template <bool Update, class Count>
void flip_segments(Count* count, const SpanCache& cache, const ChangeSet& change, const ShapeSet& shapes, int width,
                   int height, DensityScratch& s, Footprint& f, Footprint& fb) {
  s.segments.clear();
  for_each_run<Update>(cache, change, shapes, width, height, s, f, [&](int y, int x0, int x1, int d) {
    Count* c = count + static_cast<std::size_t>(y) * width;
    if ((d == 1 || d == -1) && all_equal(c, x0, x1, d == 1 ? 0 : 1)) {
      s.segments.push_back({y, x0, x1, d});
      if constexpr (Update) coverage::add_to_span(c, x0, x1, d);
      return;
    }
    int open = 0, sign = 0;
    for (int x = x0; x < x1; ++x) {
      const bool before = c[x] > 0, after = c[x] + d > 0;
      if constexpr (Update) c[x] += d;
      const int v = before == after ? 0 : after ? 1 : -1;
      if (v == sign) continue;
      if (sign != 0) s.segments.push_back({y, open, x, sign});
      open = x, sign = v;
    }
    if (sign != 0) s.segments.push_back({y, open, x1, sign});
  });
  fb = {};
  for (const DensityScratch::Segment& g : s.segments) fb.unite({g.x0, g.y, g.x1, g.y + 1});
}

}  // namespace

Footprint DensityObjective::grown_box(const Footprint& fb) const {
  const int r = static_cast<int>(taps_.size() / 2);
  return {std::max(0, fb.x0 - r), std::max(0, fb.y0 - r), std::min(width_, fb.x1 + r), std::min(height_, fb.y1 + r)};
}

std::ptrdiff_t DensityObjective::blur_flip_rows(DensityScratch& s, const Footprint& fb) const {
  // Rows start at fb.x0 - r even where that leaves the frame (what lands outside is never read)
  // and have a vector's slack past fb.x1 + r; one zero row past fb's, for the windows' last pair.
  const int r = static_cast<int>(taps_.size() / 2);
  const std::ptrdiff_t pstride = 2 * density_kernels::padded(fb.x1 - fb.x0 + 2 * r + density_kernels::kLanes16);
  const std::size_t size = static_cast<std::size_t>(pstride) * ((fb.y1 - fb.y0 + 2) / 2);
  grow_to(s.flip_rows, size);
  density_kernels::zero(s.flip_rows.data(), size);
  for (const DensityScratch::Segment& g : s.segments) {
    const int row = g.y - fb.y0;
    density_kernels::add_segment_to_pair_row(
        segment_blurs_, s.flip_rows.data() + (row / 2) * pstride + 2 * (g.x0 - fb.x0), row & 1, g.x1 - g.x0, g.s);
  }
  return pstride;
}

namespace {

// fn(t, pr, pairs, npairs) for each output row t of grown: its window, the rows of fb within r
// of it, as the pair rows from pr (at pixel grown.x0) and the taps that window takes.
template <class Fn>
void for_each_column_window(const density_kernels::TapPairTables& tables, int r, const std::int16_t* rows,
                            std::ptrdiff_t pstride, const Footprint& fb, const Footprint& grown, Fn&& fn) {
  const std::int16_t* first = rows + 2 * (grown.x0 - (fb.x0 - r));
  for (int t = grown.y0; t < grown.y1; ++t) {
    const int lo = std::max(fb.y0, t - r), hi = std::min(fb.y1, t + r + 1), rel = lo - fb.y0;
    const bool second = (rel & 1) != 0;
    fn(t, first + (rel / 2) * pstride, tables.get(r + lo - t, second), (hi - lo + 1 + second) / 2);
  }
}

}  // namespace

Footprint DensityObjective::blur_flips(DensityScratch& s, const Footprint& fb) const {
  Footprint grown = grown_box(fb);
  if (all_crisp(grown)) {
    // Nothing within the blur's reach is blurred: the flips are the change, over fb alone.
    grown = fb;
    s.stride = fb.x1 - fb.x0;
    s.flip_blurred.assign(static_cast<std::size_t>(s.stride) * (fb.y1 - fb.y0), 0);
    for (const DensityScratch::Segment& g : s.segments)
      std::fill_n(s.flip_blurred.data() + static_cast<std::size_t>(g.y - fb.y0) * s.stride + (g.x0 - fb.x0),
                  g.x1 - g.x0, g.s * static_cast<std::int32_t>(kDensityUnit));
    return grown;
  }
  const std::ptrdiff_t pstride = blur_flip_rows(s, fb);
  const int gw = grown.x1 - grown.x0, stride = density_kernels::padded(gw);
  s.stride = stride;
  grow_to(s.flip_blurred, static_cast<std::size_t>(stride) * (grown.y1 - grown.y0));  // every value written below
  for_each_column_window(tap_tables_, static_cast<int>(taps_.size() / 2), s.flip_rows.data(), pstride, fb, grown,
                         [&](int t, const std::int16_t* pr, const std::int32_t* pairs, int npairs) {
                           density_kernels::column_row(
                               s.flip_blurred.data() + static_cast<std::size_t>(t - grown.y0) * stride, pr, pstride,
                               pairs, npairs, gw);
                         });
  if (crisp_.empty() || !any_crisp(grown)) return grown;
  // Crisp pixels see the flip itself, in full units, and nothing of their neighbours' flips.
  for (int y = grown.y0; y < grown.y1; ++y) {
    const std::uint8_t* c = crisp_.data() + static_cast<std::size_t>(y) * width_;
    std::int32_t* out = s.flip_blurred.data() + static_cast<std::size_t>(y - grown.y0) * stride - grown.x0;
    for (int x = grown.x0; x < grown.x1; ++x)
      if (c[x]) out[x] = 0;
  }
  for (const DensityScratch::Segment& g : s.segments) {
    const std::uint8_t* c = crisp_.data() + static_cast<std::size_t>(g.y) * width_;
    std::int32_t* out = s.flip_blurred.data() + static_cast<std::size_t>(g.y - grown.y0) * stride - grown.x0;
    for (int x = g.x0; x < g.x1; ++x)
      if (c[x]) out[x] = g.s * static_cast<std::int32_t>(kDensityUnit);
  }
  return grown;
}

namespace {

// s.spans for the segments within fb: per row i of fb (fb.y0 + i), the columns [lo, hi) its
// segments span, as prefix and suffix unions within blocks of w rows from row 0 (van Herk /
// Gil-Werman), so that the union over a window of at most w rows is two reads each way
// (window_columns), or a superset of it when the window lies inside one block, which still holds
// every column the window's blur can reach.
void build_row_spans(DensityScratch& s, const Footprint& fb, int w) {
  auto& p = s.spans;
  const auto h = static_cast<std::size_t>(fb.y1 - fb.y0), wz = static_cast<std::size_t>(w);
  p.pre_lo.assign(h, fb.x1), p.pre_hi.assign(h, fb.x0);
  for (const DensityScratch::Segment& g : s.segments) {
    const auto i = static_cast<std::size_t>(g.y - fb.y0);
    p.pre_lo[i] = std::min(p.pre_lo[i], g.x0), p.pre_hi[i] = std::max(p.pre_hi[i], g.x1);
  }
  p.suf_lo = p.pre_lo, p.suf_hi = p.pre_hi;
  for (std::size_t b0 = 0; b0 < h; b0 += wz) {
    const std::size_t b1 = std::min(h, b0 + wz);
    for (std::size_t i = b0 + 1; i < b1; ++i)
      p.pre_lo[i] = std::min(p.pre_lo[i], p.pre_lo[i - 1]), p.pre_hi[i] = std::max(p.pre_hi[i], p.pre_hi[i - 1]);
    for (std::size_t i = b1 - 1; i-- > b0;)
      p.suf_lo[i] = std::min(p.suf_lo[i], p.suf_lo[i + 1]), p.suf_hi[i] = std::max(p.suf_hi[i], p.suf_hi[i + 1]);
  }
}

// The columns rows [a, b) of fb span (a < b, b - a <= w); empty (lo >= hi) where none flips.
std::pair<int, int> window_columns(const DensityScratch::RowSpans& p, int a, int b) {
  const auto i = static_cast<std::size_t>(a), j = static_cast<std::size_t>(b - 1);
  return {std::min(p.suf_lo[i], p.pre_lo[j]), std::max(p.suf_hi[i], p.pre_hi[j])};
}

}  // namespace

std::int64_t DensityObjective::blur_score_flips(const std::vector<std::int32_t>& blurred, DensityScratch& s,
                                                const Footprint& fb, const Footprint& grown) const {
  const std::ptrdiff_t pstride = blur_flip_rows(s, fb);
  const int r = static_cast<int>(taps_.size() / 2);
  // Each output row only over the columns its window's flips reach: a round shape's corners and
  // the rows above and below it are narrower than the block.
  build_row_spans(s, fb, 2 * r + 1);
  std::int64_t delta = 0;
  for_each_column_window(tap_tables_, r, s.flip_rows.data(), pstride, fb, grown,
                         [&](int t, const std::int16_t* pr, const std::int32_t* pairs, int npairs) {
                           const int lo = std::max(fb.y0, t - r) - fb.y0, hi = std::min(fb.y1, t + r + 1) - fb.y0;
                           const auto [c0, c1] = window_columns(s.spans, lo, hi);
                           const int x0 = std::max(grown.x0, c0 - r), x1 = std::min(grown.x1, c1 + r);
                           if (x0 >= x1) return;
                           const std::size_t at = static_cast<std::size_t>(t) * width_ + x0;
                           delta +=
                               density_kernels::column_score_row(pr + 2 * (x0 - grown.x0), pstride, pairs, npairs,
                                                                 target_.data() + at, blurred.data() + at, x1 - x0);
                         });
  return delta;
}

Footprint DensityObjective::reported_footprint(const Footprint& f) const {
  // The instances' bounds grown by r (or not, where all of that is crisp), not the flips': two
  // changes local_search accepts together must not alter one pixel's count, flipped or not.
  const int r = static_cast<int>(taps_.size() / 2);
  const Footprint grown{std::max(0, f.x0 - r), std::max(0, f.y0 - r), std::min(width_, f.x1 + r),
                        std::min(height_, f.y1 + r)};
  return all_crisp(grown) ? f : grown;
}

double DensityObjective::evaluate_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                                         ObjectiveScratch& scratch, Footprint* touched) const {
  return z_of(DensityObjective::evaluate_change_sum(state, reference, change, scratch, touched));
}

std::int64_t DensityObjective::evaluate_change_sum(const ReferenceState& state, const Pattern& /*reference*/,
                                                   const ChangeSet& change, ObjectiveScratch& scratch,
                                                   Footprint* touched) const {
  const auto& st = static_cast<const DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  const Footprint fb = find_flips(st, change, s, touched);
  return fb.empty() ? st.sum : st.sum + score_segments(st, s, fb);
}

Footprint DensityObjective::find_flips(const DensityState& st, const ChangeSet& change, DensityScratch& s,
                                       Footprint* touched) const {
  Footprint f, fb;
  flip_segments<false>(st.count.data(), st.cache, change, shapes_, width_, height_, s, f, fb);
  if (touched) *touched = fb.empty() ? Footprint{} : reported_footprint(f);
  return fb;
}

double DensityObjective::screen_change(const ReferenceState& state, const Pattern& /*reference*/,
                                       const ChangeSet& change, ObjectiveScratch& scratch, Footprint* touched) const {
  const auto& st = static_cast<const DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  const Footprint fb = find_flips(st, change, s, touched);
  if (fb.empty()) return st.z;
  if (st.lift.empty()) return z_of(st.sum + score_segments(st, s, fb));  // never prepared for screening
  // First order, over the flipped pixels alone: on the ramp's default run this proves about half
  // of all moves no better; the rest are bounded again with the core's gap before any is blurred.
  std::int64_t bound = 0;
  for (const DensityScratch::Segment& g : s.segments) {
    const std::int32_t* lift = st.lift.data() + static_cast<std::size_t>(g.y) * width_;
    std::int64_t run = 0;
    for (int x = g.x0; x < g.x1; ++x) run += lift[x];
    bound -= g.s * run;
  }
  if (bound >= 0) return z_of(st.sum + bound);
  bound += core_correction(st, s, fb);
  if (bound >= 0) return z_of(st.sum + bound);
  return z_of(st.sum + score_segments(st, s, fb));
}

std::int64_t DensityObjective::core_correction(const DensityState& st, DensityScratch& s, const Footprint& fb) const {
  const int r = static_cast<int>(taps_.size() / 2);
  // The flips' bounds grown by 2 px (never past the blur's reach, where the pair rows end): on the
  // ramp's default run, 0, 2 and 4 px left 28%, 5.7% and 3.6% of the moves to be scored in full,
  // and of 1, 2 and 3 px 2 cost least (RESULTS.md, 2026-12-25).
  const int g = std::min(2, r);
  const Footprint core{std::max(0, fb.x0 - g), std::max(0, fb.y0 - g), std::min(width_, fb.x1 + g),
                       std::min(height_, fb.y1 + g)};
  const std::ptrdiff_t pstride = blur_flip_rows(s, fb);
  const int n = core.x1 - core.x0;
  grow_to(s.flip_blurred, static_cast<std::size_t>(density_kernels::padded(n)));
  std::int64_t correction = 0;
  const bool some_crisp = !crisp_.empty() && any_crisp(core);
  for_each_column_window(tap_tables_, r, s.flip_rows.data(), pstride, fb, core,
                         [&](int t, const std::int16_t* pr, const std::int32_t* pairs, int npairs) {
                           std::int32_t* d = s.flip_blurred.data();
                           density_kernels::column_row(d, pr, pstride, pairs, npairs, n);
                           const std::size_t at = static_cast<std::size_t>(t) * width_ + core.x0;
                           // A crisp pixel's term is dropped: with d = 0 it is |e| - |e| + 0.
                           if (some_crisp)
                             for (int x = 0; x < n; ++x) d[x] = crisp_[at + x] ? 0 : d[x];
                           correction +=
                               density_kernels::first_order_gap(target_.data() + at, st.blurred.data() + at, d, n);
                         });
  return correction;
}

std::int64_t DensityObjective::score_segments(const DensityState& st, DensityScratch& s, const Footprint& fb) const {
  const Footprint reach = grown_box(fb);
  if (crisp_.empty() || !any_crisp(reach)) return blur_score_flips(st.blurred, s, fb, reach);
  const Footprint grown = blur_flips(s, fb);
  const std::size_t at = static_cast<std::size_t>(grown.y0) * width_ + grown.x0;
  return density_kernels::score_block(target_.data() + at, st.blurred.data() + at, width_, s.flip_blurred.data(),
                                      s.stride, grown.x1 - grown.x0, grown.y1 - grown.y0);
}

void DensityObjective::apply_change(ReferenceState& state, const Pattern& /*reference*/, const ChangeSet& change,
                                    ObjectiveScratch& scratch) const {
  auto& st = static_cast<DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  Footprint f, fb;
  flip_segments<true>(st.count.data(), st.cache, change, shapes_, width_, height_, s, f, fb);
  if (!fb.empty()) {
    const Footprint grown = blur_flips(s, fb);
    const int gw = grown.x1 - grown.x0;
    const bool screening = !st.lift.empty();
    if (screening) s.sign_change.assign(static_cast<std::size_t>(gw) * (grown.y1 - grown.y0), 0);
    bool signs_changed = false;
    for (int y = grown.y0; y < grown.y1; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * width_;
      const std::int32_t* db = s.flip_blurred.data() + static_cast<std::size_t>(y - grown.y0) * s.stride - grown.x0;
      const std::size_t sign_row = static_cast<std::size_t>(y - grown.y0) * gw;  // into sign_change, if screening
      for (int x = grown.x0; x < grown.x1; ++x) {
        if (db[x] == 0) continue;
        const std::int64_t t = target_[row + x], before = st.blurred[row + x], after = before + db[x];
        st.sum += std::abs(t - after) - std::abs(t - before);
        st.blurred[row + x] = static_cast<std::int32_t>(after);
        st.tiles.sum[static_cast<std::size_t>(st.tiles.index(x, y))] -= db[x];
        if (!screening) continue;
        const int turned = ((t > after) - (t < after)) - ((t > before) - (t < before));
        if (turned == 0) continue;
        if (!crisp_.empty() && crisp_[row + x]) {
          st.lift[row + x] += turned * static_cast<std::int32_t>(kDensityUnit);
          continue;
        }
        s.sign_change[sign_row + static_cast<std::size_t>(x - grown.x0)] = static_cast<std::int8_t>(turned);
        signs_changed = true;
      }
    }
    if (signs_changed) update_lift(st, s, grown);
  }
  st.z = z_of(st.sum);
  update_span_cache(st.cache, change, s);
}

}  // namespace lp
