// Frequency-domain convolution, hand-split into 1-D passes so that TBB can run them and the
// result does not depend on the thread count (see blur.h):
//   1. rows: pad each row by the border rule into a scratch line, r2c into the spectrum array;
//   2. columns, in blocks of kBlock adjacent frequencies: copy the block out (contiguous, so the
//      strided column walk happens once), c2c forward, multiply by the kernel's spectrum, c2c
//      inverse, copy back; the block stays in cache through all three steps;
//   3. rows again, only those that survive the crop: c2r, crop into the frame.
// The kernel's spectrum goes through passes 1 and 2 (forward only) with the same plans, once.
#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "framework/post/blur.h"
#include "framework/post/fftw_planner.h"

namespace lp {

namespace {

constexpr int kBlock = 16;  // complex columns per block: 128 bytes, keeps every block start aligned

struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};
template <class T>
using FftwBuffer = std::unique_ptr<T[], FftwFree>;

template <class T>
FftwBuffer<T> fftw_alloc(std::size_t n) {
  T* p = static_cast<T*>(fftwf_malloc(sizeof(T) * std::max<std::size_t>(n, 1)));
  if (!p) throw std::bad_alloc();
  std::memset(static_cast<void*>(p), 0, sizeof(T) * std::max<std::size_t>(n, 1));
  return FftwBuffer<T>(p);
}

}  // namespace

struct SoftShadowBlur::Impl {
  int width = 0, height = 0, channels = 0;
  int kw = 0, kh = 0, cx = 0, cy = 0;  // kernel size and centre
  int pad_x = 0, pad_y = 0;            // frame offset inside the padded array
  int nx = 0, ny = 0;                  // padded (FFT) size
  int pitch = 0;                       // complex values per spectrum row: nx/2+1 rounded up to kBlock
  BorderRule border;
  bool identity = false;

  FftwBuffer<fftwf_complex> spectrum;  // kernel spectrum, scaled by 1/(nx ny)
  FftwBuffer<fftwf_complex> work;
  fftwf_plan row_forward = nullptr, row_inverse = nullptr, col_forward = nullptr, col_inverse = nullptr;

  ~Impl() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : {row_forward, row_inverse, col_forward, col_inverse})
      if (p) fftwf_destroy_plan(p);
  }

  fftwf_complex* spectrum_row(fftwf_complex* base, int y) const {
    return base + static_cast<std::size_t>(y) * static_cast<std::size_t>(pitch);
  }

  void make_plans() {
    auto line = fftw_alloc<float>(static_cast<std::size_t>(nx));
    auto block = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * kBlock);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // FFTW_ESTIMATE never touches the arrays and picks the same plan every time (blur.h).
    row_forward = fftwf_plan_dft_r2c_1d(nx, line.get(), work.get(), FFTW_ESTIMATE);
    row_inverse = fftwf_plan_dft_c2r_1d(nx, work.get(), line.get(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    const int n[1] = {ny};
    col_forward = fftwf_plan_many_dft(1, n, kBlock, block.get(), nullptr, kBlock, 1, block.get(), nullptr, kBlock, 1,
                                      FFTW_FORWARD, FFTW_ESTIMATE);
    col_inverse = fftwf_plan_many_dft(1, n, kBlock, block.get(), nullptr, kBlock, 1, block.get(), nullptr, kBlock, 1,
                                      FFTW_BACKWARD, FFTW_ESTIMATE);
    if (!row_forward || !row_inverse || !col_forward || !col_inverse)
      throw std::runtime_error("FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
  }

  // Pass 1 for any real padded array: fill(yp, line) writes padded row yp into `line` (nx floats).
  template <class Fill>
  void forward_rows(fftwf_complex* dst, Fill&& fill) const {
    tbb::parallel_for(tbb::blocked_range<int>(0, ny, 8), [&](const tbb::blocked_range<int>& range) {
      auto line = fftw_alloc<float>(static_cast<std::size_t>(nx));
      for (int yp = range.begin(); yp != range.end(); ++yp) {
        fill(yp, line.get());
        fftwf_execute_dft_r2c(row_forward, line.get(), spectrum_row(dst, yp));
      }
    });
  }

  // Pass 2: forward column transforms of `dst`, then (if `multiply`) the product with the kernel
  // spectrum and the inverse transforms.
  void columns(fftwf_complex* dst, bool multiply) const {
    const int blocks = pitch / kBlock;
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& range) {
      auto block = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * kBlock);
      for (int b = range.begin(); b != range.end(); ++b) {
        const std::size_t col = static_cast<std::size_t>(b) * kBlock;
        for (int y = 0; y < ny; ++y)
          std::memcpy(block[static_cast<std::size_t>(y) * kBlock], spectrum_row(dst, y) + col, sizeof(fftwf_complex) * kBlock);
        fftwf_execute_dft(col_forward, block.get(), block.get());
        if (multiply) {
          for (int y = 0; y < ny; ++y) {
            const fftwf_complex* k = spectrum_row(spectrum.get(), y) + col;
            fftwf_complex* v = block.get() + static_cast<std::size_t>(y) * kBlock;
            for (int i = 0; i < kBlock; ++i) {
              const float re = v[i][0] * k[i][0] - v[i][1] * k[i][1];
              const float im = v[i][0] * k[i][1] + v[i][1] * k[i][0];
              v[i][0] = re;
              v[i][1] = im;
            }
          }
          fftwf_execute_dft(col_inverse, block.get(), block.get());
        }
        for (int y = 0; y < ny; ++y)
          std::memcpy(spectrum_row(dst, y) + col, block[static_cast<std::size_t>(y) * kBlock], sizeof(fftwf_complex) * kBlock);
      }
    });
  }

  void kernel_spectrum(const Image& kernel) {
    spectrum = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * pitch);
    // The kernel's centre goes to (0, 0), wrapping around, so the product is a convolution
    // centred on each pixel; the 1/(nx ny) that FFTW leaves out of the inverse is folded in here.
    const float scale = 1.0f / (static_cast<float>(nx) * static_cast<float>(ny));
    forward_rows(spectrum.get(), [&](int yp, float* line) {
      std::fill(line, line + nx, 0.0f);
      const int ky = (yp + cy) % ny;  // yp = (ky - cy) mod ny
      if (ky >= kh) return;
      for (int kx = 0; kx < kw; ++kx) line[(kx - cx + nx) % nx] = kernel.at(kx, ky) * scale;
    });
    columns(spectrum.get(), false);
  }

  void pad_row(const Image& frame, int c, int yp, float* line) const {
    const int sy = yp - pad_y;
    const bool constant = border.mode == BlurBorder::Constant;
    if (constant && (sy < 0 || sy >= height)) {
      std::fill(line, line + nx, border.value);
      return;
    }
    const float* src = frame.row(std::clamp(sy, 0, height - 1)) + c;
    const std::size_t stride = static_cast<std::size_t>(channels);
    const float left = constant ? border.value : src[0];
    const float right = constant ? border.value : src[(width - 1) * stride];
    std::fill(line, line + pad_x, left);
    float* mid = line + pad_x;
    for (int x = 0; x < width; ++x) mid[x] = src[x * stride];
    // Beyond the right pad up to nx: never reaches a kept pixel (the size makes sure), so any
    // value does; continuing the border keeps the spectrum free of a needless step.
    std::fill(mid + width, line + nx, right);
  }

  void apply(Image& frame) {
    for (int c = 0; c < channels; ++c) {
      forward_rows(work.get(), [&](int yp, float* line) { pad_row(frame, c, yp, line); });
      columns(work.get(), true);
      tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& range) {
        auto line = fftw_alloc<float>(static_cast<std::size_t>(nx));
        for (int y = range.begin(); y != range.end(); ++y) {
          fftwf_execute_dft_c2r(row_inverse, spectrum_row(work.get(), y + pad_y), line.get());
          float* dst = frame.row(y) + c;
          const float* src = line.get() + pad_x;
          for (int x = 0; x < width; ++x) dst[static_cast<std::size_t>(x) * channels] = src[x];
        }
      });
    }
  }
};

SoftShadowBlur::SoftShadowBlur(int width, int height, int channels, const Image& kernel, BorderRule border)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
    throw std::invalid_argument("SoftShadowBlur: bad frame size or channel count");
  if (kernel.channels != 1 || kernel.width < 1 || kernel.height < 1 || kernel.width > width || kernel.height > height ||
      kernel.data.size() != kernel.pixel_count())
    throw std::invalid_argument("SoftShadowBlur: the kernel must be 1-channel and no larger than the frame");
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.channels = channels;
  m.border = border;
  m.kw = kernel.width;
  m.kh = kernel.height;
  m.cx = kernel.width / 2;
  m.cy = kernel.height / 2;
  if (m.kw == 1 && m.kh == 1 && kernel.data[0] == 1.0f) {
    m.identity = true;
    return;
  }
  // The kept pixel x reads padded pixels x + pad_x - (kw - 1 - cx) ... x + pad_x + cx; both ends
  // must stay inside [0, nx) without wrapping, for every x in the frame.
  m.pad_x = m.kw - 1 - m.cx;
  m.pad_y = m.kh - 1 - m.cy;
  m.nx = fft_friendly_size(width + m.kw - 1, true);
  m.ny = fft_friendly_size(height + m.kh - 1);
  m.pitch = (m.nx / 2 + 1 + kBlock - 1) / kBlock * kBlock;
  // Columns beyond nx/2 + 1 are never written by the row transforms: zero, they stay zero.
  m.work = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(m.ny) * m.pitch);
  m.make_plans();
  m.kernel_spectrum(kernel);
}

SoftShadowBlur::SoftShadowBlur(const BlurOptions& options, int width, int height, int channels)
    : SoftShadowBlur(width, height, channels, make_blur_kernel(options, width, height), options.border) {}

SoftShadowBlur::~SoftShadowBlur() = default;
SoftShadowBlur::SoftShadowBlur(SoftShadowBlur&&) noexcept = default;
SoftShadowBlur& SoftShadowBlur::operator=(SoftShadowBlur&&) noexcept = default;

void SoftShadowBlur::apply(Image& frame) {
  const Impl& m = *impl_;
  if (frame.width != m.width || frame.height != m.height || frame.channels != m.channels ||
      frame.data.size() != frame.pixel_count() * static_cast<std::size_t>(frame.channels))
    throw std::invalid_argument("SoftShadowBlur::apply: the frame's size differs from the one planned for");
  if (m.identity) return;
  impl_->apply(frame);
}

bool SoftShadowBlur::is_identity() const { return impl_->identity; }
int SoftShadowBlur::padded_width() const { return impl_->nx; }
int SoftShadowBlur::padded_height() const { return impl_->ny; }

}  // namespace lp
