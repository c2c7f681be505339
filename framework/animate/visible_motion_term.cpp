#include "framework/animate/visible_motion_term.h"

#include <algorithm>
#include <stdexcept>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

namespace {

// Appends the spans of a change's leaving (-1) and arriving (+1) instances in one frame.
void visible_motion_collect(const ShapeSet& shapes, int width, int height, const Pattern& ref, const ChangeSet& c,
                            VisibleMotionScratch& s, Footprint& bounds) {
  auto add = [&](const Instance& in, int sign) {
    bounds.unite(
        append_instance_spans(*shapes[static_cast<std::size_t>(in.shape)], in, width, height, s.raster, s.spans));
    s.sign.resize(s.spans.size(), sign);
  };
  for (const auto& [index, value] : c.replaced) add(ref.instances[static_cast<std::size_t>(index)], -1);
  for (const std::int32_t index : c.removed) add(ref.instances[static_cast<std::size_t>(index)], -1);
  for (const auto& [index, value] : c.replaced) add(value, 1);
  for (const Instance& in : c.added) add(in, 1);
}

void visible_motion_fill(std::vector<std::int32_t>& count, const Pattern& p, const ShapeSet& shapes, int width,
                         int height, VisibleMotionScratch& s) {
  count.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  for (const Instance& in : p.instances) {
    s.spans.clear();
    append_instance_spans(*shapes[static_cast<std::size_t>(in.shape)], in, width, height, s.raster, s.spans);
    for (const PixelSpan& sp : s.spans)
      coverage::add_to_span(count.data() + static_cast<std::size_t>(sp.y) * width, sp.x0, sp.x1, 1);
  }
}

// The change of the pair's count over the delta grid's bounds; with Apply also the planes moved.
template <bool Apply, class Pair>
std::int64_t visible_motion_walk(Pair& pair, int width, const Footprint& b, const VisibleMotionScratch& s) {
  std::int64_t delta = 0;
  const int bw = b.x1 - b.x0;
  for (int y = b.y0; y < b.y1; ++y) {
    auto* now = pair.now.data() + static_cast<std::size_t>(y) * width;
    auto* next = pair.next.data() + static_cast<std::size_t>(y) * width;  // int32 or const int32
    const std::int32_t* dn = s.d_now.data() + static_cast<std::size_t>(y - b.y0) * bw;
    const std::int32_t* dx = s.d_next.data() + static_cast<std::size_t>(y - b.y0) * bw;
    const std::int32_t* n0 = now + b.x0;
    const std::int32_t* n1 = next + b.x0;
    // Branch-free, so the compiler vectorizes it: a pixel whose deltas are 0 adds 0.
    std::int32_t row = 0;
    for (int i = 0; i < bw; ++i) {
      const std::int32_t before = (n0[i] > 0) != (n1[i] > 0);
      const std::int32_t after = (n0[i] + dn[i] > 0) != (n1[i] + dx[i] > 0);
      row += after - before;
    }
    delta += row;
    if constexpr (Apply)
      for (int i = 0; i < bw; ++i) now[b.x0 + i] += dn[i], next[b.x0 + i] += dx[i];
  }
  return delta;
}

}  // namespace

VisibleMotionTerm::VisibleMotionTerm(ShapeSet shapes, int width, int height, double weight, double floor)
    : shapes_(std::move(shapes)), width_(width), height_(height),
      pixels_(static_cast<std::int64_t>(width) * static_cast<std::int64_t>(height)), weight_(weight), floor_(floor) {
  if (!(weight >= 0.0 && weight <= 1e6)) throw std::invalid_argument("VisibleMotionTerm: weight must be in [0, 1e6]");
  if (!(floor >= 0.0 && floor <= 1.0)) throw std::invalid_argument("VisibleMotionTerm: floor must be in [0, 1]");
}

std::uint64_t VisibleMotionTerm::plane_bytes(std::size_t pairs, int width, int height) {
  return 2 * static_cast<std::uint64_t>(pairs) * static_cast<std::uint64_t>(width) *
         static_cast<std::uint64_t>(height) * sizeof(std::int32_t);
}

std::int64_t VisibleMotionTerm::changed_pixels(const Pattern& now, const Pattern& next, RasterScratch& raster) const {
  const std::vector<std::uint8_t> a = render_mask(now, shapes_, raster), b = render_mask(next, shapes_, raster);
  std::int64_t changed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) changed += a[i] != b[i];
  return changed;
}

void VisibleMotionTerm::build(const Pattern& now, const Pattern& next, VisibleMotionPair& out,
                              VisibleMotionScratch& s) const {
  visible_motion_fill(out.now, now, shapes_, width_, height_, s);
  visible_motion_fill(out.next, next, shapes_, width_, height_, s);
  out.changed = 0;
  for (std::size_t i = 0; i < out.now.size(); ++i) out.changed += (out.now[i] > 0) != (out.next[i] > 0);
}

Footprint VisibleMotionTerm::deltas(const Pattern& now_ref, const ChangeSet& now_change, const Pattern& next_ref,
                                    const ChangeSet& next_change, VisibleMotionScratch& s) const {
  Footprint b;
  s.spans.clear();
  s.sign.clear();
  visible_motion_collect(shapes_, width_, height_, now_ref, now_change, s, b);
  const std::size_t split = s.spans.size();
  visible_motion_collect(shapes_, width_, height_, next_ref, next_change, s, b);
  if (b.empty()) return b;
  const std::size_t bw = static_cast<std::size_t>(b.x1 - b.x0), cells = bw * static_cast<std::size_t>(b.y1 - b.y0);
  s.d_now.assign(cells, 0);
  s.d_next.assign(cells, 0);
  for (std::size_t k = 0; k < s.spans.size(); ++k) {
    const PixelSpan& sp = s.spans[k];
    std::int32_t* row = (k < split ? s.d_now : s.d_next).data() + static_cast<std::size_t>(sp.y - b.y0) * bw;
    coverage::add_to_span(row, sp.x0 - b.x0, sp.x1 - b.x0, static_cast<std::int32_t>(s.sign[k]));
  }
  return b;
}

std::int64_t VisibleMotionTerm::change_delta(const VisibleMotionPair& pair, const Pattern& now_ref,
                                             const ChangeSet& now_change, const Pattern& next_ref,
                                             const ChangeSet& next_change, VisibleMotionScratch& s,
                                             Footprint* touched) const {
  const Footprint b = deltas(now_ref, now_change, next_ref, next_change, s);
  if (touched) touched->unite(b);
  if (b.empty()) return 0;
  return visible_motion_walk<false>(pair, width_, b, s);
}

void VisibleMotionTerm::apply(VisibleMotionPair& pair, const Pattern& now_ref, const ChangeSet& now_change,
                              const Pattern& next_ref, const ChangeSet& next_change, VisibleMotionScratch& s) const {
  const Footprint b = deltas(now_ref, now_change, next_ref, next_change, s);
  if (!b.empty()) pair.changed += visible_motion_walk<true>(pair, width_, b, s);
}

double VisibleMotionTerm::penalty(std::int64_t changed_sum, std::size_t pairs) const {
  const double motion = static_cast<double>(changed_sum) / (static_cast<double>(pairs) * static_cast<double>(pixels_));
  return weight_ * std::max(0.0, floor_ - motion);
}

}  // namespace lp
