#include "framework/objective/density.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/objective/coverage_kernels.h"
#include "framework/objective/density_state.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"

namespace lp {

namespace {

// out = taps along each row of `in` (zero outside), for rows [y0, y1). T is the input type.
template <class T, class U>
void blur_rows(const T* in, U* out, int w, int y0, int y1, const std::vector<std::int32_t>& taps) {
  const int r = static_cast<int>(taps.size() / 2);
  for (int y = y0; y < y1; ++y) {
    const T* src = in + static_cast<std::size_t>(y) * w;
    U* dst = out + static_cast<std::size_t>(y) * w;
    std::fill(dst, dst + w, U{0});
    for (int i = -r; i <= r; ++i) {
      const U k = taps[static_cast<std::size_t>(i + r)];
      const int x0 = std::max(0, -i), x1 = std::min(w, w - i);
      for (int x = x0; x < x1; ++x) dst[x] += k * static_cast<U>(src[x + i]);
    }
  }
}

// out = taps along each column of `in` (zero outside).
template <class T, class U>
void blur_columns(const T* in, U* out, int w, int h, const std::vector<std::int32_t>& taps) {
  const int r = static_cast<int>(taps.size() / 2);
  for (int y = 0; y < h; ++y) {
    U* dst = out + static_cast<std::size_t>(y) * w;
    std::fill(dst, dst + w, U{0});
    for (int j = std::max(-r, -y); j <= std::min(r, h - 1 - y); ++j) {
      const U k = taps[static_cast<std::size_t>(j + r)];
      const T* src = in + static_cast<std::size_t>(y + j) * w;
      for (int x = 0; x < w; ++x) dst[x] += k * static_cast<U>(src[x]);
    }
  }
}

}  // namespace

std::vector<std::int32_t> density_taps(double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) throw std::invalid_argument("density_taps: sigma must be > 0");
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> g(static_cast<std::size_t>(2 * r + 1));
  double sum = 0.0;
  for (int i = -r; i <= r; ++i) sum += g[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * (i * i) / (sigma * sigma));
  // Largest remainders, kept symmetric: floor every tap, then hand the missing units to the
  // centre and to mirrored pairs in order of their fractional parts, so no tap is off by more
  // than one unit.
  std::vector<std::int32_t> taps(g.size());
  std::int32_t total = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    total += taps[i] = static_cast<std::int32_t>(std::floor(g[i] / sum * kDensityTapSum));
  std::int32_t missing = kDensityTapSum - total;
  const auto frac = [&](int i) {
    return g[static_cast<std::size_t>(i + r)] / sum * kDensityTapSum - taps[static_cast<std::size_t>(i + r)];
  };
  std::vector<int> pairs;
  for (int i = 1; i <= r; ++i) pairs.push_back(i);
  std::stable_sort(pairs.begin(), pairs.end(), [&](int a, int b) { return frac(a) > frac(b); });
  if (missing % 2 == 1) ++taps[static_cast<std::size_t>(r)], --missing;
  for (std::size_t k = 0; missing >= 2; k = (k + 1) % pairs.size(), missing -= 2) {
    ++taps[static_cast<std::size_t>(r + pairs[k])];
    ++taps[static_cast<std::size_t>(r - pairs[k])];
  }
  return taps;
}

void DensityObjective::Options::check_render(int width, int height, const std::string& source,
                                             const std::string& pointer) const {
  const double limit = std::max(width, height) / 3.0;
  if (sigma > limit)
    fail_input(source, pointer + "/sigma = " + quote_number(sigma) + ": must be at most " + quote_number(limit) +
                           " for a " + std::to_string(width) + "x" + std::to_string(height) +
                           " render (its radius, 3 sigma, within the frame)");
}

DensityObjective::DensityObjective(const Image& guide, ShapeSet shapes, double sigma)
    : DensityObjective(guide, std::move(shapes), sigma, Edges::Blurred) {}

DensityObjective::DensityObjective(const Image& guide, ShapeSet shapes, const Options& o)
    : DensityObjective(guide, std::move(shapes), o.sigma, o.edges) {}

DensityObjective::DensityObjective(const Image& guide, ShapeSet shapes, double sigma, Edges edges)
    : shapes_(std::move(shapes)), sigma_(sigma), taps_(density_taps(sigma)), width_(guide.width),
      height_(guide.height) {
  segment_blurs_ = density_kernels::SegmentBlurs(taps_);
  tap_tables_ = density_kernels::TapPairTables(taps_);
  if (guide.channels != 1) throw std::invalid_argument("DensityObjective: the guide must have one channel");
  const std::size_t n = guide.pixel_count();
  std::vector<std::int32_t> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = to_guide_units(guide.data[i]);
  std::vector<std::int64_t> rows(n);
  blur_rows(g.data(), rows.data(), width_, 0, height_, taps_);
  std::vector<std::int64_t> both(n);
  blur_columns(rows.data(), both.data(), width_, height_, taps_);
  if (edges == Edges::Crisp) crisp_ = crisp_pixels(g, width_, height_, static_cast<int>(taps_.size() / 2));
  if (!crisp_.empty()) {
    const std::size_t w1 = static_cast<std::size_t>(width_) + 1;
    crisp_sat_.assign(w1 * (static_cast<std::size_t>(height_) + 1), 0);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        crisp_sat_[(y + 1) * w1 + x + 1] = crisp_[static_cast<std::size_t>(y) * width_ + x] +
                                           crisp_sat_[y * w1 + x + 1] + crisp_sat_[(y + 1) * w1 + x] -
                                           crisp_sat_[y * w1 + x];
  }
  target_.resize(n + coverage::kSpanPad);  // slack for score_block()
  for (std::size_t i = 0; i < n; ++i) {
    // g x 2^24 is what both passes of taps summing to 2^12 make of an unblurred pixel.
    const std::int64_t v = !crisp_.empty() && crisp_[i] ? std::int64_t{g[i]} * kDensityUnit : both[i];
    target_[i] = static_cast<std::int32_t>((v + kGuideUnit / 2) / kGuideUnit);  // to 2^-24, rounded
  }
}

std::vector<std::uint8_t> crisp_pixels(const std::vector<std::int32_t>& g, int width, int height, int radius) {
  // Grey in (0.05, 0.95): anti-aliased edges stay below half of a window, a grey area fills it;
  // scanner noise up to 12 of 255 levels is not grey, while a dark grey an artist drew (the foliage
  // plan's strip, 25 of 255) is (measured: benchmarks/RESULTS.md, 2026-12-25, "grey from 0.05").
  constexpr std::int32_t lo = kGuideUnit / 20, hi = kGuideUnit - kGuideUnit / 20;
  const std::size_t w1 = static_cast<std::size_t>(width) + 1;
  std::vector<std::int32_t> grey((static_cast<std::size_t>(height) + 1) * w1, 0);  // summed-area table
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::int32_t v = g[static_cast<std::size_t>(y) * width + x];
      grey[(y + 1) * w1 + x + 1] =
          (v > lo && v < hi) + grey[y * w1 + x + 1] + grey[(y + 1) * w1 + x] - grey[y * w1 + x];
    }
  std::vector<std::uint8_t> crisp(static_cast<std::size_t>(width) * height);
  bool any = false;
  for (int y = 0; y < height; ++y) {
    const int y0 = std::max(0, y - radius), y1 = std::min(height, y + radius + 1);
    for (int x = 0; x < width; ++x) {
      const int x0 = std::max(0, x - radius), x1 = std::min(width, x + radius + 1);
      const std::int64_t window = std::int64_t{x1 - x0} * (y1 - y0);
      const std::int64_t count = grey[y1 * w1 + x1] - grey[y0 * w1 + x1] - grey[y1 * w1 + x0] + grey[y0 * w1 + x0];
      const bool c = 2 * count < window;
      crisp[static_cast<std::size_t>(y) * width + x] = c;
      any = any || c;
    }
  }
  if (!any) crisp.clear();
  return crisp;
}

namespace {

class DensityOnBinaryGuide final : public MeanAbsDifference {
 public:
  using MeanAbsDifference::MeanAbsDifference;
  std::string name() const override { return "density"; }
};

}  // namespace

std::unique_ptr<Objective> DensityObjective::make(const Image& guide, ShapeSet shapes, const Options& o) {
  auto d = std::make_unique<DensityObjective>(guide, shapes, o);
  if (!d->all_crisp({0, 0, d->width_, d->height_})) return d;
  return std::make_unique<DensityOnBinaryGuide>(guide, std::move(shapes));
}

std::int64_t DensityObjective::crisp_count(const Footprint& f) const {
  if (crisp_.empty()) return 0;
  const std::size_t w1 = static_cast<std::size_t>(width_) + 1;
  return crisp_sat_[f.y1 * w1 + f.x1] - crisp_sat_[f.y0 * w1 + f.x1] - crisp_sat_[f.y1 * w1 + f.x0] +
         crisp_sat_[f.y0 * w1 + f.x0];
}

bool DensityObjective::all_crisp(const Footprint& f) const {
  return !crisp_.empty() && crisp_count(f) == std::int64_t{f.x1 - f.x0} * (f.y1 - f.y0);
}

template <class Covered>
void DensityObjective::unblur_crisp(std::int32_t* blurred, Covered covered) const {
  if (crisp_.empty()) return;
  for (std::size_t i = 0; i < crisp_.size(); ++i)
    if (crisp_[i]) blurred[i] = covered(i) ? static_cast<std::int32_t>(kDensityUnit) : 0;
}

std::unique_ptr<ObjectiveScratch> DensityObjective::make_scratch() const { return std::make_unique<DensityScratch>(); }

void DensityObjective::blur_render(const Pattern& pattern, ObjectiveScratch& scratch) const {
  auto& s = static_cast<DensityScratch&>(scratch);
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  s.mask.assign(n, 0);
  const int w = width_;
  auto span = [&](int y, int x0, int x1) {
    fill_span_bytes(s.mask.data() + static_cast<std::size_t>(y) * w + x0, x1 - x0, 1);
  };
  for (const auto& inst : pattern.instances)
    rasterize_instance(*shapes_[inst.shape], inst, width_, height_, s.raster, span);
  blur_mask(s);
}

void DensityObjective::blur_mask(DensityScratch& s) const {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  s.rows.resize(n);
  s.blurred.resize(n);
  blur_rows(s.mask.data(), s.rows.data(), width_, 0, height_, taps_);
  blur_columns(s.rows.data(), s.blurred.data(), width_, height_, taps_);
  unblur_crisp(s.blurred.data(), [&](std::size_t i) { return s.mask[i] != 0; });
}

std::int64_t DensityObjective::blurred_sum(const DensityScratch& s) const {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < s.blurred.size(); ++i) sum += std::abs(std::int64_t{target_[i]} - s.blurred[i]);
  return sum;
}

double DensityObjective::evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const {
  return z_of(DensityObjective::evaluate_sum(pattern, scratch));
}

std::int64_t DensityObjective::evaluate_sum(const Pattern& pattern, ObjectiveScratch& scratch) const {
  blur_render(pattern, scratch);
  return blurred_sum(static_cast<DensityScratch&>(scratch));
}

std::int64_t DensityObjective::reference_sum(const ReferenceState& state) const {
  return static_cast<const DensityState&>(state).sum;
}

double DensityObjective::evaluate_mask(const std::vector<std::uint8_t>& mask) const {
  if (mask.size() != static_cast<std::size_t>(width_) * height_)
    throw std::invalid_argument("DensityObjective::evaluate_mask: the mask must have width x height pixels");
  DensityScratch s;
  s.mask.resize(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) s.mask[i] = mask[i] != 0;
  blur_mask(s);
  return z_of(blurred_sum(s));
}

std::unique_ptr<ReferenceState> DensityObjective::make_reference(const Pattern& reference,
                                                                 ObjectiveScratch& scratch) const {
  auto& s = static_cast<DensityScratch&>(scratch);
  auto state = std::make_unique<DensityState>();
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  state->cache.build(reference, shapes_, width_, height_, s.raster);
  state->count.assign(n + coverage::kSpanPad, 0);
  for (const auto& spans : state->cache.spans)
    for (const auto& sp : spans)
      coverage::add_to_span(state->count.data() + static_cast<std::size_t>(sp.y) * width_, sp.x0, sp.x1, 1);
  s.mask.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.mask[i] = state->count[i] > 0;
  s.rows.resize(n);
  state->blurred.resize(n + coverage::kSpanPad);  // slack for score_block()
  blur_rows(s.mask.data(), s.rows.data(), width_, 0, height_, taps_);
  blur_columns(s.rows.data(), state->blurred.data(), width_, height_, taps_);
  unblur_crisp(state->blurred.data(), [&](std::size_t i) { return state->count[i] > 0; });
  state->tiles.reset(width_, height_, kDensityTile, static_cast<double>(kDensityUnit));
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * width_ + x;
      const std::int64_t r = std::int64_t{target_[p]} - state->blurred[p];
      state->sum += std::abs(r);
      state->tiles.sum[static_cast<std::size_t>(state->tiles.index(x, y))] += r;
    }
  state->z = z_of(state->sum);
  return state;
}

void DensityObjective::prepare_screening(ReferenceState& state, ObjectiveScratch& scratch) const {
  auto& st = static_cast<DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  if (!st.lift.empty()) return;
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  auto sign = [&](std::size_t p) -> std::int8_t {
    const std::int64_t e = std::int64_t{target_[p]} - st.blurred[p];
    return static_cast<std::int8_t>((e > 0) - (e < 0));
  };
  std::vector<std::int8_t> blurred_sign(n);
  for (std::size_t p = 0; p < n; ++p) blurred_sign[p] = crisp_.empty() || !crisp_[p] ? sign(p) : 0;
  s.rows.resize(n);
  st.lift.resize(n);
  blur_rows(blurred_sign.data(), s.rows.data(), width_, 0, height_, taps_);
  blur_columns(s.rows.data(), st.lift.data(), width_, height_, taps_);
  if (crisp_.empty()) return;
  for (std::size_t p = 0; p < n; ++p)
    if (crisp_[p]) st.lift[p] += sign(p) * static_cast<std::int32_t>(kDensityUnit);
}

const ResidualTiles* DensityObjective::residual_tiles(const ReferenceState& state) const {
  return &static_cast<const DensityState&>(state).tiles;
}

double DensityObjective::z_divisor() const {
  return static_cast<double>(kDensityUnit) * static_cast<double>(width_) * height_;
}

double DensityObjective::z_of(std::int64_t sum) const {
  return std::clamp(static_cast<double>(sum) / DensityObjective::z_divisor(), 0.0, 1.0);
}

double DensityObjective::lower_bound() const { return std::numeric_limits<double>::quiet_NaN(); }

QualityReference DensityObjective::quality_reference() const {
  return {halftone_z(), "z_ht", false, "reached, not a bound"};
}

void DensityObjective::cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor,
                                    ObjectiveScratch& scratch, CellIndices& out) const {
  const double z = evaluate(pattern, scratch);
  const auto& b = static_cast<DensityScratch&>(scratch).blurred;
  std::vector<double> r(b.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    r[i] = static_cast<double>(target_[i] - b[i]) / static_cast<double>(kDensityUnit);
  DifferenceMap map;
  map.compute(width_, height_, r, z);
  out = compute_cell_indices(map, pattern, cell_size, instance_cell_factor);
}

}  // namespace lp
