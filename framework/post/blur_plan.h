#pragma once
// The blur's plan and buffers (SoftShadowBlur::Impl), shared by its passes; internal to
// framework/post. Frequency-domain convolution, hand-split into 1-D passes so that TBB can run
// them and the result does not depend on the thread count (see blur.h). The frame's distinct
// channels are grouped into units: two channels a, b share one complex transform of a + i b (the
// kernel is real, so its blur is blur(a) + i blur(b)); a channel left over is a real unit, whose
// rows go through the same complex plan two at a time and are taken apart into half spectra.
//   1. rows, two at a time (blur_rows.cpp): de-interleave and pad every channel of the frame row
//      in one read (while channels may still be equal, compare them bit for bit as padded
//      lines), and transform each unit's rows into its spectrum array, which holds the frame's
//      rows only;
//   2. columns (blur_columns.cpp), in blocks of kBlock adjacent frequencies of one unit: gather
//      the block's rows, transposed, into a scratch that stays in L2 (the padding rows above and
//      below the frame are made there, from the edge rows, the constant border's spectrum row, or
//      zero), c2c forward out of place, multiply by the kernel's spectrum, c2c back, and scatter
//      only the rows that survive the crop;
//   3. rows again (blur_rows.cpp): back-transform each unit's rows and write the kept pixels of
//      its channels into the frame; channels equal to an earlier one are copied from it.
// The kernel's spectrum goes through the complex row plan and the column plans, once
// (blur_plan.cpp, with the plans and buffers). A kernel that is point-symmetric about its centre
// (the disk) has a real spectrum, kept as floats only. The passes are member templates defined
// out of line and instantiated for 1 to 4 channels in their own files; gather() stays here,
// inline, for the two files that use it.
#include <fftw3.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "framework/post/blur.h"
#include "framework/post/blur_memory.h"

namespace lp {

namespace blur_detail {

// What one transform carries: one channel through the real (r2c) transform, or two distinct
// channels a + i b through the complex one (the kernel is real, so the blur of a + i b is
// blur(a) + i blur(b), for the price of about one r2c transform each, in faster codelets).
struct Unit {
  int a = 0, b = -1;  // b < 0: a real unit
  bool pair() const { return b >= 0; }
  bool operator==(const Unit&) const = default;
};

}  // namespace blur_detail

struct SoftShadowBlur::Impl {
  using Unit = blur_detail::Unit;
  // Complex columns per block: the scratch (two halves of padded height x kBlock complex, 295 KB at
  // 1152) stays in a core's L2 through gather, both transforms, the product and the scatter; each
  // gathered row is 128 contiguous bytes (16 was at least as fast as 8, 32 and 64 in a
  // micro-benchmark of this pass).
  static constexpr int kBlock = 16;
  static constexpr int kMaxChannels = 4;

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
  blur_detail::FftwBuffer<float> spectrum_real;
  blur_detail::FftwBuffer<fftwf_complex> spectrum_complex;
  blur_detail::FftwBuffer<fftwf_complex> constant_row[2];    // the spectra of a padded row of border.value (+ i value)
  std::vector<Unit> layout;                                  // the last frame's; the next frame is first tried with it
  std::vector<blur_detail::HugeBuffer<fftwf_complex>> work;  // per unit: the frame's height x pitch
  std::vector<std::size_t> work_size;
  // Per-thread scratch, allocated once: a fresh buffer per task would page-fault every frame.
  // Lines: kMaxChannels real lines for each of two rows, then four complex lines (2 line_stride
  // floats each).
  tbb::enumerable_thread_specific<blur_detail::FftwBuffer<float>> line_scratch{
      [this] { return blur_detail::fftw_alloc<float>(line_stride * (2 * kMaxChannels + 8)); }};
  tbb::enumerable_thread_specific<blur_detail::FftwBuffer<fftwf_complex>> block_scratch{
      [this] { return blur_detail::fftw_alloc<fftwf_complex>(2 * static_cast<std::size_t>(ny) * kBlock); }};
  fftwf_plan row_forward[2] = {nullptr, nullptr}, row_inverse[2] = {nullptr, nullptr};
  // Column plans by block width (kBlock, and the last block of each shape).
  fftwf_plan col_forward[kBlock + 1] = {}, col_inverse[kBlock + 1] = {};

  ~Impl();

  static fftwf_complex* row_of(fftwf_complex* base, int y, int pitch) {
    return base + static_cast<std::size_t>(y) * static_cast<std::size_t>(pitch);
  }
  float* real_line(float* base, int c) const { return base + static_cast<std::size_t>(c) * line_stride; }
  fftwf_complex* complex_line(float* base, int i) const {
    return reinterpret_cast<fftwf_complex*>(base + (2 * kMaxChannels + 2 * static_cast<std::size_t>(i)) * line_stride);
  }
  int block_width(int shape, int b) const { return std::min(kBlock, columns[shape] - b * kBlock); }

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
          for (std::size_t off = 0; off < bytes; off += 64)
            __builtin_prefetch(reinterpret_cast<const char*>(ahead + col) + off);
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

  // blur_plan.cpp: the plans, the kernel's spectrum, the constant border's row spectra, buffers.
  void make_plans();
  void kernel_line(const Image& kernel, int yp, float* line) const;
  void kernel_spectrum(const Image& kernel);
  void make_constant_rows();
  void reserve_work(const std::vector<Unit>& units);

  // blur_rows.cpp, for CH = 1 to kMaxChannels: pass 1 (returns which channels differ, see there)
  // and pass 3, and the split and join of a real unit's paired rows (inline, used there alone:
  // out of line, join_rows was a call per row pair).
  template <int CH>
  unsigned forward_rows(const Image& frame, const std::vector<Unit>& units, bool check);
  template <int CH>
  void inverse_rows(Image& frame, const std::vector<Unit>& units, const int* first);
  // forward_rows' steps for one row (straight, or through padded lines that are compared) and
  // for a row pair's real units.
  template <int CH>
  inline void forward_row_direct(const float* row, int y, const std::vector<Unit>& units, float* base,
                                 float* const* lines, float* const* mids);
  template <int CH>
  inline unsigned forward_row_padded(const float* row, int y, const std::vector<Unit>& units, float* base,
                                     float* const* lines, float* const* mids, unsigned found);
  inline void forward_real_units(const std::vector<Unit>& units, float* base, int p, int rows);
  inline void split_rows(const fftwf_complex* __restrict z, fftwf_complex* __restrict x,
                         fftwf_complex* __restrict y) const;
  inline void join_rows(const fftwf_complex* __restrict x, const fftwf_complex* __restrict y,
                        fftwf_complex* __restrict z) const;
  // blur_columns.cpp: pass 2.
  void columns_pass(const std::vector<Unit>& units);

  // blur.cpp: the channel grouping and the three passes for one frame.
  static std::vector<Unit> units_for(const std::vector<int>& distinct);
  template <int CH>
  void apply_n(Image& frame);
  void apply(Image& frame);
};

}  // namespace lp
