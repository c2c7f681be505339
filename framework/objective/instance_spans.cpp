#include "framework/objective/instance_spans.h"

#include <algorithm>

namespace lp {

Footprint append_instance_spans(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& raster,
                                std::vector<PixelSpan>& out) {
  const std::size_t first = out.size();
  // The projected bounds, not the spans' own: a conservative footprint without a min/max per span.
  auto push = [&](int y, int x0, int x1) { out.push_back({y, x0, x1}); };
  auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, width, push); };
  PixelBounds b;
  if (!shape.convex_loop.empty()) {
    raster_detail::LoopPoints loop;
    b = project_loop(shape, inst, width, height, raster, loop);
    if (b.empty()) return {};
    raster_detail::fill_convex(loop, b.y0, b.y1, to_pixels);
  } else {
    b = project_instance(shape, inst, width, height, raster);
    if (b.empty()) return {};
    raster_detail::fill_instance(shape, raster.screen.data(), b.y0, b.y1, height, raster, to_pixels);
  }
  if (out.size() == first) return {};
  if (shape.outline.empty() && shape.convex_loop.empty()) {
    auto begin = out.begin() + static_cast<std::ptrdiff_t>(first);
    std::sort(begin, out.end(),
              [](const PixelSpan& a, const PixelSpan& c) { return a.y != c.y ? a.y < c.y : a.x0 < c.x0; });
    auto w = begin;
    for (auto r = begin + 1; r != out.end(); ++r) {
      if (r->y == w->y && r->x0 <= w->x1) w->x1 = std::max(w->x1, r->x1);
      else *++w = *r;
    }
    out.erase(w + 1, out.end());
  }
  return {b.x0, b.y0, b.x1, b.y1};
}

}  // namespace lp
