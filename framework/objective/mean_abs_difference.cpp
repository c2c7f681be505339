#include "framework/objective/mean_abs_difference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp {

namespace {

// Sums wt[x] over x in [x0, x1) where st[x] != epoch, and stamps those pixels. Four fixed SIMD
// lanes (SSE2 is baseline x86-64): a plain loop stays scalar because of the conditional store,
// and the lane order depends only on the span, so results do not depend on the thread.
inline float accumulate_uncovered(std::uint32_t* st, const float* wt, int x0, int x1, std::uint32_t epoch) {
  int x = x0;
  float sum = 0.0f;
#if defined(__SSE2__)
  const __m128i e = _mm_set1_epi32(static_cast<int>(epoch));
  __m128 acc = _mm_setzero_ps();
  for (; x + 4 <= x1; x += 4) {
    __m128i stamps = _mm_loadu_si128(reinterpret_cast<const __m128i*>(st + x));
    __m128 seen = _mm_castsi128_ps(_mm_cmpeq_epi32(stamps, e));
    acc = _mm_add_ps(acc, _mm_andnot_ps(seen, _mm_loadu_ps(wt + x)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(st + x), e);
  }
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, acc);
  sum = (lanes[0] + lanes[2]) + (lanes[1] + lanes[3]);
#endif
  for (; x < x1; ++x) {
    sum += st[x] != epoch ? wt[x] : 0.0f;
    st[x] = epoch;
  }
  return sum;
}

}  // namespace

MeanAbsDifference::MeanAbsDifference(const Image& guide, ShapeSet shapes)
    : guide_(guide), shapes_(std::move(shapes)), width_(guide.width), height_(guide.height) {
  if (guide.channels != 1) throw std::invalid_argument("MeanAbsDifference: the guide must have one channel");
  weight_.resize(guide.pixel_count());
  for (std::size_t i = 0; i < weight_.size(); ++i) {
    weight_[i] = 1.0f - 2.0f * guide.data[i];
    sum_guide_ += guide.data[i];
  }
}

double MeanAbsDifference::evaluate(const Pattern& pattern, Scratch& s) const {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  if (s.stamp.size() != n) {
    s.stamp.assign(n, 0);
    s.epoch = 0;
  }
  if (++s.epoch == 0) {  // wrapped after 2^32 evaluations: old stamps would alias
    std::fill(s.stamp.begin(), s.stamp.end(), 0);
    s.epoch = 1;
  }
  const std::uint32_t epoch = s.epoch;
  double covered = 0.0;
  const int w = width_;
  auto span = [&](int y, int x0, int x1) {
    covered += accumulate_uncovered(s.stamp.data() + static_cast<std::size_t>(y) * w,
                                    weight_.data() + static_cast<std::size_t>(y) * w, x0, x1, epoch);
  };
  for (const auto& inst : pattern.instances)
    rasterize_instance(*shapes_[inst.shape], inst, width_, height_, s.raster, span);
  return std::clamp((sum_guide_ + covered) / static_cast<double>(n), 0.0, 1.0);
}

std::vector<std::uint8_t> render_mask(const Pattern& pattern, const ShapeSet& shapes, RasterScratch& scratch) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(pattern.width) * pattern.height, 0);
  const int w = pattern.width;
  auto span = [&](int y, int x0, int x1) {
    std::fill(mask.begin() + static_cast<std::ptrdiff_t>(y) * w + x0, mask.begin() + static_cast<std::ptrdiff_t>(y) * w + x1, 1);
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

}  // namespace lp
