#pragma once
// The blur's memory (framework/post/blur_plan.h): FFTW-aligned and huge-page buffers owned by
// unique_ptr, and the one-read de-interleave of a frame row into per-channel lines. Internal to
// framework/post; not part of the public blur.h.
#include <fftw3.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

namespace lp::blur_detail {

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};
template <class T>
using FftwBuffer = std::unique_ptr<T[], FftwFree>;

// Large arrays read down their columns (the spectra) on 2 MB pages where the kernel allows: the
// column pass touches every row of a block, and on 4 KB pages each row is a TLB miss.
struct HugeFree {
  void operator()(void* p) const { std::free(p); }
};
template <class T>
using HugeBuffer = std::unique_ptr<T[], HugeFree>;

template <class T>
HugeBuffer<T> huge_alloc(std::size_t n) {
  constexpr std::size_t kHuge = std::size_t{1} << 21;
  const std::size_t bytes = (sizeof(T) * std::max<std::size_t>(n, 1) + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, bytes);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);  // a hint: without it (or refused) only slower
#endif
  std::memset(p, 0, bytes);
  return HugeBuffer<T>(static_cast<T*>(p));
}

template <class T>
FftwBuffer<T> fftw_alloc(std::size_t n) {
  T* p = static_cast<T*>(fftwf_malloc(sizeof(T) * std::max<std::size_t>(n, 1)));
  if (!p) throw std::bad_alloc();
  std::memset(static_cast<void*>(p), 0, sizeof(T) * std::max<std::size_t>(n, 1));
  return FftwBuffer<T>(p);
}

inline std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

// One read of an interleaved row: channel c goes to lines[c][0, width). Spelled out per channel
// count with restrict pointers so that the compiler keeps them in registers and vectorises.
template <int CH>
void deinterleave(const float* __restrict src, float* const* lines, int width) {
  if constexpr (CH == 1) {
    std::memcpy(lines[0], src, sizeof(float) * static_cast<std::size_t>(width));
  } else if constexpr (CH == 2) {
    float* __restrict a = lines[0];
    float* __restrict b = lines[1];
    for (int x = 0; x < width; ++x) {
      a[x] = src[2 * x];
      b[x] = src[2 * x + 1];
    }
  } else if constexpr (CH == 3) {
    float* __restrict a = lines[0];
    float* __restrict b = lines[1];
    float* __restrict c = lines[2];
    for (int x = 0; x < width; ++x) {
      a[x] = src[3 * x];
      b[x] = src[3 * x + 1];
      c[x] = src[3 * x + 2];
    }
  } else {
    float* __restrict a = lines[0];
    float* __restrict b = lines[1];
    float* __restrict c = lines[2];
    float* __restrict d = lines[3];
    for (int x = 0; x < width; ++x) {
      a[x] = src[4 * x];
      b[x] = src[4 * x + 1];
      c[x] = src[4 * x + 2];
      d[x] = src[4 * x + 3];
    }
  }
}

}  // namespace lp::blur_detail
