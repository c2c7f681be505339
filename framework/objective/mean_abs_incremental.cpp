// mean_abs's reference state and change scoring (mean_abs_difference.h explains the sums).
#include <algorithm>
#include <cstdint>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"

namespace lp {

namespace {

// The change's instances as disjoint spans, those leaving first ([0, split), from the state's
// cache) and those arriving after (rasterized); returns split and sets `touched` to their bounds.
std::size_t collect_change(const MeanAbsState& st, const ChangeSet& change, const ShapeSet& shapes, int w, int h,
                           MeanAbsScratch& s, Footprint& touched) {
  s.spans.clear();
  s.arrival_start.clear();
  s.arrival_bounds.clear();
  touched = {};
  auto leave = [&](std::int32_t i) {
    const auto& sp = st.spans[static_cast<std::size_t>(i)];
    s.spans.insert(s.spans.end(), sp.begin(), sp.end());
    touched.unite(st.bounds[static_cast<std::size_t>(i)]);
  };
  auto arrive = [&](const Instance& inst) {
    s.arrival_start.push_back(s.spans.size());
    s.arrival_bounds.push_back(append_instance_spans(*shapes[inst.shape], inst, w, h, s.raster, s.spans));
    touched.unite(s.arrival_bounds.back());
  };
  for (const auto& r : change.replaced) leave(r.first);
  for (std::int32_t i : change.removed) leave(i);
  const std::size_t split = s.spans.size();
  for (const auto& r : change.replaced) arrive(r.second);
  for (const auto& inst : change.added) arrive(inst);
  return split;
}

// Walks the rows of the change: the leaving spans ([0, split)) count -1 and the arriving ones +1;
// fn(y, x0, x1, d) for each run of row y where the net count change d is not 0. A pixel that one
// instance leaves and another (or the same, moved) covers again has d = 0 and costs nothing, so a
// small move touches little more than the sliver between its old and new places.
template <class Fn>
void for_each_changed_run(MeanAbsScratch& s, std::size_t split, const Footprint& f, Fn&& fn) {
  if (f.empty() || s.spans.empty()) return;
  const int rows = f.y1 - f.y0;
  // Bucket the spans' ends by row (a counting sort), then sort each row's few ends by x.
  s.row_start.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (const auto& sp : s.spans) s.row_start[static_cast<std::size_t>(sp.y - f.y0) + 1] += 2;
  for (int r = 0; r < rows; ++r) s.row_start[static_cast<std::size_t>(r) + 1] += s.row_start[static_cast<std::size_t>(r)];
  s.events.resize(2 * s.spans.size());
  MeanAbsScratch::Event* const e = s.events.data();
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
      const MeanAbsScratch::Event v = e[i];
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
// row and disjoint within a row, so a row's ends merge in order without sorting. fn as above.
template <class Fn>
void for_each_changed_run_of_one(const MeanAbsScratch& s, std::size_t split, Fn&& fn) {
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
    // Merge the two rows' ends (each list's ends ascend: x0 < x1 <= next x0) and sweep.
    int d = 0, from = 0;
    const PixelSpan *pl = l_row, *pa = a_row;
    bool l_open = false, a_open = false;  // inside the current span of that list
    while (pl != l || pa != a) {
      const int xl = pl != l ? (l_open ? pl->x1 : pl->x0) : INT32_MAX;
      const int xa = pa != a ? (a_open ? pa->x1 : pa->x0) : INT32_MAX;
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

// Whether the change leaves and brings at most one instance each (a move, a removal, an addition).
bool touches_one(const ChangeSet& c) {
  return c.replaced.size() + c.removed.size() + c.added.size() <= 1;
}

template <class Fn>
void for_each_run(MeanAbsScratch& s, const ChangeSet& c, std::size_t split, const Footprint& f, Fn&& fn) {
  if (touches_one(c)) for_each_changed_run_of_one(s, split, fn);
  else for_each_changed_run(s, split, f, fn);
}

}  // namespace

std::unique_ptr<ReferenceState> MeanAbsDifference::make_reference(const Pattern& reference, ObjectiveScratch& scratch) const {
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  auto state = std::make_unique<MeanAbsState>();
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  state->count.assign(n + coverage::kSpanPad, 0);
  state->spans.resize(reference.instances.size());
  state->bounds.resize(reference.instances.size());
  for (std::size_t i = 0; i < reference.instances.size(); ++i) {
    const Instance& inst = reference.instances[i];
    auto& spans = state->spans[i];
    state->bounds[i] = append_instance_spans(*shapes_[inst.shape], inst, width_, height_, s.raster, spans);
    for (const auto& sp : spans) coverage::add_to_span(state->count.data() + static_cast<std::size_t>(sp.y) * width_, sp.x0, sp.x1, 1);
  }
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
  Footprint f;
  const std::size_t split = collect_change(st, change, shapes_, width_, height_, s, f);
  if (touched) *touched = f;
  std::int64_t delta = 0;
  for_each_run(s, change, split, f, [&](int y, int x0, int x1, int d) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    const std::int64_t flips = coverage::sum_where_count_is(st.count.data() + row, weight_.data() + row, x0, x1, d > 0 ? 0 : -d);
    delta += d > 0 ? flips : -flips;
  });
  return z_of(st.numerator + delta);
}

void MeanAbsDifference::apply_change(ReferenceState& state, const Pattern& /*reference*/, const ChangeSet& change,
                                     ObjectiveScratch& scratch) const {
  auto& st = static_cast<MeanAbsState&>(state);
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  Footprint f;
  const std::size_t split = collect_change(st, change, shapes_, width_, height_, s, f);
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
  // The span cache follows the pattern: replacements in place, removals out, additions appended
  // (apply_change's order), each arriving instance's spans copied from the scratch.
  s.arrival_start.push_back(s.spans.size());
  std::size_t k = 0;
  auto take = [&](std::vector<PixelSpan>& dst, Footprint& b) {
    dst.assign(s.spans.begin() + static_cast<std::ptrdiff_t>(s.arrival_start[k]),
               s.spans.begin() + static_cast<std::ptrdiff_t>(s.arrival_start[k + 1]));
    b = s.arrival_bounds[k++];
  };
  for (const auto& r : change.replaced) take(st.spans[static_cast<std::size_t>(r.first)], st.bounds[static_cast<std::size_t>(r.first)]);
  for (auto it = change.removed.rbegin(); it != change.removed.rend(); ++it) {
    st.spans.erase(st.spans.begin() + *it);
    st.bounds.erase(st.bounds.begin() + *it);
  }
  for (std::size_t a = 0; a < change.added.size(); ++a) {
    st.spans.emplace_back();
    st.bounds.emplace_back();
    take(st.spans.back(), st.bounds.back());
  }
}

}  // namespace lp
