#pragma once
// The pixel loops of density's change scoring (density_incremental.cpp), in exact integers.
//
// A change flips the binary render along segments of rows (+1 lit, -1 darkened). Blurred along
// its row, a segment of length L adds box_L * k, read from a table (SegmentBlurs). Every row so
// blurred, and every partial sum of one, lies in [-4096, 4096] (the taps sum to 4096),
// so it is held in int16 and the pass along columns (density_pair_rows.h) multiplies pairs of rows
// at once with SSE2's pmaddwd (8 products a vector, each at most 2^24, their sums within int32).
// Integer sums, so lanes and vector widths cannot change a result.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp::density_kernels {

// Row buffers are padded to a multiple of this many int16, so a vector never reads past one.
inline constexpr int kLanes16 = 8;

inline int padded(int n) { return (n + kLanes16 - 1) / kLanes16 * kLanes16; }

// p[0, n) = 0 for n a multiple of kLanes16 (a small buffer: vector stores, not a memset call).
inline void zero(std::int16_t* p, std::size_t n) {
#if defined(__SSE2__)
  for (std::size_t i = 0; i < n; i += kLanes16) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p + i), _mm_setzero_si128());
    asm volatile("" ::: "memory");  // else GCC makes this loop a memset call, slower for a few KB
  }
#else
  std::fill(p, p + n, std::int16_t{0});
#endif
}

// A flipped segment of a row blurred along it: box_L * k, L + 2r values, for each length L up to
// kMaxLength (a longer segment is added in pieces: the blur is linear), each zero-padded to whole
// vectors, so adding a segment is a few vector adds whatever r is.
class SegmentBlurs {
 public:
  static constexpr int kMaxLength = 64;

  SegmentBlurs() = default;
  explicit SegmentBlurs(const std::vector<std::int32_t>& taps) : r_(static_cast<int>(taps.size() / 2)) {
    start_.assign(kMaxLength + 2, 0);
    for (int L = 1; L <= kMaxLength; ++L) start_[L + 1] = start_[L] + padded(L + 2 * r_);
    values_.assign(static_cast<std::size_t>(start_[kMaxLength + 1]), 0);
    for (int L = 1; L <= kMaxLength; ++L)
      for (int j = 0; j < L + 2 * r_; ++j) {
        std::int32_t v = 0;  // sum over the segment's pixels t of k[j - r - t]
        for (int t = 0; t < L; ++t)
          if (j - t >= 0 && j - t <= 2 * r_) v += taps[static_cast<std::size_t>(j - t)];
        values_[static_cast<std::size_t>(start_[L] + j)] = static_cast<std::int16_t>(v);
      }
  }

  // fn(values, n, offset) for each piece of a segment of `length`: the piece's row blur (n int16,
  // a whole number of vectors, zeros past its L + 2r) belongs at `offset` pixels past a - r.
  template <class Fn>
  void for_each_piece(int length, Fn&& fn) const {
    for (int offset = 0; length > 0; length -= kMaxLength, offset += kMaxLength) {
      const int L = std::min(length, kMaxLength);
      fn(values_.data() + start_[L], start_[L + 1] - start_[L], offset);
    }
  }

 private:
  int r_ = 0;
  std::vector<int> start_;  // start_[L]: where length L's values begin
  std::vector<std::int16_t> values_;
};

#if defined(__SSE2__)
inline __m128i abs_epi32(__m128i v) {
  const __m128i sign = _mm_srai_epi32(v, 31);
  return _mm_sub_epi32(_mm_xor_si128(v, sign), sign);
}
#endif

// Sum over a block of `rows` rows of `n` pixels of |t - (b + d)| - |t - b|: how density's sum
// moves when the blurred render b takes the blurred change d (t and b rows `width` apart, d rows
// `stride` >= n apart). A row's last values are copied into one vector with zeros past the row
// (adding |0 - 0| - |0| = 0), so nothing past a row is read. |t|, |b|
// and |d| are at most 2^24, so a lane holds 64 terms before its sum is widened.
inline std::int64_t score_block(const std::int32_t* t, const std::int32_t* b, std::ptrdiff_t width,
                                const std::int32_t* d, std::ptrdiff_t stride, int n, int rows) {
  std::int64_t sum = 0;
#if defined(__SSE2__)
  const int full = n / 4, tail = n % 4;
  const __m128i tail_mask = _mm_cmplt_epi32(_mm_setr_epi32(0, 1, 2, 3), _mm_set1_epi32(tail));
  __m128i acc = _mm_setzero_si128();
  int held = 0;  // terms in each lane of acc
  auto flush = [&] {
    alignas(16) std::int32_t l[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(l), acc);
    sum += static_cast<std::int64_t>(l[0]) + l[1] + l[2] + l[3];
    acc = _mm_setzero_si128(), held = 0;
  };
  auto term = [&](const std::int32_t* tx, const std::int32_t* bx, __m128i dv) {
    const __m128i e = _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tx)),
                                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(bx)));
    acc = _mm_add_epi32(acc, _mm_sub_epi32(abs_epi32(_mm_sub_epi32(e, dv)), abs_epi32(e)));
  };
  for (int y = 0; y < rows; ++y, t += width, b += width, d += stride) {
    for (int i = 0; i < full;) {  // in runs that keep each lane within 64 terms
      if (held == 64) flush();
      const int end = std::min(full, i + 64 - held);
      held += end - i;
      for (; i < end; ++i) term(t + 4 * i, b + 4 * i, _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + 4 * i)));
    }
    if (tail) {
      if (held == 64) flush();
      // The row's last values, copied: a vector load of t or b there could read past the frame's
      // end (ASan found a state without the slack); the lanes past the row are 0 in t, b and d.
      alignas(16) std::int32_t tl[4] = {0, 0, 0, 0}, bl[4] = {0, 0, 0, 0}, dl[4] = {0, 0, 0, 0};
      for (int k = 0; k < tail; ++k) tl[k] = t[4 * full + k], bl[k] = b[4 * full + k], dl[k] = d[4 * full + k];
      term(tl, bl, _mm_and_si128(tail_mask, _mm_load_si128(reinterpret_cast<const __m128i*>(dl))));
      ++held;
    }
  }
  flush();
#else
  for (int y = 0; y < rows; ++y, t += width, b += width, d += stride)
    for (int x = 0; x < n; ++x) {
      const std::int64_t e = std::int64_t{t[x]} - b[x];
      sum += std::llabs(e - d[x]) - std::llabs(e);
    }
#endif
  return sum;
}

// Sum over n pixels of |e - d| - |e| + sign(e) d, e = t - b: what the first-order bound -sign(e) d
// leaves out of |e - d| - |e|, never negative. d holds n values rounded up to 4; lanes past n are
// masked, so t and b are read no further than the row's last values (copied, as score_block does).
inline std::int64_t first_order_gap(const std::int32_t* t, const std::int32_t* b, const std::int32_t* d, int n) {
  std::int64_t sum = 0;
#if defined(__SSE2__)
  const int full = n / 4, tail = n % 4;
  auto term = [](const std::int32_t* tx, const std::int32_t* bx, __m128i dv) {
    const __m128i e = _mm_sub_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(tx)),
                                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(bx)));
    const __m128i zero = _mm_setzero_si128();
    const __m128i signed_d =
        _mm_sub_epi32(_mm_and_si128(_mm_cmpgt_epi32(e, zero), dv), _mm_and_si128(_mm_cmpgt_epi32(zero, e), dv));
    return _mm_add_epi32(_mm_sub_epi32(abs_epi32(_mm_sub_epi32(e, dv)), abs_epi32(e)), signed_d);
  };
  // Each term is at most 2 |d| <= 2^25: 32 a lane before the sum is widened.
  auto widen = [&](__m128i acc) {
    alignas(16) std::int32_t l[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(l), acc);
    sum += static_cast<std::int64_t>(l[0]) + l[1] + l[2] + l[3];
  };
  for (int i = 0; i < full;) {
    __m128i acc = _mm_setzero_si128();
    for (const int end = std::min(full, i + 32); i < end; ++i)
      acc =
          _mm_add_epi32(acc, term(t + 4 * i, b + 4 * i, _mm_loadu_si128(reinterpret_cast<const __m128i*>(d + 4 * i))));
    widen(acc);
  }
  if (tail) {
    alignas(16) std::int32_t tl[4] = {0, 0, 0, 0}, bl[4] = {0, 0, 0, 0}, dl[4] = {0, 0, 0, 0};
    for (int k = 0; k < tail; ++k) tl[k] = t[4 * full + k], bl[k] = b[4 * full + k], dl[k] = d[4 * full + k];
    widen(term(tl, bl, _mm_load_si128(reinterpret_cast<const __m128i*>(dl))));
  }
#else
  for (int x = 0; x < n; ++x) {
    const std::int64_t e = std::int64_t{t[x]} - b[x];
    sum += std::llabs(e - d[x]) - std::llabs(e) + (e > 0 ? d[x] : e < 0 ? -std::int64_t{d[x]} : 0);
  }
#endif
  return sum;
}

}  // namespace lp::density_kernels
