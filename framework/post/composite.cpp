#include "framework/post/composite.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lp {

namespace {
void check(const Image& frame, const Image& layer, int channels) {
  if (frame.channels != 3 || layer.channels != channels || frame.width != layer.width || frame.height != layer.height)
    throw std::invalid_argument("composite: the layer does not match the frame's size or has the wrong channels");
}
}  // namespace

void composite_alpha_over(Image& frame, const Image& alpha, const std::array<float, 3>& colour) {
  check(frame, alpha, 1);
  const std::size_t n = static_cast<std::size_t>(frame.width) * 3;
  std::vector<float> colours(n);
  for (std::size_t j = 0; j < n; ++j) colours[j] = colour[j % 3];
  tbb::parallel_for(tbb::blocked_range<int>(0, frame.height, 16), [&](const tbb::blocked_range<int>& rows) {
    // The alpha spread to the frame's interleaved layout first, so the blend is one flat loop
    // the compiler vectorizes (a stride-3 loop over pixels does not).
    std::vector<float> spread(n);
    for (int y = rows.begin(); y < rows.end(); ++y) {
      float* f = frame.row(y);
      const float* a = alpha.row(y);
      for (int x = 0; x < frame.width; ++x) {
        // A blurred alpha can stray past [0, 1] by FFT rounding.
        const float ax = std::clamp(a[x], 0.0f, 1.0f);
        spread[3 * x] = spread[3 * x + 1] = spread[3 * x + 2] = ax;
      }
      for (std::size_t j = 0; j < n; ++j) f[j] += spread[j] * (colours[j] - f[j]);
    }
  });
}

void composite_premultiplied(Image& frame, const Image& layer, Blend blend) {
  check(frame, layer, 4);
  tbb::parallel_for(tbb::blocked_range<int>(0, frame.height, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      float* f = frame.row(y);
      const float* p = layer.row(y);
      for (int x = 0; x < frame.width; ++x) {
        const float* q = p + 4 * x;
        const float keep = 1.0f - std::clamp(q[3], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) {
          float& v = f[3 * x + c];
          v = blend == Blend::Over ? v * keep + q[c] : v + q[c];
        }
      }
    }
  });
}

}  // namespace lp
