#pragma once
// Where a change set alters a reference's per-pixel coverage count (internal to the incremental
// objectives, mean_abs_incremental.cpp and density_incremental.cpp).
//
// A reference keeps each instance's disjoint spans (SpanCache), so a change's leaving instances
// are read from there and only its arriving ones are rasterized. for_each_run() reports each run
// of pixels whose count the change alters by d != 0: a pixel that one instance leaves and another
// (or the same, moved) covers again has d = 0 and costs nothing, so a small move touches little
// more than the sliver between its old and new places. It finds the runs one of two ways, with
// the same result (tests/incremental_kernels_test.cpp):
// - one instance moved, added or removed whose arriving shape is filled as a convex loop (every
//   built-in shape; nearly every candidate of a local search): each arriving span meets the
//   leaving instance's cached spans of its row as the rasterizer makes it, nothing sorted;
// - any other change: its spans are collected (leaving ones, then arriving ones), their ends
//   bucketed by row and each row's few ends sorted by x.
#include <algorithm>
#include <cstddef>
#include <cstdint>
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
  std::vector<PixelSpan> spans;            // the change's spans: leaving ones (if collected), then arriving ones
  std::vector<std::size_t> arrival_start;  // where each arriving instance's spans begin in `spans`
  std::vector<Footprint> arrival_bounds;
  struct Event {
    int x, d;
  };
  std::vector<Event> events;  // the spans' ends as +-1 events, bucketed by row
  std::vector<int> row_start;
};

// After for_each_run<true>() of the same change: the cache follows the pattern (replacements in
// place, removals out, additions appended: apply_change's order), arriving spans copied from `s`.
void update_span_cache(SpanCache& cache, const ChangeSet& change, ChangeRunScratch& s);

namespace change_runs_detail {

// The change's instances as disjoint spans into s.spans, those leaving first ([0, split), from
// the cache) and those arriving after (rasterized); returns split and sets `touched` to their bounds.
std::size_t collect_change(const SpanCache& cache, const ChangeSet& change, const ShapeSet& shapes, int width,
                           int height, ChangeRunScratch& s, Footprint& touched);

// After collect_change(): the spans' ends bucketed by row (a counting sort), each row's few ends
// sorted by x and swept.
template <class Fn>
void for_each_collected_run(ChangeRunScratch& s, std::size_t split, const Footprint& f, Fn&& fn) {
  if (f.empty() || s.spans.empty()) return;
  const int rows = f.y1 - f.y0;
  s.row_start.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (const auto& sp : s.spans) s.row_start[static_cast<std::size_t>(sp.y - f.y0) + 1] += 2;
  for (int r = 0; r < rows; ++r)
    s.row_start[static_cast<std::size_t>(r) + 1] += s.row_start[static_cast<std::size_t>(r)];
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

// A change of one instance whose arriving shape (if any) is filled as a convex loop: its runs
// straight from the rasterizer, d = +-1, `touched` as collect_change() sets it and, with Keep,
// the arriving spans in `s` as collect_change() leaves them. False, with nothing done, for any
// other change.
template <bool Keep, class Fn>
bool for_each_run_of_one_instance(const SpanCache& cache, const ChangeSet& c, const ShapeSet& shapes, int width,
                                  int height, ChangeRunScratch& s, Footprint& touched, Fn&& fn) {
  if (c.replaced.size() + c.removed.size() + c.added.size() != 1) return false;
  const Instance* arriving = !c.replaced.empty() ? &c.replaced[0].second : !c.added.empty() ? &c.added[0] : nullptr;
  const Shape* shape = arriving ? shapes[static_cast<std::size_t>(arriving->shape)].get() : nullptr;
  if (shape && shape->convex_loop.empty()) return false;
  touched = {};
  if constexpr (Keep) {
    s.spans.clear();
    s.arrival_start.assign(shape ? 1 : 0, 0);
    s.arrival_bounds.clear();
  }
  const PixelSpan *old = nullptr, *old_end = nullptr;
  if (c.added.empty()) {
    const auto i = static_cast<std::size_t>(!c.replaced.empty() ? c.replaced[0].first : c.removed[0]);
    old = cache.spans[i].data();
    old_end = old + cache.spans[i].size();
    touched = cache.bounds[i];
  }
  if (shape) {
    raster_detail::LoopPoints loop;
    const PixelBounds b = project_loop(*shape, *arriving, width, height, s.raster, loop);
    bool any = false;
    // A new span [n0, n1) against the old spans of its row, each disjoint and ascending: the old
    // pixels outside it leave, its pixels outside them arrive; reported left to right.
    auto span = [&](int y, int n0, int n1) {
      any = true;
      if constexpr (Keep) s.spans.push_back({y, n0, n1});
      for (; old != old_end && old->y < y; ++old) fn(old->y, old->x0, old->x1, -1);
      int from = n0;  // the new span's pixels left of `from` are reported or were covered
      for (; old != old_end && old->y == y; ++old) {
        const int o0 = old->x0, o1 = old->x1;
        if (o0 < n0) fn(y, o0, std::min(o1, n0), -1);
        if (from < std::min(o0, n1)) fn(y, from, std::min(o0, n1), 1);
        if (o1 > n1) fn(y, std::max(o0, n1), o1, -1);
        from = std::max(from, o1);
      }
      if (from < n1) fn(y, from, n1, 1);
    };
    if (!b.empty()) {
      auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, width, span); };
      raster_detail::fill_convex(loop, b.y0, b.y1, to_pixels);
    }
    const Footprint arrived = any ? Footprint{b.x0, b.y0, b.x1, b.y1} : Footprint{};
    touched.unite(arrived);
    if constexpr (Keep) s.arrival_bounds.push_back(arrived);
  }
  for (; old != old_end; ++old) fn(old->y, old->x0, old->x1, -1);
  return true;
}

// Any change: collect_change(), then for_each_collected_run(). Out of line: inlined beside the
// one-instance walk, it made that walk spill registers (7,654 instructions a move, not 7,193).
template <class Fn>
[[gnu::noinline]] void for_each_run_of_any_change(const SpanCache& cache, const ChangeSet& c, const ShapeSet& shapes,
                                                  int width, int height, ChangeRunScratch& s, Footprint& touched,
                                                  Fn& fn) {
  const std::size_t split = collect_change(cache, c, shapes, width, height, s, touched);
  for_each_collected_run(s, split, touched, fn);
}

}  // namespace change_runs_detail

// fn(y, x0, x1, d) for each run of row y, [x0, x1), whose count the change alters by d != 0, rows
// ascending and a row's runs left to right; `touched` set to the bounds of the change's
// instances (leaving and arriving). With Keep, `s` keeps the arriving spans for update_span_cache().
template <bool Keep = false, class Fn>
void for_each_run(const SpanCache& cache, const ChangeSet& c, const ShapeSet& shapes, int width, int height,
                  ChangeRunScratch& s, Footprint& touched, Fn&& fn) {
  if (change_runs_detail::for_each_run_of_one_instance<Keep>(cache, c, shapes, width, height, s, touched, fn)) return;
  change_runs_detail::for_each_run_of_any_change(cache, c, shapes, width, height, s, touched, fn);
}

}  // namespace lp
