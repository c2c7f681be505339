#include "framework/objective/difference_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp {

namespace {

// One row of R's summed-area table from column x_begin on: run += R(x), out[x + 1] = above[x + 1]
// + run, with R = double(G) - M: DifferenceMap::compute's operations, in its order.
// M is the bit row `m` (bit x & 63 of word x >> 6).
inline void sweep_row(const float* g, const std::uint64_t* m, const double* above, double* out, int x_begin, int w,
                      double& run) {
  for (int x = x_begin; x < w; ++x) {
    const double r = static_cast<double>(g[x]) - static_cast<int>((m[x >> 6] >> (x & 63)) & 1);
    run += r;
    out[x + 1] = above[x + 1] + run;
  }
}

#if defined(__SSE2__)
// Floats p[0], p[1] as two doubles.
inline __m128d load2_floats(const float* p) {
  return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
// Mask values as doubles for a 4-bit index b3 b2 b1 b0 = (row b at x + 1, row b at x, row a at
// x + 1, row a at x): the lane pairs {(b0, b2), (b1, b3)} of columns x and x + 1.
struct MaskPairs {
  alignas(16) double v[16][4];
  constexpr MaskPairs() : v() {
    for (int i = 0; i < 16; ++i) {
      v[i][0] = i & 1;
      v[i][1] = (i >> 2) & 1;
      v[i][2] = (i >> 1) & 1;
      v[i][3] = (i >> 3) & 1;
    }
  }
};
constexpr MaskPairs kMaskPairs;
#endif

// Sets bits [x0, x0 + n) of a bit row, 1 <= n <= 64: two words, no branch (the row has a spare
// word at its end).
inline void set_bits(std::uint64_t* row, int x0, int n) {
  const std::uint64_t ones = ~0ull >> (64 - n);
  const unsigned shift = static_cast<unsigned>(x0) & 63;
  std::uint64_t* p = row + (x0 >> 6);
  p[0] |= ones << shift;
  p[1] |= (ones >> 1) >> (63 - shift);
}

// Rows per sweep step (measured: 2, 4 and 8 run equally fast; 4 keeps every value in registers).
constexpr int kRows = 4;

// K consecutive rows of the table (K even): out[k] from out[k - 1], out[0] from `above` (which
// may be out[K - 1]: each column block reads it before writing it). Each row's running sum is a
// serial chain of additions; two rows share an SSE2 register (one lane each), so the chains of
// K rows advance together, every lane doing exactly the scalar operation of sweep_row. The pass
// is bound by conversions and shuffles, hence the conversion straight from memory and the mask
// by table look-up.

template <int K>
void sweep_rows(const float* const* g_in, const std::uint64_t* const* m_in, const double* above, double* const* out_in,
                int w) {
  static_assert(K % 2 == 0);
  constexpr int P = K / 2;
  // Local copies: the stores below could otherwise alias the pointer arrays and force reloads.
  const float* g[K];
  const std::uint64_t* m[K];
  double* out[K];
  for (int k = 0; k < K; ++k) {
    g[k] = g_in[k];
    m[k] = m_in[k];
    out[k] = out_in[k];
  }
  int x = 0;
  double run[K] = {};
#if defined(__SSE2__)
  __m128d chain[P];
  for (int p = 0; p < P; ++p) chain[p] = _mm_setzero_pd();
  for (; x + 4 <= w; x += 4) {
    __m128d r[P][4];
    for (int p = 0; p < P; ++p) {
      // The lane pairs (row 2p, row 2p + 1) of R at columns x .. x + 3, then their running sums.
      // G: two floats of each row converted in one step (no shuffle), then paired up.
      const __m128d a0 = load2_floats(g[2 * p] + x), a1 = load2_floats(g[2 * p] + x + 2);
      const __m128d b0 = load2_floats(g[2 * p + 1] + x), b1 = load2_floats(g[2 * p + 1] + x + 2);
      // M: each row's 4 mask bits (x is a multiple of 4, so they lie in one word), looked up in
      // pairs of columns.
      const std::uint64_t na = m[2 * p][x >> 6] >> (x & 63), nb = m[2 * p + 1][x >> 6] >> (x & 63);
      const double* mlo = kMaskPairs.v[(na & 3) | ((nb & 3) << 2)];
      const double* mhi = kMaskPairs.v[((na >> 2) & 3) | (nb & 12)];
      r[p][0] = _mm_sub_pd(_mm_unpacklo_pd(a0, b0), _mm_load_pd(mlo));
      r[p][1] = _mm_sub_pd(_mm_unpackhi_pd(a0, b0), _mm_load_pd(mlo + 2));
      r[p][2] = _mm_sub_pd(_mm_unpacklo_pd(a1, b1), _mm_load_pd(mhi));
      r[p][3] = _mm_sub_pd(_mm_unpackhi_pd(a1, b1), _mm_load_pd(mhi + 2));
      for (int i = 0; i < 4; ++i) r[p][i] = chain[p] = _mm_add_pd(chain[p], r[p][i]);
    }
    // Back to rows (columns x, x + 1 and x + 2, x + 3), and down the table: row k = row k - 1 + run.
    __m128d ta = _mm_loadu_pd(above + x + 1), tb = _mm_loadu_pd(above + x + 3);
    for (int p = 0; p < P; ++p) {
      ta = _mm_add_pd(ta, _mm_unpacklo_pd(r[p][0], r[p][1]));
      tb = _mm_add_pd(tb, _mm_unpacklo_pd(r[p][2], r[p][3]));
      _mm_storeu_pd(out[2 * p] + x + 1, ta);
      _mm_storeu_pd(out[2 * p] + x + 3, tb);
      ta = _mm_add_pd(ta, _mm_unpackhi_pd(r[p][0], r[p][1]));
      tb = _mm_add_pd(tb, _mm_unpackhi_pd(r[p][2], r[p][3]));
      _mm_storeu_pd(out[2 * p + 1] + x + 1, ta);
      _mm_storeu_pd(out[2 * p + 1] + x + 3, tb);
    }
  }
  for (int p = 0; p < P; ++p) {
    run[2 * p] = _mm_cvtsd_f64(chain[p]);
    run[2 * p + 1] = _mm_cvtsd_f64(_mm_unpackhi_pd(chain[p], chain[p]));
  }
#endif
  for (int k = 0; k < K; ++k) sweep_row(g[k], m[k], k ? out[k - 1] : above, out[k], x, w, run[k]);
}

}  // namespace

void DifferenceMap::compute(const Image& guide, const std::vector<std::uint8_t>& mask) {
  width_ = guide.width;
  height_ = guide.height;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  // Every entry but row 0 and column 0 is written below: zero only those (re-zeroing the whole
  // table cost as much as a quarter of the pass).
  table_.resize(stride * (height_ + 1));
  std::fill(table_.begin(), table_.begin() + static_cast<std::ptrdiff_t>(stride), 0.0);
  for (int y = 1; y <= height_; ++y) table_[static_cast<std::size_t>(y) * stride] = 0.0;
  double abs_sum = 0.0;
  for (int y = 0; y < height_; ++y) {
    const float* g = guide.row(y);
    const std::uint8_t* m = mask.data() + static_cast<std::size_t>(y) * width_;
    const double* above = table_.data() + static_cast<std::size_t>(y) * stride;
    double* here = table_.data() + static_cast<std::size_t>(y + 1) * stride;
    double run = 0.0;
    for (int x = 0; x < width_; ++x) {
      const double r = static_cast<double>(g[x]) - m[x];
      run += r;
      abs_sum += std::fabs(r);
      here[x + 1] = above[x + 1] + run;
    }
  }
  z_ = abs_sum / (static_cast<double>(width_) * height_);
}

void DifferenceMap::compute(int width, int height, const std::vector<double>& residual, double z) {
  if (residual.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("DifferenceMap: residual size differs from width x height");
  width_ = width;
  height_ = height;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  table_.assign(stride * (height_ + 1), 0.0);
  for (int y = 0; y < height_; ++y) {
    const double* r = residual.data() + static_cast<std::size_t>(y) * width_;
    const double* above = table_.data() + static_cast<std::size_t>(y) * stride;
    double* here = table_.data() + static_cast<std::size_t>(y + 1) * stride;
    double run = 0.0;
    for (int x = 0; x < width_; ++x) {
      run += r[x];
      here[x + 1] = above[x + 1] + run;
    }
  }
  z_ = z;
}

double DifferenceMap::sum(int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  auto t = [&](int x, int y) { return table_[static_cast<std::size_t>(y) * stride + x]; };
  return t(x1, y1) - t(x0, y1) - t(x1, y0) + t(x0, y0);
}

double DifferenceMap::mean(int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  return n > 0 ? sum(x0, y0, x1, y1) / n : 0.0;
}

void CellIndices::lattice_cell(int column, int row, int width, int height, int& x0, int& y0, int& x1, int& y1) const {
  x0 = column * cell_size;
  y0 = row * cell_size;
  x1 = std::min(width, x0 + cell_size);
  y1 = std::min(height, y0 + cell_size);
}

void instance_cell(const Instance& inst, double factor, int width, int height, int& x0, int& y0, int& x1, int& y1) {
  const double half = 0.5 * std::max(1.0, inst.scale * factor);
  auto to_int = [](double v, int hi) {
    return static_cast<int>(std::clamp(std::lround(v), -1L, static_cast<long>(hi) + 1));
  };
  x0 = std::clamp(to_int(inst.x - half, width), 0, width);
  x1 = std::clamp(to_int(inst.x + half, width), 0, width);
  y0 = std::clamp(to_int(inst.y - half, height), 0, height);
  y1 = std::clamp(to_int(inst.y + half, height), 0, height);
}

CellIndices compute_cell_indices(const DifferenceMap& map, const Pattern& pattern, int cell_size,
                                 double instance_cell_factor) {
  CellIndices c;
  c.cell_size = std::max(1, cell_size);
  c.columns = (map.width() + c.cell_size - 1) / c.cell_size;
  c.rows = (map.height() + c.cell_size - 1) / c.cell_size;
  c.lattice.resize(static_cast<std::size_t>(c.columns) * c.rows);
  for (int r = 0; r < c.rows; ++r)
    for (int q = 0; q < c.columns; ++q) {
      int x0, y0, x1, y1;
      c.lattice_cell(q, r, map.width(), map.height(), x0, y0, x1, y1);
      c.lattice[static_cast<std::size_t>(r) * c.columns + q] = map.mean(x0, y0, x1, y1);
    }
  c.instance.resize(pattern.instances.size());
  for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
    int x0, y0, x1, y1;
    instance_cell(pattern.instances[i], instance_cell_factor, map.width(), map.height(), x0, y0, x1, y1);
    c.instance[i] = map.mean(x0, y0, x1, y1);
  }
  return c;
}

namespace {

// The binary render as bit rows, in s.mask (all zero between calls). An instance's spans are
// collected, then set (as in MeanAbsDifference::evaluate: the two loops run faster apart than fused).
std::uint64_t* render_bits(const Pattern& pattern, const ShapeSet& shapes, std::size_t words, CellScratch& s) {
  const int w = pattern.width, h = pattern.height;
  if (s.mask.size() != words * h || !s.mask_clean) s.mask.assign(words * h, 0);
  s.mask_clean = false;
  std::uint64_t* mask = s.mask.data();
  auto& spans = s.spans;
  auto collect = [&](int y, int x0, int x1) { spans.push_back({y, x0, x1}); };
  for (const auto& inst : pattern.instances) {
    spans.clear();
    rasterize_instance(*shapes[inst.shape], inst, w, h, s.raster, collect);
    for (const auto& sp : spans) {
      std::uint64_t* row = mask + static_cast<std::size_t>(sp.y) * words;
      int x0 = sp.x0;
      for (; sp.x1 - x0 > 64; x0 += 64) set_bits(row, x0, 64);
      set_bits(row, x0, sp.x1 - x0);
    }
  }
  return mask;
}

// Which table rows the cells need: the lattice's corner rows, and each instance cell's top and
// bottom row (bucketed by row, a counting sort).
void plan_table_rows(const Pattern& pattern, double instance_cell_factor, const CellIndices& c, CellScratch& s) {
  const int w = pattern.width, h = pattern.height, cs = c.cell_size;
  const std::size_t n_inst = pattern.instances.size();
  s.lattice_row.assign(static_cast<std::size_t>(h) + 1, -1);
  for (int k = 0; k <= c.rows; ++k) s.lattice_row[std::min(k * cs, h)] = k;
  s.corners.resize(static_cast<std::size_t>(c.rows + 1) * (c.columns + 1));
  s.cells.resize(n_inst);
  s.bucket_start.assign(static_cast<std::size_t>(h) + 2, 0);
  for (std::size_t i = 0; i < n_inst; ++i) {
    CellScratch::Cell& cell = s.cells[i];
    instance_cell(pattern.instances[i], instance_cell_factor, w, h, cell.x0, cell.y0, cell.x1, cell.y1);
    if (cell.x1 <= cell.x0 || cell.y1 <= cell.y0) continue;
    ++s.bucket_start[cell.y0 + 1];
    ++s.bucket_start[cell.y1 + 1];
  }
  for (int y = 0; y <= h; ++y) s.bucket_start[y + 1] += s.bucket_start[y];
  s.bucket.resize(s.bucket_start[h + 1]);
  // Fill with a cursor per row, then shift the starts back.
  for (std::size_t i = 0; i < n_inst; ++i) {
    const CellScratch::Cell& cell = s.cells[i];
    if (cell.x1 <= cell.x0 || cell.y1 <= cell.y0) continue;
    s.bucket[s.bucket_start[cell.y0]++] = static_cast<std::uint32_t>(2 * i);
    s.bucket[s.bucket_start[cell.y1]++] = static_cast<std::uint32_t>(2 * i + 1);
  }
  for (int y = h; y > 0; --y) s.bucket_start[y] = s.bucket_start[y - 1];
  s.bucket_start[0] = 0;
}

// Table row y (t) to the corners and instance cells that need it.
void serve_row(int y, const double* t, int w, const CellIndices& c, CellScratch& s) {
  const int corner_columns = c.columns + 1;
  if (const int k = s.lattice_row[y]; k >= 0) {
    double* dst = s.corners.data() + static_cast<std::size_t>(k) * corner_columns;
    for (int j = 0; j < corner_columns; ++j) dst[j] = t[std::min(j * c.cell_size, w)];
  }
  for (int b = s.bucket_start[y]; b < s.bucket_start[y + 1]; ++b) {
    CellScratch::Cell& cell = s.cells[s.bucket[b] >> 1];
    if (s.bucket[b] & 1) {
      cell.t01 = t[cell.x0];
      cell.t11 = t[cell.x1];
    } else {
      cell.t00 = t[cell.x0];
      cell.t10 = t[cell.x1];
    }
  }
}

// The sweep: table rows y + 1 .. y + kRows from rows y .. y + kRows - 1 of R, into kRows
// rolling rows (the last holds the newest); each mask row is cleared once swept.
void sweep_table(const Image& guide, std::uint64_t* mask, std::size_t words, const CellIndices& c, CellScratch& s) {
  const int w = guide.width, h = guide.height;
  const std::size_t stride = static_cast<std::size_t>(w) + 1;
  s.rows.resize(kRows * stride);
  double* buf[kRows];
  for (int k = 0; k < kRows; ++k) {
    buf[k] = s.rows.data() + k * stride;
    buf[k][0] = 0.0;
  }
  std::fill(buf[kRows - 1], buf[kRows - 1] + stride, 0.0);  // table row 0
  serve_row(0, buf[kRows - 1], w, c, s);
  int y = 0;
  for (; y + kRows <= h; y += kRows) {
    const float* g[kRows];
    const std::uint64_t* m[kRows];
    for (int k = 0; k < kRows; ++k) {
      g[k] = guide.row(y + k);
      m[k] = mask + static_cast<std::size_t>(y + k) * words;
    }
    sweep_rows<kRows>(g, m, buf[kRows - 1], buf, w);
    for (int k = 0; k < kRows; ++k) serve_row(y + k + 1, buf[k], w, c, s);
    std::fill_n(mask + static_cast<std::size_t>(y) * words, kRows * words, 0);
  }
  for (int k = 0; y < h; ++y, ++k) {  // the last h % kRows rows, into buf[0 .. kRows - 2]
    std::uint64_t* const m = mask + static_cast<std::size_t>(y) * words;
    double run = 0.0;
    sweep_row(guide.row(y), m, k ? buf[k - 1] : buf[kRows - 1], buf[k], 0, w, run);
    serve_row(y + 1, buf[k], w, c, s);
    std::fill_n(m, words, 0);
  }
  s.mask_clean = true;
}

// g = sum / N from the corners, with DifferenceMap::mean's operations.
void cell_means(int w, int h, const CellScratch& s, CellIndices& c) {
  const int corner_columns = c.columns + 1;
  for (int r = 0; r < c.rows; ++r)
    for (int q = 0; q < c.columns; ++q) {
      int x0, y0, x1, y1;
      c.lattice_cell(q, r, w, h, x0, y0, x1, y1);
      const double n = static_cast<double>(x1 - x0) * (y1 - y0);
      const double* top = s.corners.data() + static_cast<std::size_t>(r) * corner_columns + q;
      const double* bottom = top + corner_columns;
      c.lattice[static_cast<std::size_t>(r) * c.columns + q] =
          n > 0 ? (bottom[1] - bottom[0] - top[1] + top[0]) / n : 0.0;
    }
  for (std::size_t i = 0; i < c.instance.size(); ++i) {
    const CellScratch::Cell& cell = s.cells[i];
    const double n = static_cast<double>(cell.x1 - cell.x0) * (cell.y1 - cell.y0);
    const bool empty = cell.x1 <= cell.x0 || cell.y1 <= cell.y0;
    c.instance[i] = n > 0 ? (empty ? 0.0 : cell.t11 - cell.t01 - cell.t10 + cell.t00) / n : 0.0;
  }
}

}  // namespace

void compute_cell_indices(const Image& guide, const Pattern& pattern, const ShapeSet& shapes, int cell_size,
                          double instance_cell_factor, CellScratch& s, CellIndices& c) {
  const int w = pattern.width, h = pattern.height;
  if (guide.width != w || guide.height != h || guide.channels != 1)
    throw std::invalid_argument("compute_cell_indices: the guide must be 1-channel at the pattern's size");
  c.cell_size = std::max(1, cell_size);
  c.columns = (w + c.cell_size - 1) / c.cell_size;
  c.rows = (h + c.cell_size - 1) / c.cell_size;
  c.lattice.resize(static_cast<std::size_t>(c.columns) * c.rows);
  c.instance.resize(pattern.instances.size());
  const std::size_t words = static_cast<std::size_t>(w + 63) / 64 + 1;
  std::uint64_t* mask = render_bits(pattern, shapes, words, s);
  plan_table_rows(pattern, instance_cell_factor, c, s);
  sweep_table(guide, mask, words, c, s);
  cell_means(w, h, s, c);
}

Image difference_picture(const Image& guide, const std::vector<std::uint8_t>& mask) {
  Image out(guide.width, guide.height, 3);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const float g = guide.data[i], m = mask[i];
    const float r = g - m;
    const float agree = 0.35f * std::min(g, m);
    out.data[3 * i + 0] = agree + std::max(-r, 0.0f);
    out.data[3 * i + 1] = agree;
    out.data[3 * i + 2] = agree + std::max(r, 0.0f);
  }
  return out;
}

}  // namespace lp
