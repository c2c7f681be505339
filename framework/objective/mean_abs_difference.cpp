#include "framework/objective/mean_abs_difference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp {

namespace {

constexpr std::size_t kPad = 8;  // slack after the stamp and weight buffers for the masked tail

// Sums wt[x] over x in [x0, x1) where st[x] != epoch, and stamps those pixels. Four fixed SIMD
// lanes (SSE2 is baseline x86-64): a plain loop stays scalar because of the conditional store,
// and the lane order depends only on the span, so results do not depend on the thread.
inline float accumulate_uncovered(std::uint16_t* st, const float* wt, int x0, int x1, std::uint16_t epoch) {
  int x = x0;
  float sum = 0.0f;
#if defined(__SSE2__)
  const __m128i e = _mm_set1_epi16(static_cast<short>(epoch));
  // Two accumulators: one add's latency would otherwise bound the loop.
  __m128 acc0 = _mm_setzero_ps(), acc1 = _mm_setzero_ps();
  for (; x + 8 <= x1; x += 8) {
    // Eight 16-bit stamps compared at once, widened to two 4-lane float masks.
    const __m128i covered = _mm_cmpeq_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(st + x)), e);
    acc0 = _mm_add_ps(acc0, _mm_andnot_ps(_mm_castsi128_ps(_mm_unpacklo_epi16(covered, covered)), _mm_loadu_ps(wt + x)));
    acc1 = _mm_add_ps(acc1, _mm_andnot_ps(_mm_castsi128_ps(_mm_unpackhi_epi16(covered, covered)), _mm_loadu_ps(wt + x + 4)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(st + x), e);
  }
  // The last 1..7 pixels as up to two 4-lane steps masked to the span: lanes past x1 keep their
  // stamp and add nothing. Both buffers are padded by kPad so these reads stay inside them.
  while (x < x1) {
    const __m128i lane = _mm_add_epi32(_mm_set1_epi32(x), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i in_span = _mm_cmpgt_epi32(_mm_set1_epi32(x1), lane);
    const __m128i in_span16 = _mm_packs_epi32(in_span, in_span);  // -1 / 0 per 16-bit lane
    const __m128i s0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(st + x));
    const __m128i covered = _mm_cmpeq_epi16(s0, e);
    const __m128 take = _mm_andnot_ps(_mm_castsi128_ps(_mm_unpacklo_epi16(covered, covered)), _mm_castsi128_ps(in_span));
    acc1 = _mm_add_ps(acc1, _mm_and_ps(take, _mm_loadu_ps(wt + x)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(st + x),
                     _mm_or_si128(_mm_and_si128(in_span16, e), _mm_andnot_si128(in_span16, s0)));
    x += 4;
  }
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, _mm_add_ps(acc0, acc1));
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
  weight_.assign(guide.pixel_count() + kPad, 0.0f);
  for (std::size_t i = 0; i < guide.pixel_count(); ++i) {
    weight_[i] = 1.0f - 2.0f * guide.data[i];
    sum_guide_ += guide.data[i];
  }
}

double MeanAbsDifference::evaluate(const Pattern& pattern, Scratch& s) const {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  if (s.stamp.size() != n + kPad) {
    s.stamp.assign(n + kPad, 0);
    s.epoch = 0;
  }
  if (++s.epoch == 0) {  // wrapped after 2^16 evaluations: old stamps would alias
    std::fill(s.stamp.begin(), s.stamp.end(), 0);
    s.epoch = 1;
  }
  const std::uint16_t epoch = s.epoch;
  double covered = 0.0;
  const int w = width_;
  std::uint16_t* const stamp = s.stamp.data();
  const float* const weight = weight_.data();
  // Spans are collected first, an instance at a time, and summed after: interleaved with the
  // rasterizer's per-row work, the span loop ran at about half its speed alone. Same spans, same
  // order, same sums.
  auto& spans = s.spans;
  auto collect = [&](int y, int x0, int x1) { spans.push_back({y, x0, x1}); };
  for (const auto& inst : pattern.instances) {
    spans.clear();
    rasterize_instance(*shapes_[inst.shape], inst, width_, height_, s.raster, collect);
    for (const auto& sp : spans) {
      const std::size_t row = static_cast<std::size_t>(sp.y) * w;
      covered += accumulate_uncovered(stamp + row, weight + row, sp.x0, sp.x1, epoch);
    }
  }
  return std::clamp((sum_guide_ + covered) / static_cast<double>(n), 0.0, 1.0);
}

std::vector<std::uint8_t> render_mask(const Pattern& pattern, const ShapeSet& shapes, RasterScratch& scratch) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(pattern.width) * pattern.height, 0);
  const int w = pattern.width;
  auto span = [&](int y, int x0, int x1) { fill_span_bytes(mask.data() + static_cast<std::size_t>(y) * w + x0, x1 - x0, 1); };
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
