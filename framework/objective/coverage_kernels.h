#pragma once
// The pixel loops of mean_abs, over one span of a row each, in integer guide units
// (guide_units.h). With w = U - 2 G per pixel (U = kGuideUnit), a binary render's value is
// z = (sum G + sum of w over covered pixels) / (U N), so a score only needs the covered pixels'
// w. Four SSE2 lanes (baseline x86-64); integer sums, so the lane order cannot change a result.
// Every buffer has kSpanPad elements of slack after its last pixel.
#include <algorithm>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp::coverage {

inline constexpr int kSpanPad = 8;

#if defined(__SSE2__)
inline std::int64_t hsum(__m128i v) {
  alignas(16) std::int32_t l[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(l), v);
  return static_cast<std::int64_t>(l[0]) + l[1] + l[2] + l[3];
}
#endif

// Sum of w[x] over x in [x0, x1) where st[x] != epoch; stamps those pixels (a full evaluation:
// the stamp makes a pixel that several instances cover count once). A span is at most 16384
// pixels, so no lane's sum (at most 4096 x 65535) leaves int32.
inline std::int64_t sum_unstamped(std::uint16_t* st, const std::int32_t* w, int x0, int x1, std::uint16_t epoch) {
  int x = x0;
  std::int64_t sum = 0;
#if defined(__SSE2__)
  const __m128i e = _mm_set1_epi16(static_cast<short>(epoch));
  __m128i acc0 = _mm_setzero_si128(), acc1 = _mm_setzero_si128();
  for (; x + 8 <= x1; x += 8) {
    const __m128i covered = _mm_cmpeq_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(st + x)), e);
    const __m128i w0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + x));
    const __m128i w1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + x + 4));
    acc0 = _mm_add_epi32(acc0, _mm_andnot_si128(_mm_unpacklo_epi16(covered, covered), w0));
    acc1 = _mm_add_epi32(acc1, _mm_andnot_si128(_mm_unpackhi_epi16(covered, covered), w1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(st + x), e);
  }
  sum = hsum(_mm_add_epi32(acc0, acc1));
#endif
  for (; x < x1; ++x) {
    sum += st[x] != epoch ? w[x] : 0;
    st[x] = epoch;
  }
  return sum;
}

// The change in the covered pixels' sum of w as runs alter the count: add(c, w, x0, x1, d) for a
// run [x0, x1) whose count changes by d != 0 adds w[x] where c[x] == 0 (d > 0: those pixels
// become covered) or subtracts it where c[x] == -d (d < 0: every instance covering them leaves).
// A small move's runs are slivers of a few pixels whose flips are unpredictable, so a run's last
// (or only) group of four is masked rather than branched on (reading up to three pixels past x1,
// within the padding), and the lanes are summed once, at the end. A lane gains at most
// ceil(run / 4) pixels' w (|w| <= 65535) per run, runs longer than kMaxRun are cut, so the lanes
// are spilled to the 64-bit total every so many runs, before any could pass 32767 pixels' worth.
class FlipSum {
 public:
  static constexpr int kMaxRun = 16384;
  // Runs are at most `longest` pixels (the frame's width).
  explicit FlipSum(int longest) {
#if defined(__SSE2__)
    runs_per_spill_ = std::max(1, kLanePixels / ((std::min(std::max(longest, 1), kMaxRun) + 3) / 4));
    left_ = runs_per_spill_;
#else
    (void)longest;
#endif
  }
  void add(const std::int32_t* c, const std::int32_t* w, int x0, int x1, std::int32_t d) {
    for (; x1 - x0 > kMaxRun; x0 += kMaxRun) add_run(c, w, x0, x0 + kMaxRun, d);
    add_run(c, w, x0, x1, d);
  }
  std::int64_t value() const {
#if defined(__SSE2__)
    return total_ + hsum(acc_);
#else
    return total_;
#endif
  }

 private:
  void add_run(const std::int32_t* c, const std::int32_t* w, int x0, int x1, std::int32_t d) {
#if defined(__SSE2__)
    if (--left_ < 0) {
      total_ += hsum(acc_);
      acc_ = _mm_setzero_si128();
      left_ = runs_per_spill_ - 1;
    }
    const __m128i v = _mm_set1_epi32(d > 0 ? 0 : -d), sign = _mm_set1_epi32(d > 0 ? 0 : -1);
    __m128i run = _mm_setzero_si128();
    int x = x0;
    for (; x + 4 <= x1; x += 4) {
      const __m128i hit = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + x)), v);
      run = _mm_add_epi32(run, _mm_and_si128(hit, _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + x))));
    }
    if (x < x1) {
      const __m128i keep = _mm_cmplt_epi32(_mm_set_epi32(3, 2, 1, 0), _mm_set1_epi32(x1 - x));
      const __m128i hit = _mm_and_si128(keep, _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + x)), v));
      run = _mm_add_epi32(run, _mm_and_si128(hit, _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + x))));
    }
    acc_ = _mm_add_epi32(acc_, _mm_sub_epi32(_mm_xor_si128(run, sign), sign));  // -run where d < 0
#else
    const std::int32_t v = d > 0 ? 0 : -d;
    std::int64_t run = 0;
    for (int x = x0; x < x1; ++x) run += c[x] == v ? w[x] : 0;
    total_ += d > 0 ? run : -run;
#endif
  }
#if defined(__SSE2__)
  static constexpr int kLanePixels = 32767;  // 32767 x 65535 < 2^31
  __m128i acc_ = _mm_setzero_si128();
  int runs_per_spill_ = 1, left_ = 1;
#endif
  std::int64_t total_ = 0;
};

// c[x] += v over [x0, x1): an instance counted into the reference's coverage.
inline void add_to_span(std::int32_t* c, int x0, int x1, std::int32_t v) {
  int x = x0;
#if defined(__SSE2__)
  const __m128i vv = _mm_set1_epi32(v);
  for (; x + 4 <= x1; x += 4) {
    __m128i* p = reinterpret_cast<__m128i*>(c + x);
    _mm_storeu_si128(p, _mm_add_epi32(_mm_loadu_si128(p), vv));
  }
#endif
  for (; x < x1; ++x) c[x] += v;
}

}  // namespace lp::coverage
