// Frequency-domain convolution, hand-split into 1-D passes so that TBB can run them and the
// result does not depend on the thread count (see blur.h):
//   1. rows: de-interleave every channel of a frame row into padded lines in one read of the row,
//      r2c each line into that channel's spectrum array, which holds the frame's rows only. A
//      line equal to an earlier channel's line is not transformed (its spectrum row would be the
//      same bits); the row remembers which channel to read instead, and a channel equal to an
//      earlier one in every row is not blurred at all but written from that one (grey frames).
//   2. columns, in blocks of kBlock adjacent frequencies: gather the block's rows into a
//      contiguous scratch in cache (the padding rows above and below the frame are made there,
//      from the edge rows or the constant border's spectrum row, or zero), c2c forward, multiply
//      by the kernel's spectrum, c2c inverse, and scatter back only the rows that survive the crop;
//   3. rows again, those of the frame: c2r each distinct channel and interleave the kept pixels
//      of every channel into the frame in one write of the row.
// The kernel's spectrum goes through the same row and column plans, once. A kernel that is
// point-symmetric about its centre (the disk) has a real spectrum, kept as real numbers only.
#include <fftw3.h>
#include <sys/mman.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "framework/post/blur.h"
#include "framework/post/fftw_planner.h"

namespace lp {

namespace {

// Complex columns per block: the scratch (padded height x kBlock complex, 590 KB at 1152) stays in
// a core's L2 through gather, both transforms, the product and the scatter, and each gathered row
// is 512 contiguous bytes.
constexpr int kBlock = 16;
constexpr int kMaxChannels = 4;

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

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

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

// One write of an interleaved row: dst channel c from lines[c][0, width).
template <int CH>
void interleave(const float* const* lines, float* __restrict dst, int width) {
  if constexpr (CH == 1) {
    std::memcpy(dst, lines[0], sizeof(float) * static_cast<std::size_t>(width));
  } else if constexpr (CH == 2) {
    const float* __restrict a = lines[0];
    const float* __restrict b = lines[1];
    for (int x = 0; x < width; ++x) {
      dst[2 * x] = a[x];
      dst[2 * x + 1] = b[x];
    }
  } else if constexpr (CH == 3) {
    const float* __restrict a = lines[0];
    const float* __restrict b = lines[1];
    const float* __restrict c = lines[2];
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = a[x];
      dst[3 * x + 1] = b[x];
      dst[3 * x + 2] = c[x];
    }
  } else {
    const float* __restrict a = lines[0];
    const float* __restrict b = lines[1];
    const float* __restrict c = lines[2];
    const float* __restrict d = lines[3];
    for (int x = 0; x < width; ++x) {
      dst[4 * x] = a[x];
      dst[4 * x + 1] = b[x];
      dst[4 * x + 2] = c[x];
      dst[4 * x + 3] = d[x];
    }
  }
}

}  // namespace

struct SoftShadowBlur::Impl {
  int width = 0, height = 0, channels = 0;
  int kw = 0, kh = 0, cx = 0, cy = 0;  // kernel size and centre
  int pad_x = 0, pad_y = 0;            // frame offset inside the padded array
  int nx = 0, ny = 0;                  // padded (FFT) size
  int half = 0;                        // complex values per spectrum row: nx/2 + 1
  int pitch = 0;                       // half rounded up to 8 (64-byte aligned rows)
  int blocks = 0, last_width = 0;      // column blocks; the last holds last_width columns
  std::size_t line_stride = 0;         // floats per padded line in the line scratch
  BorderRule border;
  bool identity = false;
  bool real_kernel = false;  // the kernel's spectrum is real (point-symmetric kernel)

  // The kernel's spectrum scaled by 1/(nx ny), per block [row][column of block], kBlock wide.
  FftwBuffer<float> spectrum_real;
  FftwBuffer<fftwf_complex> spectrum_complex;
  std::vector<HugeBuffer<fftwf_complex>> work;  // per channel: the frame's height x pitch
  FftwBuffer<fftwf_complex> constant_row;       // the spectrum of a padded row of border.value
  // Per frame row, for each channel, the channel whose spectrum row holds its row (itself unless
  // its line equals an earlier channel's).
  std::vector<std::uint8_t> row_source;
  // Per-thread scratch, allocated once: a fresh buffer per task would page-fault every frame.
  tbb::enumerable_thread_specific<FftwBuffer<float>> line_scratch{
      [this] { return fftw_alloc<float>(line_stride * kMaxChannels); }};
  tbb::enumerable_thread_specific<FftwBuffer<fftwf_complex>> block_scratch{
      [this] { return fftw_alloc<fftwf_complex>(2 * static_cast<std::size_t>(ny) * kBlock); }};
  fftwf_plan row_forward = nullptr, row_inverse = nullptr;
  fftwf_plan col_forward[2] = {nullptr, nullptr}, col_inverse[2] = {nullptr, nullptr};  // full, last block

  ~Impl() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : {row_forward, row_inverse, col_forward[0], col_forward[1], col_inverse[0], col_inverse[1]})
      if (p) fftwf_destroy_plan(p);
  }

  static fftwf_complex* row_of(fftwf_complex* base, int y, int pitch) {
    return base + static_cast<std::size_t>(y) * static_cast<std::size_t>(pitch);
  }
  fftwf_complex* work_row(int c, int y) const { return row_of(work[static_cast<std::size_t>(c)].get(), y, pitch); }
  int block_width(int b) const { return b == blocks - 1 ? last_width : kBlock; }

  void make_plans() {
    auto line = fftw_alloc<float>(line_stride);
    auto row = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(pitch));
    auto block = fftw_alloc<fftwf_complex>(2 * static_cast<std::size_t>(ny) * kBlock);
    fftwf_complex* in = block.get();
    fftwf_complex* out = block.get() + static_cast<std::size_t>(ny) * kBlock;
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    // FFTW_ESTIMATE never touches the arrays and picks the same plan every time (blur.h).
    row_forward = fftwf_plan_dft_r2c_1d(nx, line.get(), row.get(), FFTW_ESTIMATE);
    row_inverse = fftwf_plan_dft_c2r_1d(nx, row.get(), line.get(), FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    const int n[1] = {ny};
    for (int i = 0; i < 2; ++i) {
      const int howmany = i == 0 ? kBlock : last_width;
      // Each column contiguous, from the first half of the block scratch into the second and back:
      // out of place, FFTW transforms straight from the input (in place, it copies each column
      // into a buffer first, which cost a quarter of the column pass).
      col_forward[i] = fftwf_plan_many_dft(1, n, howmany, in, nullptr, 1, ny, out, nullptr, 1, ny, FFTW_FORWARD,
                                           FFTW_ESTIMATE);
      col_inverse[i] = fftwf_plan_many_dft(1, n, howmany, out, nullptr, 1, ny, in, nullptr, 1, ny, FFTW_BACKWARD,
                                           FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    }
    if (!row_forward || !row_inverse || !col_forward[0] || !col_forward[1] || !col_inverse[0] || !col_inverse[1])
      throw std::runtime_error("FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
  }

  // Copies columns [b kBlock, b kBlock + w) of padded row yp, source(yp) (nullptr: zero), into
  // the block scratch, transposed: column j of the block is scratch[j ny, (j + 1) ny).
  template <class Source>
  void gather(fftwf_complex* __restrict scratch, int b, int w, Source&& source) const {
    const std::size_t col = static_cast<std::size_t>(b) * kBlock, n = static_cast<std::size_t>(ny);
    // The rows are far apart in memory, too far for the hardware prefetcher: ask for the row
    // kPrefetch ahead while copying this one.
    constexpr int kPrefetch = 12;
    const std::size_t bytes = sizeof(fftwf_complex) * static_cast<std::size_t>(w);
    auto prefetch = [&](int yp) {
      if (yp >= ny) return;
      if (const fftwf_complex* p = source(yp)) {
        const char* c = reinterpret_cast<const char*>(p + col);
        for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(c + off);
      }
    };
    for (int yp = 0; yp < kPrefetch; ++yp) prefetch(yp);
    for (int yp = 0; yp < ny; ++yp) {
      prefetch(yp + kPrefetch);
      const fftwf_complex* src = source(yp);
      fftwf_complex* dst = scratch + yp;
      if (src) {
        src += col;
        for (int j = 0; j < w; ++j) {
          dst[j * n][0] = src[j][0];
          dst[j * n][1] = src[j][1];
        }
      } else {
        for (int j = 0; j < w; ++j) dst[j * n][0] = dst[j * n][1] = 0.0f;
      }
    }
  }

  void kernel_spectrum(const Image& kernel) {
    // Point symmetry about the centre (odd sizes only: an even side has no centre pixel) makes
    // the spectrum real; its imaginary parts are then rounding noise, and dropped.
    real_kernel = kw % 2 == 1 && kh % 2 == 1;
    for (int ky = 0; ky < kh && real_kernel; ++ky)
      for (int kx = 0; kx < kw && real_kernel; ++kx) real_kernel = kernel.at(kx, ky) == kernel.at(kw - 1 - kx, kh - 1 - ky);
    // The kernel's centre goes to (0, 0), wrapping around, so the product is a convolution
    // centred on each pixel; the 1/(nx ny) that FFTW leaves out of the inverse is folded in here.
    const float scale = 1.0f / (static_cast<float>(nx) * static_cast<float>(ny));
    auto rows = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(ny) * pitch);
    tbb::parallel_for(tbb::blocked_range<int>(0, ny, 8), [&](const tbb::blocked_range<int>& range) {
      float* line = line_scratch.local().get();
      for (int yp = range.begin(); yp != range.end(); ++yp) {
        std::fill(line, line + nx, 0.0f);
        const int ky = (yp + cy) % ny;  // yp = (ky - cy) mod ny
        if (ky < kh)
          for (int kx = 0; kx < kw; ++kx) line[(kx - cx + nx) % nx] = kernel.at(kx, ky) * scale;
        fftwf_execute_dft_r2c(row_forward, line, row_of(rows.get(), yp, pitch));
      }
    });
    const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
    if (real_kernel) {
      spectrum_real = fftw_alloc<float>(block_size * blocks);
    } else {
      spectrum_complex = fftw_alloc<fftwf_complex>(block_size * blocks);
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& range) {
      fftwf_complex* scratch = block_scratch.local().get();
      for (int b = range.begin(); b != range.end(); ++b) {
        const int w = block_width(b);
        fftwf_complex* product = scratch + block_size;
        gather(scratch, b, w, [&](int yp) { return row_of(rows.get(), yp, pitch); });
        fftwf_execute_dft(col_forward[w == kBlock ? 0 : 1], scratch, product);
        if (real_kernel) {
          float* k = spectrum_real.get() + b * block_size;
          for (std::size_t j = 0; j < static_cast<std::size_t>(ny) * w; ++j) k[j] = product[j][0];
        } else {
          std::memcpy(spectrum_complex.get() + b * block_size, product, sizeof(fftwf_complex) * static_cast<std::size_t>(ny) * w);
        }
      }
    });
  }

  // Pass 1. Returns bit d * 4 + c set when channels d < c differ in some row.
  template <int CH>
  unsigned forward_rows(const Image& frame) {
    std::atomic<unsigned> differ{0};
    const bool constant = border.mode == BlurBorder::Constant;
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& range) {
      float* base = line_scratch.local().get();
      float* lines[CH];
      float* mids[CH];
      for (int c = 0; c < CH; ++c) {
        lines[c] = base + static_cast<std::size_t>(c) * line_stride;
        mids[c] = lines[c] + pad_x;
      }
      unsigned found = 0;
      for (int y = range.begin(); y != range.end(); ++y) {
        deinterleave<CH>(frame.row(y), mids, width);
        std::uint8_t* source = row_source.data() + static_cast<std::size_t>(y) * CH;
        for (int c = 0; c < CH; ++c) {
          float* line = lines[c];
          const float left = constant ? border.value : mids[c][0];
          const float right = constant ? border.value : mids[c][width - 1];
          std::fill(line, line + pad_x, left);
          // Beyond the right pad up to nx: never reaches a kept pixel (the size makes sure), so
          // any value does; continuing the border keeps the spectrum free of a needless step.
          std::fill(mids[c] + width, line + nx, right);
          // The first earlier channel (itself transformed) whose line has the same bits.
          int from = c;
          for (int d = 0; d < c; ++d)
            if (source[d] == d && std::memcmp(lines[d], line, sizeof(float) * static_cast<std::size_t>(nx)) == 0) {
              from = d;
              break;
            }
          source[c] = static_cast<std::uint8_t>(from);
          if (from == c) fftwf_execute_dft_r2c(row_forward, line, work_row(c, y));
        }
        for (int c = 1; c < CH; ++c)
          for (int d = 0; d < c; ++d)
            if (source[d] != source[c]) found |= 1u << (d * 4 + c);
      }
      differ.fetch_or(found, std::memory_order_relaxed);
    });
    return differ.load();
  }

  // Pass 2 for the distinct channels `chans` (ascending). Channel c's block may read rows of an
  // earlier channel d (row_source); running the channels of a block in descending order inside
  // one task, d's rows are read before its own result overwrites them.
  void columns(const std::vector<int>& chans) {
    const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
    const int clamp = border.mode == BlurBorder::Clamp;
    const int core_end = pad_y + height, used = height + kh - 1;
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const tbb::blocked_range<int>& range) {
      fftwf_complex* scratch = block_scratch.local().get();
      for (int b = range.begin(); b != range.end(); ++b) {
        const int w = block_width(b);
        const int plan = w == kBlock ? 0 : 1;
        const std::size_t col = static_cast<std::size_t>(b) * kBlock;
        for (auto it = chans.rbegin(); it != chans.rend(); ++it) {
          const int c = *it;
          auto frame_row = [&](int y) -> const fftwf_complex* {
            return work_row(row_source[static_cast<std::size_t>(y) * channels + c], y);
          };
          gather(scratch, b, w, [&](int yp) -> const fftwf_complex* {
            if (yp >= pad_y && yp < core_end) return frame_row(yp - pad_y);
            if (yp >= used) return nullptr;
            if (!clamp) return constant_row.get();
            return frame_row(yp < pad_y ? 0 : height - 1);
          });
          fftwf_complex* product = scratch + block_size;
          fftwf_execute_dft(col_forward[plan], scratch, product);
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
          fftwf_execute_dft(col_inverse[plan], product, scratch);
          // Only the frame's rows are kept; the padding rows' results are dropped here.
          const std::size_t n = static_cast<std::size_t>(ny);
          for (int y = 0; y < height; ++y) {
            fftwf_complex* __restrict dst = work_row(c, y) + col;
            const fftwf_complex* src = scratch + y + pad_y;
            for (int j = 0; j < w; ++j) {
              dst[j][0] = src[j * n][0];
              dst[j][1] = src[j * n][1];
            }
          }
        }
      }
    });
  }

  // Pass 3. group[c]: the distinct channel whose blur channel c receives.
  template <int CH>
  void inverse_rows(Image& frame, const std::vector<int>& chans, const int* group) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& range) {
      float* base = line_scratch.local().get();
      const float* kept[CH];
      for (int c = 0; c < CH; ++c) kept[c] = base + static_cast<std::size_t>(group[c]) * line_stride + pad_x;
      for (int y = range.begin(); y != range.end(); ++y) {
        for (int c : chans) fftwf_execute_dft_c2r(row_inverse, work_row(c, y), base + static_cast<std::size_t>(c) * line_stride);
        interleave<CH>(kept, frame.row(y), width);
      }
    });
  }

  template <int CH>
  void apply_n(Image& frame) {
    // Grey frames (the paper's light masks are black shapes on white) have equal channels: blur
    // one and write it to all of them. That is bit-identical to blurring each, as every channel
    // goes through the same plans, so it changes the cost and nothing else.
    const unsigned differ = forward_rows<CH>(frame);
    std::vector<int> chans;
    int group[CH];
    for (int c = 0; c < CH; ++c) {
      int g = c;
      for (int d : chans)
        if (!(differ >> (d * 4 + c) & 1u)) {
          g = d;
          break;
        }
      if (g == c) chans.push_back(c);
      group[c] = g;
    }
    columns(chans);
    inverse_rows<CH>(frame, chans, group);
  }

  void apply(Image& frame) {
    switch (channels) {
      case 1: apply_n<1>(frame); break;
      case 2: apply_n<2>(frame); break;
      case 3: apply_n<3>(frame); break;
      default: apply_n<4>(frame); break;
    }
  }
};

SoftShadowBlur::SoftShadowBlur(int width, int height, int channels, const Image& kernel, BorderRule border)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > kMaxChannels)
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
  m.half = m.nx / 2 + 1;
  m.pitch = static_cast<int>(round_up(static_cast<std::size_t>(m.half), 8));
  m.blocks = (m.half + kBlock - 1) / kBlock;
  m.last_width = m.half - (m.blocks - 1) * kBlock;
  m.line_stride = round_up(static_cast<std::size_t>(m.nx), 16);
  for (int c = 0; c < channels; ++c) m.work.push_back(huge_alloc<fftwf_complex>(static_cast<std::size_t>(height) * m.pitch));
  m.row_source.assign(static_cast<std::size_t>(height) * channels, 0);
  m.make_plans();
  m.kernel_spectrum(kernel);
  m.constant_row = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(m.pitch));
  if (border.mode == BlurBorder::Constant) {
    auto line = fftw_alloc<float>(m.line_stride);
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
