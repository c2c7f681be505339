#pragma once
// The pass along columns of density's change scoring (density_incremental.cpp), on row-blurred
// flips stored two rows to a *pair row*: pixel x of block rows 2q and 2q + 1 are the int16 at
// [2x] and [2x + 1] of pair row q. One load then holds 4 pixels of both rows, which pmaddwd
// multiplies by the rows' two taps at once: 8 products for a load, a multiply and an add, where
// separate rows need two loads and an unpack more (the column pass is most of a move's cost).
// Integer sums throughout, so lanes, widths and the order of rows cannot change a result.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framework/objective/density_kernels.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp::density_kernels {

// The taps of every window of rows an output row can see, as pmaddwd pairs each repeated over
// four int32 lanes, made once (per output row they cost as much as a narrow row's pass). A window
// whose first row takes tap s takes get(s, false) when that row is the first of its pair row:
// pairs (k[s + 2p], k[s + 2p + 1]); get(s, true) when it is the second: pairs (k[s + 2p - 1],
// k[s + 2p]) with k[s - 1] read as 0 (the pair row's first row is outside the window). Taps past
// 2r are 0, so a window's last pair may reach one row past its end: that row is a zero row or
// takes tap 0.
class TapPairTables {
 public:
  TapPairTables() = default;
  explicit TapPairTables(const std::vector<std::int32_t>& taps) : r_(static_cast<int>(taps.size() / 2)), per_(r_ + 1) {
    const int n = 2 * r_ + 1;
    auto k = [&](int i) {
      return i >= 0 && i < n ? static_cast<std::uint32_t>(taps[static_cast<std::size_t>(i)]) & 0xffffu : 0u;
    };
    values_.assign(static_cast<std::size_t>(n) * 2 * per_ * 4, 0);
    for (int s = 0; s < n; ++s)
      for (int p = 0; p < per_; ++p)
        for (int i = 0; i < 4; ++i) {
          values_[index(s, false, p) + i] = static_cast<std::int32_t>(k(s + 2 * p) | k(s + 2 * p + 1) << 16);
          values_[index(s, true, p) + i] = static_cast<std::int32_t>(k(s + 2 * p - 1) | k(s + 2 * p) << 16);
        }
  }
  const std::int32_t* get(int s, bool shifted) const { return values_.data() + index(s, shifted, 0); }

 private:
  std::size_t index(int s, bool shifted, int p) const {
    return ((static_cast<std::size_t>(s) * 2 + shifted) * per_ + p) * 4;
  }
  int r_ = 0, per_ = 0;
  std::vector<std::int32_t> values_;
};

// Adds the row blur of a flipped segment (SegmentBlurs' values for its length) into one row of a
// pair row: `at` points at pixel a - r of the pair row, `second` says which of its rows.
// Writes up to 2 (b + r + kLanes16 - 1) int16 past pixel a - r's first, as SegmentBlurs::add.
inline void add_segment_to_pair_row(const SegmentBlurs& blurs, std::int16_t* at, bool second, int length, int s) {
  blurs.for_each_piece(length, [&](const std::int16_t* v, int n, int offset) {
    std::int16_t* o = at + 2 * offset;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (int i = 0; i < n; i += kLanes16, o += 2 * kLanes16) {
      __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(v + i));
      if (s < 0) w = _mm_sub_epi16(zero, w);
      const __m128i lo = second ? _mm_unpacklo_epi16(zero, w) : _mm_unpacklo_epi16(w, zero);
      const __m128i hi = second ? _mm_unpackhi_epi16(zero, w) : _mm_unpackhi_epi16(w, zero);
      auto* a = reinterpret_cast<__m128i*>(o);
      _mm_storeu_si128(a, _mm_add_epi16(_mm_loadu_si128(a), lo));
      _mm_storeu_si128(a + 1, _mm_add_epi16(_mm_loadu_si128(a + 1), hi));
    }
#else
    for (int i = 0; i < n; ++i) o[2 * i + second] = static_cast<std::int16_t>(o[2 * i + second] + s * v[i]);
#endif
  });
}

#if defined(__SSE2__)
// a += (the 8 int16 at p) pmaddwd k. In asm because GCC 12 computes the sum in the load's register
// and copies it back to a's every time (5 instructions of 17 per pair row and 16 pixels); the
// instructions are the ones the intrinsics name, so the result is the same.
inline void madd_add(__m128i& a, const std::int16_t* p, __m128i k) {
  __m128i t = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
#if defined(__GNUC__)
  asm("pmaddwd %2, %1\n\tpaddd %1, %0" : "+x"(a), "+x"(t) : "x"(k));
#else
  a = _mm_add_epi32(a, _mm_madd_epi16(t, k));
#endif
}

// 8 Blocks pixels of one output row: pair rows from `pr` (at the block's first pixel), `pstride`
// int16 apart, times `npairs` tap pairs `kk`; pixels 4j to 4j + 3 land in out[j]. The sums are
// kept in named locals: an array element bound to an asm operand made GCC keep the array on the
// stack, a load and a store per pair row.
template <int Blocks>
inline void column_pairs(__m128i (&out)[2 * Blocks], const std::int16_t* pr, std::ptrdiff_t pstride, const __m128i* kk,
                         int npairs) {
  static_assert(Blocks == 1 || Blocks == 2);
  __m128i a0 = _mm_setzero_si128(), a1 = a0, a2 = a0, a3 = a0;
  for (int p = 0; p < npairs; ++p, pr += pstride) {
    const __m128i k = _mm_loadu_si128(kk + p);
    madd_add(a0, pr, k);
    madd_add(a1, pr + 8, k);
    if constexpr (Blocks == 2) {
      madd_add(a2, pr + 16, k);
      madd_add(a3, pr + 24, k);
    }
  }
  out[0] = a0, out[1] = a1;
  if constexpr (Blocks == 2) out[2] = a2, out[3] = a3;
}

inline __m128i abs32(__m128i v) {
  const __m128i sign = _mm_srai_epi32(v, 31);
  return _mm_sub_epi32(_mm_xor_si128(v, sign), sign);
}

// acc += |e - d| - |e| for e = t - b, 4 pixels (|d - e| is |e - d|: no copy of e). In asm as
// madd_add(): GCC 12 spills a third of the terms to the stack when it schedules four at once.
inline void add_change_term(__m128i& acc, const std::int32_t* t, const std::int32_t* b, __m128i d) {
#if defined(__GNUC__)
  __m128i e, s;
  asm("movdqu %4, %1\n\t"
      "movdqu %5, %2\n\t"
      "psubd %2, %1\n\t"  // e = t - b
      "psubd %1, %3\n\t"  // d = d - e
      "movdqa %3, %2\n\t"
      "psrad $31, %2\n\t"
      "pxor %2, %3\n\t"
      "psubd %2, %3\n\t"  // d = |d - e|
      "paddd %3, %0\n\t"
      "movdqa %1, %2\n\t"
      "psrad $31, %2\n\t"
      "pxor %2, %1\n\t"
      "psubd %2, %1\n\t"  // e = |e|
      "psubd %1, %0"
      : "+x"(acc), "=&x"(e), "=&x"(s), "+x"(d)
      : "m"(*reinterpret_cast<const __m128i*>(t)), "m"(*reinterpret_cast<const __m128i*>(b)));
#else
  const __m128i e = _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t)),
                                  _mm_loadu_si128(reinterpret_cast<const __m128i*>(b)));
  acc = _mm_sub_epi32(_mm_add_epi32(acc, abs32(_mm_sub_epi32(d, e))), abs32(e));
#endif
}

// acc's four int32 lanes, sign-extended, added to the two int64 lanes of sum.
inline __m128i widen_add(__m128i sum, __m128i acc) {
  const __m128i sign = _mm_srai_epi32(acc, 31);
  return _mm_add_epi64(sum, _mm_add_epi64(_mm_unpacklo_epi32(acc, sign), _mm_unpackhi_epi32(acc, sign)));
}
#endif

// The blurred change of one output row of n pixels, from its window of pair rows (column_pairs'
// arguments), into dst[0, n) (dst has room for n rounded up to 8).
inline void column_row(std::int32_t* dst, const std::int16_t* pr, std::ptrdiff_t pstride, const std::int32_t* pairs,
                       int npairs, int n) {
#if defined(__SSE2__)
  const auto* kk = reinterpret_cast<const __m128i*>(pairs);
  for (int x = 0; x < n; x += 8) {
    __m128i v[2];
    column_pairs<1>(v, pr + 2 * x, pstride, kk, npairs);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x), v[0]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + x + 4), v[1]);
  }
#else
  for (int x = 0; x < n; ++x) {
    std::int32_t v = 0;
    for (int p = 0; p < npairs; ++p) {
      const std::int16_t* q = pr + p * pstride + 2 * x;
      v += static_cast<std::int16_t>(pairs[4 * p] & 0xffff) * q[0] +
           static_cast<std::int16_t>(pairs[4 * p] >> 16) * q[1];
    }
    dst[x] = v;
  }
#endif
}

// Sum over one output row's n pixels of |t - (b + d)| - |t - b|, d its blurred change made as
// column_row() makes it but never stored. t and b may be read up to 7 values past n (the frame's
// buffers have that slack; what lies there is scored against d = 0, adding 0). |d| <= 2^24, so a
// lane holds 127 terms before it is widened: every 16 steps of 16 pixels (4 terms a lane each).
inline std::int64_t column_score_row(const std::int16_t* pr, std::ptrdiff_t pstride, const std::int32_t* pairs,
                                     int npairs, const std::int32_t* t, const std::int32_t* b, int n) {
#if defined(__SSE2__)
  const auto* kk = reinterpret_cast<const __m128i*>(pairs);
  __m128i sum = _mm_setzero_si128();
  int x = 0;
  while (x + 16 <= n) {
    __m128i acc = _mm_setzero_si128();
    for (const int end = std::min(n - 15, x + 16 * 16); x < end; x += 16) {
      __m128i d[4];
      column_pairs<2>(d, pr + 2 * x, pstride, kk, npairs);
      for (int j = 0; j < 4; ++j) add_change_term(acc, t + x + 4 * j, b + x + 4 * j, d[j]);
    }
    sum = widen_add(sum, acc);
  }
  for (; x < n; x += 8) {  // the last 1 to 15 pixels, lanes past n masked to d = 0
    __m128i d[2];
    column_pairs<1>(d, pr + 2 * x, pstride, kk, npairs);
    const __m128i left = _mm_set1_epi32(n - x);
    d[0] = _mm_and_si128(d[0], _mm_cmpgt_epi32(left, _mm_setr_epi32(0, 1, 2, 3)));
    d[1] = _mm_and_si128(d[1], _mm_cmpgt_epi32(left, _mm_setr_epi32(4, 5, 6, 7)));
    __m128i acc = _mm_setzero_si128();
    add_change_term(acc, t + x, b + x, d[0]);
    add_change_term(acc, t + x + 4, b + x + 4, d[1]);
    sum = widen_add(sum, acc);
  }
  return _mm_cvtsi128_si64(sum) + _mm_cvtsi128_si64(_mm_unpackhi_epi64(sum, sum));
#else
  std::int64_t sum = 0;
  std::vector<std::int32_t> d(static_cast<std::size_t>(n));
  column_row(d.data(), pr, pstride, pairs, npairs, n);
  for (int x = 0; x < n; ++x) {
    const std::int64_t e = std::int64_t{t[x]} - b[x];
    sum += std::llabs(e - d[static_cast<std::size_t>(x)]) - std::llabs(e);
  }
  return sum;
#endif
}

}  // namespace lp::density_kernels
