// Passes 1 and 3 of the blur (blur_plan.h describes all three): the frame's rows into each
// unit's spectrum array and back.
#include "framework/post/blur_plan.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstring>

namespace lp {

using namespace blur_detail;

// A real unit's rows go through the complex plan two at a time, x + i y (FFTW's r2c runs a
// slower half-complex pass), and their half spectra are taken apart here:
// X[k] = (Z[k] + conj Z[N-k]) / 2, Y[k] = (Z[k] - conj Z[N-k]) / 2i.
inline void SoftShadowBlur::Impl::split_rows(const fftwf_complex* __restrict z, fftwf_complex* __restrict x,
                                             fftwf_complex* __restrict y) const {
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
inline void SoftShadowBlur::Impl::join_rows(const fftwf_complex* __restrict x, const fftwf_complex* __restrict y,
                                            fftwf_complex* __restrict z) const {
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

// Pass 1, one row when every pair of channels is already known to differ: straight from the
// frame row into each unit's line (the same bits as forward_row_padded).
template <int CH>
inline void SoftShadowBlur::Impl::forward_row_direct(const float* row, int y, const std::vector<Unit>& units,
                                                     float* base, float* const* lines, float* const* mids) {
  const bool constant = border.mode == BlurBorder::Constant;
  int pairs = 0;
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
}

// Pass 1, one row by way of padded channel lines, which are compared for the channel pairs not
// yet known to differ; returns `found` with the pairs found differing here added.
template <int CH>
inline unsigned SoftShadowBlur::Impl::forward_row_padded(const float* row, int y, const std::vector<Unit>& units,
                                                         float* base, float* const* lines, float* const* mids,
                                                         unsigned found) {
  const bool constant = border.mode == BlurBorder::Constant;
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
  int pairs = 0;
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
  return found;
}

// Pass 1's real units for row pair p: both rows' lines through one complex transform, split.
inline void SoftShadowBlur::Impl::forward_real_units(const std::vector<Unit>& units, float* base, int p, int rows) {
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

// Pass 1 with the given units, over pairs of rows (2p, 2p + 1). Unless `check` is false, also
// returns bit d * 4 + c set when channels d < c differ somewhere (bit for bit, as padded lines).
template <int CH>
unsigned SoftShadowBlur::Impl::forward_rows(const Image& frame, const std::vector<Unit>& units, bool check) {
  unsigned all = 0;
  for (int c = 1; c < CH; ++c)
    for (int d = 0; d < c; ++d) all |= 1u << (d * 4 + c);
  std::atomic<unsigned> differ{check ? 0u : all};
  tbb::parallel_for(tbb::blocked_range<int>(0, (height + 1) / 2, 4), [&](const tbb::blocked_range<int>& range) {
    float* base = line_scratch.local().get();
    unsigned found = differ.load(std::memory_order_relaxed);
    for (int p = range.begin(); p != range.end(); ++p) {
      const int rows = std::min(2, height - 2 * p);
      for (int r = 0; r < rows; ++r) {
        const int y = 2 * p + r;
        float* lines[CH];
        float* mids[CH];
        for (int c = 0; c < CH; ++c) {
          lines[c] = real_line(base, r * kMaxChannels + c);
          mids[c] = lines[c] + pad_x;
        }
        if (found == all) forward_row_direct<CH>(frame.row(y), y, units, base, lines, mids);
        else found = forward_row_padded<CH>(frame.row(y), y, units, base, lines, mids, found);
      }
      forward_real_units(units, base, p, rows);
    }
    differ.fetch_or(found, std::memory_order_relaxed);
  });
  return differ.load();
}

// Pass 3: each unit's rows back, written into its channels of the frame row; channels equal to
// an earlier one copied from it. first[c]: the distinct channel whose blur channel c receives.
template <int CH>
void SoftShadowBlur::Impl::inverse_rows(Image& frame, const std::vector<Unit>& units, const int* first) {
  tbb::parallel_for(tbb::blocked_range<int>(0, (height + 1) / 2, 4), [&](const tbb::blocked_range<int>& range) {
    float* base = line_scratch.local().get();
    for (int p = range.begin(); p != range.end(); ++p) {
      const int rows = std::min(2, height - 2 * p);
      for (std::size_t u = 0; u < units.size(); ++u) {
        const Unit& unit = units[u];
        if (!unit.pair()) {
          fftwf_complex* joined = complex_line(base, 2);
          fftwf_complex* z = complex_line(base, 3);
          join_rows(row_of(work[u].get(), 2 * p, pitch[0]),
                    rows == 2 ? row_of(work[u].get(), 2 * p + 1, pitch[0]) : nullptr, joined);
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

// Every channel count the blur takes (SoftShadowBlur checks 1 to kMaxChannels).
template unsigned SoftShadowBlur::Impl::forward_rows<1>(const Image&, const std::vector<Unit>&, bool);
template unsigned SoftShadowBlur::Impl::forward_rows<2>(const Image&, const std::vector<Unit>&, bool);
template unsigned SoftShadowBlur::Impl::forward_rows<3>(const Image&, const std::vector<Unit>&, bool);
template unsigned SoftShadowBlur::Impl::forward_rows<4>(const Image&, const std::vector<Unit>&, bool);
template void SoftShadowBlur::Impl::inverse_rows<1>(Image&, const std::vector<Unit>&, const int*);
template void SoftShadowBlur::Impl::inverse_rows<2>(Image&, const std::vector<Unit>&, const int*);
template void SoftShadowBlur::Impl::inverse_rows<3>(Image&, const std::vector<Unit>&, const int*);
template void SoftShadowBlur::Impl::inverse_rows<4>(Image&, const std::vector<Unit>&, const int*);

}  // namespace lp
