#pragma once
// Floyd-Steinberg error diffusion in serpentine rows, the quantizer given by the caller: density's
// reference halftone (pixels lit or dark, in exact integers) and local_search's guide start
// (instances per cell, in doubles) walk the same way and differ only in what a value becomes.
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace lp {

// For each cell p of a width x height grid, row by row (even rows left to right, odd rows back),
// calls quantize(p, v) with v = value(p) plus the error diffused into p, and spreads v minus what
// it returns (7/16 ahead, 3/16, 5/16, 1/16 on the next row). Integers are split exactly (the
// last share takes the remainder), so no error is lost; doubles split each share alone.
template <class T, class Value, class Quantize>
void serpentine_diffuse(int width, int height, Value value, Quantize quantize) {
  std::vector<T> cur(static_cast<std::size_t>(width) + 2, T{0}), next(cur.size(), T{0});
  for (int y = 0; y < height; ++y) {
    const bool ltr = y % 2 == 0;
    const int dir = ltr ? 1 : -1;
    for (int i = 0; i < width; ++i) {
      const int x = ltr ? i : width - 1 - i;
      const std::size_t p = static_cast<std::size_t>(y) * width + x;
      const T v = static_cast<T>(value(p)) + cur[static_cast<std::size_t>(x) + 1];
      const T e = v - static_cast<T>(quantize(p, v));
      T a, b, c, d;
      if constexpr (std::is_integral_v<T>) {
        a = e * 7 / 16, b = e * 3 / 16, c = e * 5 / 16, d = e - a - b - c;
      } else {
        a = e * 7 / 16, b = e * 3 / 16, c = e * 5 / 16, d = e * 1 / 16;
      }
      cur[static_cast<std::size_t>(x + dir) + 1] += a;
      next[static_cast<std::size_t>(x - dir) + 1] += b;
      next[static_cast<std::size_t>(x) + 1] += c;
      next[static_cast<std::size_t>(x + dir) + 1] += d;
    }
    cur.swap(next);
    std::fill(next.begin(), next.end(), T{0});
  }
}

}  // namespace lp
