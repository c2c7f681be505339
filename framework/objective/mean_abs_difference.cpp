#include "framework/objective/mean_abs_difference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_state.h"

namespace lp {

MeanAbsDifference::MeanAbsDifference(const Image& guide, ShapeSet shapes)
    : guide_(guide), shapes_(std::move(shapes)), width_(guide.width), height_(guide.height) {
  if (guide.channels != 1) throw std::invalid_argument("MeanAbsDifference: the guide must have one channel");
  const std::size_t n = guide.pixel_count();
  guide_units_.resize(n);
  weight_.assign(n + coverage::kSpanPad, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t g = to_guide_units(guide.data[i]);
    guide_units_[i] = g;
    weight_[i] = kGuideUnit - 2 * g;
    sum_guide_ += g;
  }
  std::int64_t best = 0;
  for (std::int32_t g : guide_units_) best += std::min(g, kGuideUnit - g);
  lower_bound_ = z_of(best);
}

std::unique_ptr<ObjectiveScratch> MeanAbsDifference::make_scratch() const { return std::make_unique<MeanAbsScratch>(); }

double MeanAbsDifference::z_divisor() const {
  return static_cast<double>(kGuideUnit) * (static_cast<double>(width_) * height_);
}

double MeanAbsDifference::z_of(std::int64_t numerator) const {
  return std::clamp(static_cast<double>(numerator) / MeanAbsDifference::z_divisor(), 0.0, 1.0);
}

double MeanAbsDifference::evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const {
  return z_of(MeanAbsDifference::evaluate_sum(pattern, scratch));
}

std::int64_t MeanAbsDifference::evaluate_sum(const Pattern& pattern, ObjectiveScratch& scratch) const {
  auto& s = static_cast<MeanAbsScratch&>(scratch);
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  if (s.stamp.size() != n + coverage::kSpanPad) {
    s.stamp.assign(n + coverage::kSpanPad, 0);
    s.epoch = 0;
  }
  if (++s.epoch == 0) {  // wrapped after 2^16 evaluations: old stamps would alias
    std::fill(s.stamp.begin(), s.stamp.end(), 0);
    s.epoch = 1;
  }
  const std::uint16_t epoch = s.epoch;
  std::int64_t covered = 0;
  const int w = width_;
  std::uint16_t* const stamp = s.stamp.data();
  const std::int32_t* const weight = weight_.data();
  // Spans are collected first, an instance at a time, and summed after: interleaved with the
  // rasterizer's per-row work, the span loop ran at about half its speed alone.
  auto& spans = s.spans;
  auto collect = [&](int y, int x0, int x1) { spans.push_back({y, x0, x1}); };
  for (const auto& inst : pattern.instances) {
    spans.clear();
    rasterize_instance(*shapes_[inst.shape], inst, width_, height_, s.raster, collect);
    for (const auto& sp : spans) {
      const std::size_t row = static_cast<std::size_t>(sp.y) * w;
      covered += coverage::sum_unstamped(stamp + row, weight + row, sp.x0, sp.x1, epoch);
    }
  }
  return sum_guide_ + covered;
}

double MeanAbsDifference::lower_bound() const { return lower_bound_; }

void MeanAbsDifference::cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor,
                                     ObjectiveScratch& scratch, CellIndices& out) const {
  compute_cell_indices(guide_, pattern, shapes_, cell_size, instance_cell_factor,
                       static_cast<MeanAbsScratch&>(scratch).cells, out);
}

const ResidualTiles* MeanAbsDifference::residual_tiles(const ReferenceState& state) const {
  return &static_cast<const MeanAbsState&>(state).tiles;
}

std::vector<std::uint8_t> render_mask(const Pattern& pattern, const ShapeSet& shapes, RasterScratch& scratch) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(pattern.width) * pattern.height, 0);
  const int w = pattern.width;
  auto span = [&](int y, int x0, int x1) {
    fill_span_bytes(mask.data() + static_cast<std::size_t>(y) * w + x0, x1 - x0, 1);
  };
  for (const auto& inst : pattern.instances)
    rasterize_instance(*shapes[inst.shape], inst, pattern.width, pattern.height, scratch, span);
  return mask;
}

double mean_abs_difference(const Image& guide, const std::vector<std::uint8_t>& mask) {
  double sum = 0.0;
  for (std::size_t i = 0; i < mask.size(); ++i) sum += std::fabs(guide.data[i] - static_cast<double>(mask[i]));
  return sum / static_cast<double>(mask.size());
}

double binary_lower_bound(const Image& guide) {
  double sum = 0.0;
  for (float g : guide.data) {
    const double v = std::clamp(static_cast<double>(g), 0.0, 1.0);
    sum += std::min(v, 1.0 - v);
  }
  return guide.data.empty() ? 0.0 : sum / static_cast<double>(guide.data.size());
}

}  // namespace lp
