#include "framework/post/blur_reference.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace lp {

Image convolve_direct(const Image& frame, const Image& kernel, BorderRule border) {
  if (kernel.channels != 1 || kernel.width < 1 || kernel.height < 1)
    throw std::invalid_argument("convolve_direct: the kernel must be a non-empty 1-channel image");
  const int w = frame.width, h = frame.height, ch = frame.channels;
  const int kw = kernel.width, kh = kernel.height, cx = kw / 2, cy = kh / 2;
  // out(x, y) = sum K(i, j) in(x - (i - cx), y - (j - cy)); a padded planar copy per channel keeps
  // the inner loop a contiguous multiply-add over a row (zero taps, the disk's corners, skipped).
  const int left = kw - 1 - cx, top = kh - 1 - cy;
  const int pw = w + kw - 1, ph = h + kh - 1;
  auto sample = [&](int x, int y, int c) {
    if (border.mode == BlurBorder::Constant && (x < 0 || x >= w || y < 0 || y >= h)) return border.value;
    return frame.at(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1), c);
  };
  Image out(w, h, ch);
  std::vector<float> pad(static_cast<std::size_t>(pw) * ph);
  for (int c = 0; c < ch; ++c) {
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) pad[static_cast<std::size_t>(y) * pw + x] = sample(x - left, y - top, c);
    tbb::parallel_for(tbb::blocked_range<int>(0, h, 4), [&](const tbb::blocked_range<int>& range) {
      std::vector<double> acc(static_cast<std::size_t>(w));
      for (int y = range.begin(); y != range.end(); ++y) {
        std::fill(acc.begin(), acc.end(), 0.0);
        for (int j = 0; j < kh; ++j) {
          // Padded row of in(., y - (j - cy)) is y - (j - cy) + top.
          const float* prow = pad.data() + static_cast<std::size_t>(y - j + cy + top) * pw;
          for (int i = 0; i < kw; ++i) {
            const double k = kernel.at(i, j);
            if (k == 0.0) continue;
            const float* p = prow + (left + cx - i);
            for (int x = 0; x < w; ++x) acc[static_cast<std::size_t>(x)] += k * p[x];
          }
        }
        for (int x = 0; x < w; ++x) out.at(x, y, c) = static_cast<float>(acc[static_cast<std::size_t>(x)]);
      }
    });
  }
  return out;
}

}  // namespace lp
