// Frequency-domain convolution, hand-split into 1-D passes so that TBB can run them and the
// result does not depend on the thread count (see blur.h):
//   1. rows: pad each row by the border rule into a scratch line, r2c into the spectrum array;
//   2. columns, in blocks of kBlock adjacent frequencies: c2c forward into a contiguous scratch,
//      multiply by the kernel's spectrum, c2c inverse back; the block stays in cache throughout;
//   3. rows again, only those that survive the crop: c2r, crop into the frame.
// The kernel's spectrum goes through passes 1 and 2 (forward only) with the same plans, once.
#include <fftw3.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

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

  FftwBuffer<fftwf_complex> spectrum;  // kernel spectrum, scaled by 1/(nx ny), blocked column-major
  std::vector<FftwBuffer<fftwf_complex>> work;  // one spectrum array per channel
  FftwBuffer<fftwf_complex> constant_row;  // the spectrum of a padded row of border.value
  // Per-thread scratch, allocated once: a fresh buffer per task would page-fault every frame.
  tbb::enumerable_thread_specific<FftwBuffer<float>> line_scratch{[this] { return fftw_alloc<float>(static_cast<std::size_t>(nx)); }};
  tbb::enumerable_thread_specific<FftwBuffer<fftwf_complex>> block_scratch{
      [this] { return fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * kBlock); }};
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
    row_forward = fftwf_plan_dft_r2c_1d(nx, line.get(), work[0].get(), FFTW_ESTIMATE);
    row_inverse = fftwf_plan_dft_c2r_1d(nx, work[0].get(), line.get(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    const int n[1] = {ny};
    col_forward = fftwf_plan_many_dft(1, n, kBlock, work[0].get(), nullptr, pitch, 1, block.get(), nullptr, 1, ny,
                                      FFTW_FORWARD, FFTW_ESTIMATE);
    col_inverse = fftwf_plan_many_dft(1, n, kBlock, block.get(), nullptr, 1, ny, work[0].get(), nullptr, pitch, 1,
                                      FFTW_BACKWARD, FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    if (!row_forward || !row_inverse || !col_forward || !col_inverse)
      throw std::runtime_error("FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
  }

  // Pass 1 for rows [y0, y1) of a real padded array: fill(yp, line) writes padded row yp into
  // `line` (nx floats).
  template <class Fill>
  void forward_rows(fftwf_complex* dst, int y0, int y1, Fill&& fill) {
    tbb::parallel_for(tbb::blocked_range<int>(y0, y1, 8), [&](const tbb::blocked_range<int>& range) {
      float* line = line_scratch.local().get();
      for (int yp = range.begin(); yp != range.end(); ++yp) {
        fill(yp, line);
        fftwf_execute_dft_r2c(row_forward, line, spectrum_row(dst, yp));
      }
    });
  }

  // Pass 2 over blocks of kBlock adjacent frequency columns. The forward plan gathers a block's
  // strided columns into a column-major scratch (each column contiguous), where the kernel's
  // spectrum, kept in that same blocked layout, multiplies it in one contiguous sweep; the
  // inverse plan scatters the result back. The block stays in cache through all three steps.
  void columns(const std::vector<fftwf_complex*>& dsts, bool store_spectrum) {
    const int blocks = pitch / kBlock;
    const int tasks = blocks * static_cast<int>(dsts.size());
    const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
    tbb::parallel_for(tbb::blocked_range<int>(0, tasks, 1), [&](const tbb::blocked_range<int>& range) {
      fftwf_complex* scratch = block_scratch.local().get();
      for (int task = range.begin(); task != range.end(); ++task) {
        const int b = task % blocks;
        fftwf_complex* col = dsts[static_cast<std::size_t>(task / blocks)] + static_cast<std::size_t>(b) * kBlock;
        fftwf_complex* out = store_spectrum ? spectrum.get() + b * block_size : scratch;
        fftwf_execute_dft(col_forward, col, out);
        if (store_spectrum) continue;
        float* __restrict t = &scratch[0][0];
        const float* __restrict k = &spectrum[b * block_size][0];
        for (std::size_t j = 0; j < block_size; ++j) {
          const float re = t[2 * j] * k[2 * j] - t[2 * j + 1] * k[2 * j + 1];
          const float im = t[2 * j] * k[2 * j + 1] + t[2 * j + 1] * k[2 * j];
          t[2 * j] = re;
          t[2 * j + 1] = im;
        }
        fftwf_execute_dft(col_inverse, scratch, col);
      }
    });
  }

  void kernel_spectrum(const Image& kernel) {
    spectrum = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * pitch);
    // The kernel's centre goes to (0, 0), wrapping around, so the product is a convolution
    // centred on each pixel; the 1/(nx ny) that FFTW leaves out of the inverse is folded in here.
    const float scale = 1.0f / (static_cast<float>(nx) * static_cast<float>(ny));
    forward_rows(work[0].get(), 0, ny, [&](int yp, float* line) {
      std::fill(line, line + nx, 0.0f);
      const int ky = (yp + cy) % ny;  // yp = (ky - cy) mod ny
      if (ky >= kh) return;
      for (int kx = 0; kx < kw; ++kx) line[(kx - cx + nx) % nx] = kernel.at(kx, ky) * scale;
    });
    columns({work[0].get()}, true);
  }

  // Padded row sy + pad_y for a frame row sy in [0, height).
  void pad_row(const Image& frame, int c, int sy, float* line) const {
    const float* src = frame.row(sy) + c;
    const std::size_t stride = static_cast<std::size_t>(channels);
    const bool constant = border.mode == BlurBorder::Constant;
    const float left = constant ? border.value : src[0];
    const float right = constant ? border.value : src[(width - 1) * stride];
    std::fill(line, line + pad_x, left);
    float* mid = line + pad_x;
    if (channels == 1) {
      std::copy(src, src + width, mid);
    } else {
      for (int x = 0; x < width; ++x) mid[x] = src[x * stride];
    }
    // Beyond the right pad up to nx: never reaches a kept pixel (the size makes sure), so any
    // value does; continuing the border keeps the spectrum free of a needless step.
    std::fill(mid + width, line + nx, right);
  }

  void copy_row(fftwf_complex* dst, const fftwf_complex* from, int y0, int y1) {
    for (int y = y0; y < y1; ++y) std::memcpy(spectrum_row(dst, y), from, sizeof(fftwf_complex) * pitch);
  }

  // All channels in one sweep over the frame's rows, each row read once while it is in cache.
  // Rows above and below the frame are all alike (copies of the edge rows, or the constant), so
  // each is transformed once; rows past the last one a kept pixel reads are simply zero.
  void forward_frame(const Image& frame, const std::vector<int>& chans) {
    const int core0 = pad_y, core1 = pad_y + height, used = height + kh - 1;
    tbb::parallel_for(tbb::blocked_range<int>(core0, core1, 8), [&](const tbb::blocked_range<int>& range) {
      float* line = line_scratch.local().get();
      for (int yp = range.begin(); yp != range.end(); ++yp) {
        for (std::size_t k = 0; k < chans.size(); ++k) {
          pad_row(frame, chans[k], yp - pad_y, line);
          fftwf_execute_dft_r2c(row_forward, line, spectrum_row(work[k].get(), yp));
        }
      }
    });
    for (std::size_t k = 0; k < chans.size(); ++k) {
      fftwf_complex* w = work[k].get();
      const bool clamp = border.mode == BlurBorder::Clamp;
      copy_row(w, clamp ? spectrum_row(w, core0) : constant_row.get(), 0, core0);
      copy_row(w, clamp ? spectrum_row(w, core1 - 1) : constant_row.get(), core1, used);
      for (int y = used; y < ny; ++y) std::memset(static_cast<void*>(spectrum_row(w, y)), 0, sizeof(fftwf_complex) * pitch);
    }
  }

  // targets[k]: the frame channels that receive the blur of spectrum k.
  void inverse_rows(Image& frame, const std::vector<std::vector<int>>& targets) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& range) {
      float* line = line_scratch.local().get();
      for (int y = range.begin(); y != range.end(); ++y) {
        for (std::size_t k = 0; k < targets.size(); ++k) {
          fftwf_execute_dft_c2r(row_inverse, spectrum_row(work[k].get(), y + pad_y), line);
          const float* src = line + pad_x;
          for (int c : targets[k]) {
            float* dst = frame.row(y) + c;
            if (channels == 1) {
              std::copy(src, src + width, dst);
            } else {
              for (int x = 0; x < width; ++x) dst[static_cast<std::size_t>(x) * channels] = src[x];
            }
          }
        }
      }
    });
  }

  // Bit d * 4 + c is set when channels c and d differ somewhere; one parallel sweep for all pairs.
  unsigned differing_channel_pairs(const Image& frame) const {
    const std::size_t ch = static_cast<std::size_t>(channels);
    unsigned all = 0;
    for (int d = 0; d < channels; ++d)
      for (int c = d + 1; c < channels; ++c) all |= 1u << (d * 4 + c);
    return tbb::parallel_reduce(
        tbb::blocked_range<int>(0, height, 16), 0u,
        [&](const tbb::blocked_range<int>& range, unsigned found) {
          for (int y = range.begin(); y != range.end() && found != all; ++y) {
            const float* row = frame.row(y);
            for (int x = 0; x < width; ++x) {
              const float* p = row + static_cast<std::size_t>(x) * ch;
              for (int d = 0; d < channels; ++d)
                for (int c = d + 1; c < channels; ++c)
                  if (std::bit_cast<std::uint32_t>(p[d]) != std::bit_cast<std::uint32_t>(p[c])) found |= 1u << (d * 4 + c);
            }
          }
          return found;
        },
        [](unsigned a, unsigned b) { return a | b; });
  }

  void apply(Image& frame) {
    // Grey frames (the paper's light masks are black shapes on white) have equal channels: blur
    // one and write it to all of them. That is bit-identical to blurring each, as every channel
    // goes through the same plans, so it changes the cost and nothing else.
    const unsigned differ = channels > 1 ? differing_channel_pairs(frame) : 0u;
    std::vector<int> chans;
    std::vector<fftwf_complex*> buffers;
    std::vector<std::vector<int>> targets;
    for (int c = 0; c < channels; ++c) {
      std::size_t k = 0;
      while (k < chans.size() && (differ >> (chans[k] * 4 + c) & 1u)) ++k;
      if (k == chans.size()) {
        buffers.push_back(work[chans.size()].get());
        chans.push_back(c);
        targets.emplace_back();
      }
      targets[k].push_back(c);
    }
    forward_frame(frame, chans);
    columns(buffers, false);
    inverse_rows(frame, targets);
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
  for (int c = 0; c < channels; ++c) m.work.push_back(fftw_alloc<fftwf_complex>(static_cast<std::size_t>(m.ny) * m.pitch));
  m.make_plans();
  m.kernel_spectrum(kernel);
  m.constant_row = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(m.pitch));
  if (border.mode == BlurBorder::Constant) {
    auto line = fftw_alloc<float>(static_cast<std::size_t>(m.nx));
    std::fill(line.get(), line.get() + m.nx, border.value);
    fftwf_execute_dft_r2c(m.row_forward, line.get(), m.constant_row.get());
  }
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
