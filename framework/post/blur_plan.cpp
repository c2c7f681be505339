#include "framework/post/blur_plan.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "framework/post/fftw_planner.h"

namespace lp {

using namespace blur_detail;

SoftShadowBlur::Impl::~Impl() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  for (fftwf_plan p : {row_forward[0], row_forward[1], row_inverse[0], row_inverse[1]})
    if (p) fftwf_destroy_plan(p);
  for (int w = 0; w <= kBlock; ++w) {
    if (col_forward[w]) fftwf_destroy_plan(col_forward[w]);
    if (col_inverse[w]) fftwf_destroy_plan(col_inverse[w]);
  }
}

void SoftShadowBlur::Impl::make_plans() {
  auto line = fftw_alloc<float>(2 * line_stride);
  auto row = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(pitch[1]));
  auto block = fftw_alloc<fftwf_complex>(2 * static_cast<std::size_t>(ny) * kBlock);
  fftwf_complex* cline = reinterpret_cast<fftwf_complex*>(line.get());
  fftwf_complex* in = block.get();
  fftwf_complex* out = block.get() + static_cast<std::size_t>(ny) * kBlock;
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  // FFTW_ESTIMATE never touches the arrays and picks the same plan every time (blur.h).
  row_forward[0] = fftwf_plan_dft_r2c_1d(nx, line.get(), row.get(), FFTW_ESTIMATE);
  row_inverse[0] = fftwf_plan_dft_c2r_1d(nx, row.get(), line.get(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
  row_forward[1] = fftwf_plan_dft_1d(nx, cline, row.get(), FFTW_FORWARD, FFTW_ESTIMATE);
  row_inverse[1] = fftwf_plan_dft_1d(nx, row.get(), cline, FFTW_BACKWARD, FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
  bool ok = row_forward[0] && row_inverse[0] && row_forward[1] && row_inverse[1];
  const int n[1] = {ny};
  for (int w : {kBlock, block_width(0, blocks[0] - 1), block_width(1, blocks[1] - 1)}) {
    if (col_forward[w]) continue;
    // Each column contiguous, from the first half of the block scratch into the second and back:
    // out of place, FFTW transforms straight from the input (in place, it copies each column
    // into a buffer first, which cost a quarter of the column pass).
    col_forward[w] = fftwf_plan_many_dft(1, n, w, in, nullptr, 1, ny, out, nullptr, 1, ny, FFTW_FORWARD, FFTW_ESTIMATE);
    col_inverse[w] = fftwf_plan_many_dft(1, n, w, out, nullptr, 1, ny, in, nullptr, 1, ny, FFTW_BACKWARD,
                                         FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    ok = ok && col_forward[w] && col_inverse[w];
  }
  if (!ok)
    throw std::runtime_error("FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
}

// The padded kernel's row yp, its centre at (0, 0), wrapping around, so the product is a
// convolution centred on each pixel; the 1/(nx ny) that FFTW leaves out of the inverse is
// folded in here.
void SoftShadowBlur::Impl::kernel_line(const Image& kernel, int yp, float* line) const {
  const float scale = 1.0f / (static_cast<float>(nx) * static_cast<float>(ny));
  std::fill(line, line + nx, 0.0f);
  const int ky = (yp + cy) % ny;  // yp = (ky - cy) mod ny
  if (ky < kh)
    for (int kx = 0; kx < kw; ++kx) line[(kx - cx + nx) % nx] = kernel.at(kx, ky) * scale;
}

// Through the complex row plan at full width, whatever the frame's units: the half spectrum a
// real unit multiplies by is the first nx/2 + 1 columns of the same numbers, so a grey frame
// blurred as one real unit matches a 1-channel frame bit for bit, and one array serves both.
void SoftShadowBlur::Impl::kernel_spectrum(const Image& kernel) {
  const int stored = channels > 1 ? blocks[1] : blocks[0];
  auto rows = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * pitch[1]);
  tbb::parallel_for(tbb::blocked_range<int>(0, ny, 8), [&](const tbb::blocked_range<int>& range) {
    float* base = line_scratch.local().get();
    float* line = real_line(base, 0);
    fftwf_complex* cline = complex_line(base, 0);
    for (int yp = range.begin(); yp != range.end(); ++yp) {
      kernel_line(kernel, yp, line);
      for (int x = 0; x < nx; ++x) {
        cline[x][0] = line[x];
        cline[x][1] = 0.0f;
      }
      fftwf_execute_dft(row_forward[1], cline, row_of(rows.get(), yp, pitch[1]));
    }
  });
  const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
  if (real_kernel) {
    spectrum_real = fftw_alloc<float>(block_size * stored);
  } else {
    spectrum_complex = fftw_alloc<fftwf_complex>(block_size * stored);
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, stored, 1), [&](const tbb::blocked_range<int>& range) {
    fftwf_complex* scratch = block_scratch.local().get();
    for (int b = range.begin(); b != range.end(); ++b) {
      const int w = block_width(1, b);
      fftwf_complex* product = scratch + block_size;
      gather(scratch, b, w, [&](int yp) { return row_of(rows.get(), yp, pitch[1]); });
      fftwf_execute_dft(col_forward[w], scratch, product);
      const std::size_t count = static_cast<std::size_t>(ny) * w;
      if (real_kernel) {
        float* k = spectrum_real.get() + b * block_size;
        for (std::size_t j = 0; j < count; ++j) k[j] = product[j][0];
      } else {
        std::memcpy(spectrum_complex.get() + b * block_size, product, sizeof(fftwf_complex) * count);
      }
    }
  });
}

void SoftShadowBlur::Impl::make_constant_rows() {
  auto line = fftw_alloc<float>(2 * line_stride);
  for (int shape = 0; shape < 2; ++shape)
    constant_row[shape] = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(pitch[shape]));
  if (border.mode != BlurBorder::Constant) return;
  std::fill(line.get(), line.get() + nx, border.value);
  fftwf_execute_dft_r2c(row_forward[0], line.get(), constant_row[0].get());
  fftwf_complex* cline = reinterpret_cast<fftwf_complex*>(line.get());
  for (int x = 0; x < nx; ++x) cline[x][0] = cline[x][1] = border.value;
  fftwf_execute_dft(row_forward[1], cline, constant_row[1].get());
}

void SoftShadowBlur::Impl::reserve_work(const std::vector<Unit>& units) {
  if (work.size() < units.size()) {
    work.resize(units.size());
    work_size.resize(units.size(), 0);
  }
  for (std::size_t u = 0; u < units.size(); ++u) {
    const std::size_t need = static_cast<std::size_t>(height) * pitch[units[u].pair() ? 1 : 0];
    if (work_size[u] < need) {
      work[u] = huge_alloc<fftwf_complex>(need);
      work_size[u] = need;
    }
  }
}

}  // namespace lp
