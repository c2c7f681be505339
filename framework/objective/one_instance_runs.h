#pragma once
// The runs of a change of one instance (moved, added or removed) straight from the rasterizer,
// for scoring a candidate (internal to the incremental objectives). A local search's candidates
// are nearly all such changes, and scoring one costs little more than rasterizing it: the
// arriving instance's spans meet the leaving instance's cached spans row by row as the
// rasterizer makes them, so nothing is stored, copied or sorted (collect_change() and
// for_each_run() do that for any change, and for apply_change, which keeps the spans).
// Only arriving shapes filled as a convex loop (one span per row: every built-in shape); the
// spans are those append_instance_spans() gives, so the runs equal for_each_run()'s.
#include <algorithm>

#include "framework/objective/change_runs.h"

namespace lp {

// fn(y, x0, x1, d) for each run of row y whose count the change alters by d = +-1 (rows in
// order, a row's runs in any order) and `touched` set as collect_change() sets it; or false,
// with nothing reported, when the change is not of one instance or its arriving shape is not
// filled as a convex loop.
template <class Fn>
bool for_each_run_of_one_instance(const SpanCache& cache, const ChangeSet& c, const ShapeSet& shapes, int width, int height,
                                  RasterScratch& raster, Footprint& touched, Fn&& fn) {
  if (c.replaced.size() + c.removed.size() + c.added.size() != 1) return false;
  const Instance* arriving = !c.replaced.empty() ? &c.replaced[0].second : !c.added.empty() ? &c.added[0] : nullptr;
  const Shape* shape = arriving ? shapes[static_cast<std::size_t>(arriving->shape)].get() : nullptr;
  if (shape && shape->convex_loop.empty()) return false;
  touched = {};
  const PixelSpan *old = nullptr, *old_end = nullptr;
  if (c.added.empty()) {
    const auto i = static_cast<std::size_t>(!c.replaced.empty() ? c.replaced[0].first : c.removed[0]);
    old = cache.spans[i].data();
    old_end = old + cache.spans[i].size();
    touched = cache.bounds[i];
  }
  if (shape) {
    raster_detail::LoopPoints loop;
    const PixelBounds b = project_loop(*shape, *arriving, width, height, raster, loop);
    bool any = false;
    // A new span [n0, n1) against the old spans of its row, each disjoint and ascending: the old
    // pixels outside it leave, its pixels outside them arrive.
    auto span = [&](int y, int n0, int n1) {
      any = true;
      for (; old != old_end && old->y < y; ++old) fn(old->y, old->x0, old->x1, -1);
      int from = n0;  // the new span's pixels left of `from` are reported or were covered
      for (; old != old_end && old->y == y; ++old) {
        const int o0 = old->x0, o1 = old->x1;
        if (o0 < n0) fn(y, o0, std::min(o1, n0), -1);
        if (o1 > n1) fn(y, std::max(o0, n1), o1, -1);
        if (from < std::min(o0, n1)) fn(y, from, std::min(o0, n1), 1);
        from = std::max(from, o1);
      }
      if (from < n1) fn(y, from, n1, 1);
    };
    if (!b.empty()) {
      auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, width, span); };
      raster_detail::fill_convex(loop, b.y0, b.y1, to_pixels);
    }
    if (any) touched.unite({b.x0, b.y0, b.x1, b.y1});
  }
  for (; old != old_end; ++old) fn(old->y, old->x0, old->x1, -1);
  return true;
}

}  // namespace lp
