// Frequency-domain convolution, hand-split into 1-D passes so that TBB can run them and the
// result does not depend on the thread count (see blur.h). The frame's distinct channels are
// grouped into units: two channels a, b share one complex transform of a + i b (the kernel is
// real, so its blur is blur(a) + i blur(b)); a channel left over is a real unit, whose rows go
// through the same complex plan two at a time and are taken apart into half spectra.
//   1. rows, two at a time: de-interleave and pad every channel of the frame row in one read,
//      (while channels may still be equal, compare them bit for bit as padded lines), and
//      transform each unit's rows into its spectrum array, which holds the frame's rows only;
//   2. columns, in blocks of kBlock adjacent frequencies of one unit: gather the block's rows,
//      transposed, into a scratch that stays in L2 (the padding rows above and below the frame are
//      made there, from the edge rows, the constant border's spectrum row, or zero), c2c forward
//      out of place, multiply by the kernel's spectrum, c2c back, and scatter only the rows that
//      survive the crop;
//   3. rows again: back-transform each unit's rows and write the kept pixels of its channels
//      into the frame; channels equal to an earlier one are copied from it.
// The kernel's spectrum goes through the complex row plan and the column plans, once. A kernel
// that is point-symmetric about its centre (the disk) has a real spectrum, kept as floats only.
#include <fftw3.h>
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
#include "framework/post/blur_memory.h"
#include "framework/post/fftw_planner.h"

namespace lp {

using namespace blur_detail;

namespace {

// Complex columns per block: the scratch (two halves of padded height x kBlock complex, 295 KB at
// 1152) stays in a core's L2 through gather, both transforms, the product and the scatter; each
// gathered row is 128 contiguous bytes (16 was at least as fast as 8, 32 and 64 in a
// micro-benchmark of this pass).
constexpr int kBlock = 16;
constexpr int kMaxChannels = 4;

}  // namespace

// What one transform carries: one channel through the real (r2c) transform, or two distinct
// channels a + i b through the complex one (the kernel is real, so the blur of a + i b is
// blur(a) + i blur(b), for the price of about one r2c transform each, in faster codelets).
struct Unit {
  int a = 0, b = -1;  // b < 0: a real unit
  bool pair() const { return b >= 0; }
  bool operator==(const Unit&) const = default;
};

struct SoftShadowBlur::Impl {
  int width = 0, height = 0, channels = 0;
  int kw = 0, kh = 0, cx = 0, cy = 0;  // kernel size and centre
  int pad_x = 0, pad_y = 0;            // frame offset inside the padded array
  int nx = 0, ny = 0;                  // padded (FFT) size
  // The two spectrum shapes: [0] the half spectrum of a real row (nx/2 + 1 columns), [1] the full
  // spectrum of a complex row (nx columns). pitch: complex values per stored row, rounded up to 8
  // (64-byte rows) and off powers of two (a 16 KB stride maps every row of a block to one cache set).
  int columns[2] = {0, 0}, pitch[2] = {0, 0}, blocks[2] = {0, 0};
  std::size_t line_stride = 0;  // floats per padded line in the line scratch
  BorderRule border;
  bool identity = false;
  bool real_kernel = false;  // the kernel's spectrum is real (point-symmetric kernel)

  // The kernel's spectrum scaled by 1/(nx ny), per block, each column contiguous: the full
  // spectrum's first blocks[1] blocks (blocks[0] for 1-channel frames, which need no more).
  FftwBuffer<float> spectrum_real;
  FftwBuffer<fftwf_complex> spectrum_complex;
  FftwBuffer<fftwf_complex> constant_row[2];  // the spectra of a padded row of border.value (+ i value)
  std::vector<Unit> layout;                   // the last frame's; the next frame is first tried with it
  std::vector<HugeBuffer<fftwf_complex>> work;  // per unit: the frame's height x pitch
  std::vector<std::size_t> work_size;
  // Per-thread scratch, allocated once: a fresh buffer per task would page-fault every frame.
  // Lines: kMaxChannels real lines for each of two rows, then four complex lines (2 line_stride
  // floats each).
  tbb::enumerable_thread_specific<FftwBuffer<float>> line_scratch{
      [this] { return fftw_alloc<float>(line_stride * (2 * kMaxChannels + 8)); }};
  tbb::enumerable_thread_specific<FftwBuffer<fftwf_complex>> block_scratch{
      [this] { return fftw_alloc<fftwf_complex>(2 * static_cast<std::size_t>(ny) * kBlock); }};
  fftwf_plan row_forward[2] = {nullptr, nullptr}, row_inverse[2] = {nullptr, nullptr};
  // Column plans by block width (kBlock, and the last block of each shape).
  fftwf_plan col_forward[kBlock + 1] = {}, col_inverse[kBlock + 1] = {};

  ~Impl() {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftwf_plan p : {row_forward[0], row_forward[1], row_inverse[0], row_inverse[1]})
      if (p) fftwf_destroy_plan(p);
    for (int w = 0; w <= kBlock; ++w) {
      if (col_forward[w]) fftwf_destroy_plan(col_forward[w]);
      if (col_inverse[w]) fftwf_destroy_plan(col_inverse[w]);
    }
  }

  static fftwf_complex* row_of(fftwf_complex* base, int y, int pitch) {
    return base + static_cast<std::size_t>(y) * static_cast<std::size_t>(pitch);
  }
  float* real_line(float* base, int c) const { return base + static_cast<std::size_t>(c) * line_stride; }
  fftwf_complex* complex_line(float* base, int i) const {
    return reinterpret_cast<fftwf_complex*>(base + (2 * kMaxChannels + 2 * static_cast<std::size_t>(i)) * line_stride);
  }
  int block_width(int shape, int b) const { return std::min(kBlock, columns[shape] - b * kBlock); }

  void make_plans() {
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
    if (!ok) throw std::runtime_error("FFTW could not plan a " + std::to_string(nx) + "x" + std::to_string(ny) + " transform");
  }

  // Copies columns [b kBlock, b kBlock + w) of padded row yp, source(yp) (nullptr: zero), into
  // the block scratch, transposed: column j of the block is scratch[j ny, (j + 1) ny).
  template <class Source>
  void gather(fftwf_complex* __restrict scratch, int b, int w, Source&& source) const {
    const std::size_t col = static_cast<std::size_t>(b) * kBlock, n = static_cast<std::size_t>(ny);
    // The rows are a spectrum row apart, too far for the hardware prefetcher: ask for the one
    // kAhead rows on while copying this one (a third off the column pass).
    constexpr int kAhead = 24;
    const std::size_t bytes = sizeof(fftwf_complex) * static_cast<std::size_t>(w);
    for (int yp = 0; yp < ny; ++yp) {
      if (yp + kAhead < ny)
        if (const fftwf_complex* ahead = source(yp + kAhead))
          for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(reinterpret_cast<const char*>(ahead + col) + off);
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

  // The padded kernel's row yp, its centre at (0, 0), wrapping around, so the product is a
  // convolution centred on each pixel; the 1/(nx ny) that FFTW leaves out of the inverse is
  // folded in here.
  void kernel_line(const Image& kernel, int yp, float* line) const {
    const float scale = 1.0f / (static_cast<float>(nx) * static_cast<float>(ny));
    std::fill(line, line + nx, 0.0f);
    const int ky = (yp + cy) % ny;  // yp = (ky - cy) mod ny
    if (ky < kh)
      for (int kx = 0; kx < kw; ++kx) line[(kx - cx + nx) % nx] = kernel.at(kx, ky) * scale;
  }

  // Through the complex row plan at full width, whatever the frame's units: the half spectrum a
  // real unit multiplies by is the first nx/2 + 1 columns of the same numbers, so a grey frame
  // blurred as one real unit matches a 1-channel frame bit for bit, and one array serves both.
  void kernel_spectrum(const Image& kernel) {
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

  void make_constant_rows() {
    auto line = fftw_alloc<float>(2 * line_stride);
    for (int shape = 0; shape < 2; ++shape) constant_row[shape] = fftw_alloc<fftwf_complex>(static_cast<std::size_t>(pitch[shape]));
    if (border.mode != BlurBorder::Constant) return;
    std::fill(line.get(), line.get() + nx, border.value);
    fftwf_execute_dft_r2c(row_forward[0], line.get(), constant_row[0].get());
    fftwf_complex* cline = reinterpret_cast<fftwf_complex*>(line.get());
    for (int x = 0; x < nx; ++x) cline[x][0] = cline[x][1] = border.value;
    fftwf_execute_dft(row_forward[1], cline, constant_row[1].get());
  }

  void reserve_work(const std::vector<Unit>& units) {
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

  // A real unit's rows go through the complex plan two at a time, x + i y (FFTW's r2c runs a
  // slower half-complex pass), and their half spectra are taken apart here:
  // X[k] = (Z[k] + conj Z[N-k]) / 2, Y[k] = (Z[k] - conj Z[N-k]) / 2i.
  void split_rows(const fftwf_complex* __restrict z, fftwf_complex* __restrict x, fftwf_complex* __restrict y) const {
    for (int k = 0; k < columns[0]; ++k) {
      const int m = k == 0 ? 0 : nx - k;
      const float ar = z[k][0], ai = z[k][1], cr = z[m][0], ci = z[m][1];
      x[k][0] = 0.5f * (ar + cr);
      x[k][1] = 0.5f * (ai - ci);
      if (y) {
        y[k][0] = 0.5f * (ai + ci);
        y[k][1] = 0.5f * (cr - ar);
      }
    }
  }

  // The inverse of split_rows: Z = X + i Y over the full row from the two half spectra (y may be
  // null: zero), the imaginary parts at 0 and N/2 taken as zero as c2r does.
  void join_rows(const fftwf_complex* __restrict x, const fftwf_complex* __restrict y, fftwf_complex* __restrict z) const {
    const int last = nx / 2;
    for (int k = 0; k <= last; ++k) {
      const bool edge = k == 0 || k == last;
      const float xr = x[k][0], xi = edge ? 0.0f : x[k][1];
      const float yr = y ? y[k][0] : 0.0f, yi = y && !edge ? y[k][1] : 0.0f;
      z[k][0] = xr - yi;
      z[k][1] = xi + yr;
      if (!edge) {
        z[nx - k][0] = xr + yi;
        z[nx - k][1] = yr - xi;
      }
    }
  }

  // Pass 1 with the given units, over pairs of rows (2p, 2p + 1). Unless `check` is false, also
  // returns bit d * 4 + c set when channels d < c differ somewhere (bit for bit, as padded lines).
  template <int CH>
  unsigned forward_rows(const Image& frame, const std::vector<Unit>& units, bool check) {
    unsigned all = 0;
    for (int c = 1; c < CH; ++c)
      for (int d = 0; d < c; ++d) all |= 1u << (d * 4 + c);
    std::atomic<unsigned> differ{check ? 0u : all};
    const bool constant = border.mode == BlurBorder::Constant;
    tbb::parallel_for(tbb::blocked_range<int>(0, (height + 1) / 2, 4), [&](const tbb::blocked_range<int>& range) {
      float* base = line_scratch.local().get();
      unsigned found = differ.load(std::memory_order_relaxed);
      for (int p = range.begin(); p != range.end(); ++p) {
        const int rows = std::min(2, height - 2 * p);
        for (int r = 0; r < rows; ++r) {
          const int y = 2 * p + r;
          const float* row = frame.row(y);
          float* lines[CH];
          float* mids[CH];
          for (int c = 0; c < CH; ++c) {
            lines[c] = real_line(base, r * kMaxChannels + c);
            mids[c] = lines[c] + pad_x;
          }
          int pairs = 0;
          if (found == all) {
            // Every pair of channels already known to differ: straight from the frame row into
            // each unit's line (the same bits as the way below).
            for (std::size_t u = 0; u < units.size(); ++u) {
              const Unit& unit = units[u];
              if (!unit.pair()) {
                float* __restrict line = lines[unit.a];
                float* __restrict mid = mids[unit.a];
                for (int x = 0; x < width; ++x) mid[x] = row[x * CH + unit.a];
                std::fill(line, mid, constant ? border.value : mid[0]);
                std::fill(mid + width, line + nx, constant ? border.value : mid[width - 1]);
                continue;
              }
              fftwf_complex* __restrict z = complex_line(base, pairs++);
              fftwf_complex* __restrict mid = z + pad_x;
              for (int x = 0; x < width; ++x) {
                mid[x][0] = row[x * CH + unit.a];
                mid[x][1] = row[x * CH + unit.b];
              }
              const float l0 = constant ? border.value : mid[0][0], l1 = constant ? border.value : mid[0][1];
              const float r0 = constant ? border.value : mid[width - 1][0], r1 = constant ? border.value : mid[width - 1][1];
              for (int x = 0; x < pad_x; ++x) z[x][0] = l0, z[x][1] = l1;
              for (int x = pad_x + width; x < nx; ++x) z[x][0] = r0, z[x][1] = r1;
              fftwf_execute_dft(row_forward[1], z, row_of(work[u].get(), y, pitch[1]));
            }
            continue;
          }
          deinterleave<CH>(row, mids, width);
          for (int c = 0; c < CH; ++c) {
            const float left = constant ? border.value : mids[c][0];
            const float right = constant ? border.value : mids[c][width - 1];
            std::fill(lines[c], mids[c], left);
            // Beyond the right pad up to nx: never reaches a kept pixel (the size makes sure), so
            // any value does; continuing the border keeps the spectrum free of a needless step.
            std::fill(mids[c] + width, lines[c] + nx, right);
          }
          for (int c = 1; c < CH; ++c)
            for (int d = 0; d < c; ++d)
              if (!(found >> (d * 4 + c) & 1u) &&
                  std::memcmp(lines[d], lines[c], sizeof(float) * static_cast<std::size_t>(nx)) != 0)
                found |= 1u << (d * 4 + c);
          for (std::size_t u = 0; u < units.size(); ++u) {
            const Unit& unit = units[u];
            if (!unit.pair()) continue;
            fftwf_complex* __restrict z = complex_line(base, pairs++);
            const float* __restrict re = lines[unit.a];
            const float* __restrict im = lines[unit.b];
            for (int x = 0; x < nx; ++x) {
              z[x][0] = re[x];
              z[x][1] = im[x];
            }
            fftwf_execute_dft(row_forward[1], z, row_of(work[u].get(), y, pitch[1]));
          }
        }
        for (std::size_t u = 0; u < units.size(); ++u) {
          const Unit& unit = units[u];
          if (unit.pair()) continue;
          const float* __restrict re = real_line(base, unit.a);
          const float* __restrict im = real_line(base, (rows == 2 ? kMaxChannels : 0) + unit.a);
          fftwf_complex* __restrict z = complex_line(base, 2);
          for (int x = 0; x < nx; ++x) {
            z[x][0] = re[x];
            z[x][1] = im[x];
          }
          fftwf_complex* spectrum = complex_line(base, 3);
          fftwf_execute_dft(row_forward[1], z, spectrum);
          split_rows(spectrum, row_of(work[u].get(), 2 * p, pitch[0]),
                     rows == 2 ? row_of(work[u].get(), 2 * p + 1, pitch[0]) : nullptr);
        }
      }
      differ.fetch_or(found, std::memory_order_relaxed);
    });
    return differ.load();
  }

  // Pass 2: every column block of every unit, each an independent task.
  void columns_pass(const std::vector<Unit>& units) {
    std::vector<std::pair<int, int>> tasks;  // (unit, block)
    for (std::size_t u = 0; u < units.size(); ++u)
      for (int b = 0; b < blocks[units[u].pair() ? 1 : 0]; ++b) tasks.emplace_back(static_cast<int>(u), b);
    const std::size_t block_size = static_cast<std::size_t>(ny) * kBlock;
    const bool clamp = border.mode == BlurBorder::Clamp;
    const int core_end = pad_y + height, used = height + kh - 1;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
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

  // Pass 3: each unit's rows back, written into its channels of the frame row; channels equal to
  // an earlier one copied from it. first[c]: the distinct channel whose blur channel c receives.
  template <int CH>
  void inverse_rows(Image& frame, const std::vector<Unit>& units, const int* first) {
    tbb::parallel_for(tbb::blocked_range<int>(0, (height + 1) / 2, 4), [&](const tbb::blocked_range<int>& range) {
      float* base = line_scratch.local().get();
      for (int p = range.begin(); p != range.end(); ++p) {
        const int rows = std::min(2, height - 2 * p);
        for (std::size_t u = 0; u < units.size(); ++u) {
          const Unit& unit = units[u];
          if (!unit.pair()) {
            fftwf_complex* joined = complex_line(base, 2);
            fftwf_complex* z = complex_line(base, 3);
            join_rows(row_of(work[u].get(), 2 * p, pitch[0]), rows == 2 ? row_of(work[u].get(), 2 * p + 1, pitch[0]) : nullptr,
                      joined);
            fftwf_execute_dft(row_inverse[1], joined, z);
            for (int r = 0; r < rows; ++r) {
              float* __restrict dst = frame.row(2 * p + r);
              const fftwf_complex* __restrict src = z + pad_x;
              for (int x = 0; x < width; ++x) dst[x * CH + unit.a] = src[x][r];
            }
            continue;
          }
          for (int r = 0; r < rows; ++r) {
            fftwf_complex* z = complex_line(base, 0);
            fftwf_execute_dft(row_inverse[1], row_of(work[u].get(), 2 * p + r, pitch[1]), z);
            float* __restrict dst = frame.row(2 * p + r);
            const fftwf_complex* __restrict src = z + pad_x;
            for (int x = 0; x < width; ++x) {
              dst[x * CH + unit.a] = src[x][0];
              dst[x * CH + unit.b] = src[x][1];
            }
          }
        }
        for (int r = 0; r < rows; ++r) {
          float* __restrict dst = frame.row(2 * p + r);
          for (int c = 0; c < CH; ++c)
            if (first[c] != c)
              for (int x = 0; x < width; ++x) dst[x * CH + c] = dst[x * CH + first[c]];
        }
      }
    });
  }

  // Distinct channels (the first of each set of equal ones) paired in order; one left over is real.
  static std::vector<Unit> units_for(const std::vector<int>& distinct) {
    std::vector<Unit> units;
    for (std::size_t i = 0; i < distinct.size(); i += 2)
      units.push_back(i + 1 < distinct.size() ? Unit{distinct[i], distinct[i + 1]} : Unit{distinct[i], -1});
    return units;
  }

  template <int CH>
  void apply_n(Image& frame) {
    // Grey frames (the paper's light masks are black shapes on white) have equal channels: blur
    // one and write it to all of them. The units depend on which channels are equal, found in
    // pass 1; it first assumes the last frame's, and runs again in the rare frame where that
    // was wrong, so the result depends on this frame alone.
    if (layout.empty()) {
      std::vector<int> all(CH);
      for (int c = 0; c < CH; ++c) all[static_cast<std::size_t>(c)] = c;
      layout = units_for(all);
    }
    reserve_work(layout);
    const unsigned differ = forward_rows<CH>(frame, layout, true);
    std::vector<int> distinct;
    int first[CH];
    for (int c = 0; c < CH; ++c) {
      first[c] = c;
      for (int d : distinct)
        if (!(differ >> (d * 4 + c) & 1u)) {
          first[c] = d;
          break;
        }
      if (first[c] == c) distinct.push_back(c);
    }
    const std::vector<Unit> units = units_for(distinct);
    if (units != layout) {
      layout = units;
      reserve_work(layout);
      forward_rows<CH>(frame, layout, false);
    }
    columns_pass(layout);
    inverse_rows<CH>(frame, layout, first);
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
  m.columns[0] = m.nx / 2 + 1;
  m.columns[1] = m.nx;
  for (int shape = 0; shape < 2; ++shape) {
    int p = static_cast<int>(round_up(static_cast<std::size_t>(m.columns[shape]), 8));
    if ((p & (p - 1)) == 0) p += 8;
    m.pitch[shape] = p;
    m.blocks[shape] = (m.columns[shape] + kBlock - 1) / kBlock;
  }
  m.line_stride = round_up(static_cast<std::size_t>(m.nx), 16);
  m.make_plans();
  // Point symmetry about the centre (odd sizes only: an even side has no centre pixel) makes
  // the spectrum real; its imaginary parts are then rounding noise, and dropped.
  m.real_kernel = m.kw % 2 == 1 && m.kh % 2 == 1;
  for (int ky = 0; ky < m.kh && m.real_kernel; ++ky)
    for (int kx = 0; kx < m.kw && m.real_kernel; ++kx)
      m.real_kernel = kernel.at(kx, ky) == kernel.at(m.kw - 1 - kx, m.kh - 1 - ky);
  m.kernel_spectrum(kernel);
  m.make_constant_rows();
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
