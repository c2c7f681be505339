#include "framework/objective/change_runs.h"

namespace lp {

void SpanCache::build(const Pattern& reference, const ShapeSet& shapes, int width, int height, RasterScratch& raster) {
  spans.assign(reference.instances.size(), {});
  bounds.assign(reference.instances.size(), {});
  for (std::size_t i = 0; i < reference.instances.size(); ++i) {
    const Instance& inst = reference.instances[i];
    bounds[i] = append_instance_spans(*shapes[inst.shape], inst, width, height, raster, spans[i]);
  }
}

std::size_t change_runs_detail::collect_change(const SpanCache& cache, const ChangeSet& change, const ShapeSet& shapes,
                                               int width, int height, ChangeRunScratch& s, Footprint& touched) {
  s.spans.clear();
  s.arrival_start.clear();
  s.arrival_bounds.clear();
  touched = {};
  auto leave = [&](std::int32_t i) {
    const auto& sp = cache.spans[static_cast<std::size_t>(i)];
    s.spans.insert(s.spans.end(), sp.begin(), sp.end());
    touched.unite(cache.bounds[static_cast<std::size_t>(i)]);
  };
  auto arrive = [&](const Instance& inst) {
    s.arrival_start.push_back(s.spans.size());
    s.arrival_bounds.push_back(append_instance_spans(*shapes[inst.shape], inst, width, height, s.raster, s.spans));
    touched.unite(s.arrival_bounds.back());
  };
  for (const auto& r : change.replaced) leave(r.first);
  for (std::int32_t i : change.removed) leave(i);
  const std::size_t split = s.spans.size();
  for (const auto& r : change.replaced) arrive(r.second);
  for (const auto& inst : change.added) arrive(inst);
  return split;
}

void update_span_cache(SpanCache& cache, const ChangeSet& change, ChangeRunScratch& s) {
  s.arrival_start.push_back(s.spans.size());
  std::size_t k = 0;
  auto take = [&](std::vector<PixelSpan>& dst, Footprint& b) {
    dst.assign(s.spans.begin() + static_cast<std::ptrdiff_t>(s.arrival_start[k]),
               s.spans.begin() + static_cast<std::ptrdiff_t>(s.arrival_start[k + 1]));
    b = s.arrival_bounds[k++];
  };
  for (const auto& r : change.replaced)
    take(cache.spans[static_cast<std::size_t>(r.first)], cache.bounds[static_cast<std::size_t>(r.first)]);
  for (auto it = change.removed.rbegin(); it != change.removed.rend(); ++it) {
    cache.spans.erase(cache.spans.begin() + *it);
    cache.bounds.erase(cache.bounds.begin() + *it);
  }
  for (std::size_t a = 0; a < change.added.size(); ++a) {
    cache.spans.emplace_back();
    cache.bounds.emplace_back();
    take(cache.spans.back(), cache.bounds.back());
  }
}

}  // namespace lp
