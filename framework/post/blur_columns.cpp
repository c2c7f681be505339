// Pass 2 of the blur (blur_plan.h describes all three): the columns, in blocks, multiplied by the
// kernel's spectrum.
#include "framework/post/blur_plan.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <utility>

namespace lp {

using namespace blur_detail;

// Pass 2: every column block of every unit, each an independent task.
void SoftShadowBlur::Impl::columns_pass(const std::vector<Unit>& units) {
  std::vector<std::pair<int, int>> tasks;  // (unit, block)
  for (std::size_t u = 0; u < units.size(); ++u)
    for (int b = 0; b < blocks[units[u].pair() ? 1 : 0]; ++b) tasks.emplace_back(static_cast<int>(u), b);
  const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
  const bool clamp = border.mode == BlurBorder::Clamp;
  const int core_end = pad_y + height, used = height + kh - 1;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      fftwf_complex* scratch = block_scratch.local().get();
                      fftwf_complex* product = scratch + block_size;
                      for (std::size_t task = range.begin(); task != range.end(); ++task) {
                        const int u = tasks[task].first, b = tasks[task].second;
                        const int shape = units[static_cast<std::size_t>(u)].pair() ? 1 : 0;
                        const int w = block_width(shape, b);
                        const std::size_t col = static_cast<std::size_t>(b) * kBlock;
                        fftwf_complex* rows = work[static_cast<std::size_t>(u)].get();
                        const int p = pitch[shape];
                        gather(scratch, b, w, [&](int yp) -> const fftwf_complex* {
                          if (yp >= pad_y && yp < core_end) return row_of(rows, yp - pad_y, p);
                          if (yp >= used) return nullptr;
                          if (!clamp) return constant_row[shape].get();
                          return row_of(rows, yp < pad_y ? 0 : height - 1, p);
                        });
                        fftwf_execute_dft(col_forward[w], scratch, product);
                        const std::size_t count = static_cast<std::size_t>(ny) * static_cast<std::size_t>(w);
                        float* __restrict t = &product[0][0];
                        if (real_kernel) {
                          const float* __restrict k = spectrum_real.get() + b * block_size;
                          for (std::size_t i = 0; i < count; ++i) {
                            t[2 * i] *= k[i];
                            t[2 * i + 1] *= k[i];
                          }
                        } else {
                          const float* __restrict k = &spectrum_complex[b * block_size][0];
                          for (std::size_t i = 0; i < 2 * count; i += 2) {
                            const float re = t[i] * k[i] - t[i + 1] * k[i + 1];
                            const float im = t[i] * k[i + 1] + t[i + 1] * k[i];
                            t[i] = re;
                            t[i + 1] = im;
                          }
                        }
                        fftwf_execute_dft(col_inverse[w], product, scratch);
                        // Only the frame's rows are kept; the padding rows' results are dropped here.
                        const std::size_t n = static_cast<std::size_t>(ny);
                        for (int y = 0; y < height; ++y) {
                          fftwf_complex* __restrict dst = row_of(rows, y, p) + col;
                          const fftwf_complex* src = scratch + y + pad_y;
                          for (int j = 0; j < w; ++j) {
                            dst[j][0] = src[j * n][0];
                            dst[j][1] = src[j * n][1];
                          }
                        }
                      }
                    });
}

}  // namespace lp
