#pragma once
// Where a change set alters a reference's per-pixel coverage count (internal to the incremental
// objectives, mean_abs_incremental.cpp and density_incremental.cpp).
//
// A reference keeps each instance's disjoint spans (SpanCache), so a change's leaving instances
// are read from there and only its arriving ones are rasterized. for_each_run() then walks the
// rows the change touches and reports each run of pixels whose count changes by d != 0: a pixel
// that one instance leaves and another (or the same, moved) covers again has d = 0 and costs
// nothing, so a small move touches little more than the sliver between its old and new places.
#include <climits>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "framework/objective/change_set.h"
#include "framework/objective/instance_spans.h"
#include "framework/objective/objective.h"
#include "framework/render/raster.h"
#include "framework/shape/shape.h"

namespace lp {

// Each reference instance's disjoint spans and bounds, in pattern order.
struct SpanCache {
  std::vector<std::vector<PixelSpan>> spans;
  std::vector<Footprint> bounds;

  // Rasterizes every instance of `reference`.
  void build(const Pattern& reference, const ShapeSet& shapes, int width, int height, RasterScratch& raster);
};

// One thread's working memory for a change's runs.
struct ChangeRunScratch {
  RasterScratch raster;
  std::vector<PixelSpan> spans;            // the change's spans: leaving ones, then arriving ones
  std::vector<std::size_t> arrival_start;  // where each arriving instance's spans begin in `spans`
  std::vector<Footprint> arrival_bounds;
  struct Event {
    int x, d;
  };
  std::vector<Event> events;  // the spans' ends as +-1 events, bucketed by row
  std::vector<int> row_start;
};

// The change's instances as disjoint spans into s.spans, those leaving first ([0, split), from
// the cache) and those arriving after (rasterized); returns split and sets `touched` to their bounds.
std::size_t collect_change(const SpanCache& cache, const ChangeSet& change, const ShapeSet& shapes, int width, int height,
                           ChangeRunScratch& s, Footprint& touched);

// After collect_change() of the same change: the cache follows the pattern (replacements in
// place, removals out, additions appended: apply_change's order), arriving spans copied from `s`.
void update_span_cache(SpanCache& cache, const ChangeSet& change, ChangeRunScratch& s);

namespace change_runs_detail {

// Any change: the spans' ends bucketed by row (a counting sort), each row's few ends sorted by x.
template <class Fn>
void for_each_changed_run(ChangeRunScratch& s, std::size_t split, const Footprint& f, Fn&& fn) {
  if (f.empty() || s.spans.empty()) return;
  const int rows = f.y1 - f.y0;
  s.row_start.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (const auto& sp : s.spans) s.row_start[static_cast<std::size_t>(sp.y - f.y0) + 1] += 2;
  for (int r = 0; r < rows; ++r) s.row_start[static_cast<std::size_t>(r) + 1] += s.row_start[static_cast<std::size_t>(r)];
  s.events.resize(2 * s.spans.size());
  ChangeRunScratch::Event* const e = s.events.data();
  int* const next = s.row_start.data();  // row r's next free slot; ends as row r's end
  for (std::size_t k = 0; k < s.spans.size(); ++k) {
    const PixelSpan& sp = s.spans[k];
    const int d = k < split ? -1 : 1;
    int& at = next[sp.y - f.y0];
    e[at++] = {sp.x0, d};
    e[at++] = {sp.x1, -d};
  }
  int begin = 0;
  for (int r = 0; r < rows; ++r) {
    const int end = next[r];
    for (int i = begin + 1; i < end; ++i) {  // insertion sort: a row holds a handful of ends
      const ChangeRunScratch::Event v = e[i];
      int j = i - 1;
      while (j >= begin && e[j].x > v.x) {
        e[j + 1] = e[j];
        --j;
      }
      e[j + 1] = v;
    }
    int d = 0, from = 0;
    for (int i = begin; i < end; ++i) {
      if (d != 0 && e[i].x > from) fn(f.y0 + r, from, e[i].x, d);
      d += e[i].d;
      from = e[i].x;
    }
    begin = end;
  }
}

// The common changes of a local search, without bucketing: one instance moved (its old spans
// [0, split) leave, its new ones arrive), one removed, one added. Both span lists are sorted by
// row and disjoint within a row, so a row's ends merge in order without sorting.
template <class Fn>
void for_each_changed_run_of_one(const ChangeRunScratch& s, std::size_t split, Fn&& fn) {
  const PixelSpan* l = s.spans.data();
  const PixelSpan* const l_end = l + split;
  const PixelSpan* a = l_end;
  const PixelSpan* const a_end = s.spans.data() + s.spans.size();
  while (l != l_end || a != a_end) {
    const int y = (a == a_end || (l != l_end && l->y < a->y)) ? l->y : a->y;
    const PixelSpan* l_row = l;
    while (l != l_end && l->y == y) ++l;
    const PixelSpan* a_row = a;
    while (a != a_end && a->y == y) ++a;
    if (l_row == l) {  // only arriving spans on this row
      for (const PixelSpan* p = a_row; p != a; ++p) fn(y, p->x0, p->x1, 1);
      continue;
    }
    if (a_row == a) {
      for (const PixelSpan* p = l_row; p != l; ++p) fn(y, p->x0, p->x1, -1);
      continue;
    }
    if (l - l_row == 1 && a - a_row == 1) {  // a convex shape's row: one span left, one arrived
      const int o0 = l_row->x0, o1 = l_row->x1, n0 = a_row->x0, n1 = a_row->x1;
      struct {
        int x0, x1, d;
      } run[2];
      int runs = 0;
      if (o1 <= n0 || n1 <= o0) {  // apart: all of each, in x order
        run[0] = {o0, o1, -1}, run[1] = {n0, n1, 1};
        if (n0 < o0) std::swap(run[0], run[1]);
        runs = 2;
      } else {  // overlapping: the slivers at either end
        if (o0 != n0) run[runs++] = {o0 < n0 ? o0 : n0, o0 < n0 ? n0 : o0, o0 < n0 ? -1 : 1};
        if (o1 != n1) run[runs++] = {o1 < n1 ? o1 : n1, o1 < n1 ? n1 : o1, o1 < n1 ? 1 : -1};
      }
      for (int k = 0; k < runs; ++k) fn(y, run[k].x0, run[k].x1, run[k].d);  // one call site: fn is inlined once here, not in every case above
      continue;
    }
    // Merge the two rows' ends (each list's ends ascend: x0 < x1 <= next x0) and sweep.
    int d = 0, from = 0;
    const PixelSpan *pl = l_row, *pa = a_row;
    bool l_open = false, a_open = false;  // inside the current span of that list
    while (pl != l || pa != a) {
      const int xl = pl != l ? (l_open ? pl->x1 : pl->x0) : INT_MAX;
      const int xa = pa != a ? (a_open ? pa->x1 : pa->x0) : INT_MAX;
      const int x = xl < xa ? xl : xa;
      if (d != 0 && x > from) fn(y, from, x, d);
      if (xl == x) {
        d += l_open ? 1 : -1;
        if (l_open) ++pl;
        l_open = !l_open;
      }
      if (xa == x) {
        d += a_open ? -1 : 1;
        if (a_open) ++pa;
        a_open = !a_open;
      }
      from = x;
    }
  }
}

}  // namespace change_runs_detail

// fn(y, x0, x1, d) for each run of row y, [x0, x1), whose count the change alters by d != 0, in
// row order; after collect_change() of the same change (`split` and `touched` from it).
template <class Fn>
void for_each_run(ChangeRunScratch& s, const ChangeSet& c, std::size_t split, const Footprint& touched, Fn&& fn) {
  if (c.replaced.size() + c.removed.size() + c.added.size() <= 1) change_runs_detail::for_each_changed_run_of_one(s, split, fn);
  else change_runs_detail::for_each_changed_run(s, split, touched, fn);
}

}  // namespace lp
