#pragma once
// The pixel loops of mean_abs, over one span of a row each, in integer guide units
// (guide_units.h). With w = U - 2 G per pixel (U = kGuideUnit), a binary render's value is
// z = (sum G + sum of w over covered pixels) / (U N), so a score only needs the covered pixels'
// w. Four SSE2 lanes (baseline x86-64); integer sums, so the lane order cannot change a result.
// Every buffer has kSpanPad elements of slack after its last pixel.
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

// Sum of w[x] over x in [x0, x1) where c[x] == v: the pixels whose coverage flips when a run of
// a change takes v instances off them and adds none (mean_abs scores its other runs from prefix
// sums). Only a change of several instances has such runs, so this stays a plain loop.
[[gnu::noinline]] inline std::int64_t sum_where_count_is(const std::int32_t* c, const std::int32_t* w, int x0, int x1,
                                                         std::int32_t v) {
  std::int64_t sum = 0;
  for (int x = x0; x < x1; ++x) sum += c[x] == v ? w[x] : 0;
  return sum;
}

// c[x] += v over [x0, x1): an instance counted into the reference's coverage, or (unsigned, so it
// wraps) a constant added to a stretch of mean_abs's row prefix sums.
template <class T>
inline void add_to_span(T* c, int x0, int x1, T v) {
  static_assert(sizeof(T) == 4, "four 32-bit lanes");
  int x = x0;
#if defined(__SSE2__)
  const __m128i vv = _mm_set1_epi32(static_cast<int>(v));
  for (; x + 4 <= x1; x += 4) {
    __m128i* p = reinterpret_cast<__m128i*>(c + x);
    _mm_storeu_si128(p, _mm_add_epi32(_mm_loadu_si128(p), vv));
  }
#endif
  for (; x < x1; ++x) c[x] += v;
}

}  // namespace lp::coverage
