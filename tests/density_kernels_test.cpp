// density's change-scoring kernels (framework/objective/density_kernels.h) against plain int64
// loops, at the extremes their integer widths are chosen for: rows wider than a lane's 64 terms,
// changes of full magnitude (2^24), every sigma's taps.
#include <gtest/gtest.h>

#include <cstdint>
#include <algorithm>
#include <cstdlib>
#include <vector>

#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_pair_rows.h"

namespace lp {
namespace {

TEST(DensityKernels, ScoreBlockEqualsTheSumOverWideRowsOfFullChanges) {
  Stream rng(5, 0, 0, Purpose::Test);
  const int width = 1203, rows = 3, n = 1201, stride = 1208;  // 300 vectors a row: past 64 a lane
  std::vector<std::int32_t> t(static_cast<std::size_t>(width) * rows + 8), b(t.size()),
      d(static_cast<std::size_t>(stride) * rows);
  const auto unit = static_cast<std::int32_t>(kDensityUnit);
  for (auto& v : t) v = static_cast<std::int32_t>(rng.below(unit + 1));
  for (auto& v : b) v = static_cast<std::int32_t>(rng.below(unit + 1));
  for (auto& v : d) v = rng.below(2) ? unit : -unit;  // the largest change a pixel can take
  std::int64_t want = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < n; ++x) {
      const std::int64_t e =
          std::int64_t{t[static_cast<std::size_t>(y) * width + x]} - b[static_cast<std::size_t>(y) * width + x];
      want += std::llabs(e - d[static_cast<std::size_t>(y) * stride + x]) - std::llabs(e);
    }
  EXPECT_EQ(density_kernels::score_block(t.data(), b.data(), width, d.data(), stride, n, rows), want);
}

// Flips (+1 or -1 segments, a solid block of +1 among them, so sums reach 2^24) in H rows of
// W pixels, blurred along rows into pair rows as density_incremental.cpp lays them out, then along
// columns for every output row from r above the block to r below it, through each window the
// objective uses (both parities of its first row): column_row() equal to the 2-D blur in int64,
// column_score_row() equal to the int64 sum of |e - d| - |e| over rows wider than its 256-pixel
// widening, against t and b at the extremes.
TEST(DensityKernels, PairRowsColumnsAndScoresEqualTheDirectBlurAtEverySigma) {
  Stream rng(7, 0, 0, Purpose::Test);
  for (const double sigma : {0.25, 1.0, 3.0, 12.0}) {
    const std::vector<std::int32_t> taps = density_taps(sigma);
    const int r = static_cast<int>(taps.size() / 2), H = 2 * r + 5, W = 300;
    std::vector<int> flip(static_cast<std::size_t>(H) * W, 0);
    const density_kernels::SegmentBlurs blurs(taps);
    const density_kernels::TapPairTables tables(taps);
    const std::ptrdiff_t pstride = 2 * density_kernels::padded(W + 2 * r + density_kernels::kLanes16);
    std::vector<std::int16_t> rows(static_cast<std::size_t>(pstride) * ((H + 2) / 2), 0);
    for (int y = 0; y < H; ++y) {
      auto add = [&](int x0, int x1, int sgn) {
        for (int x = x0; x < x1; ++x) flip[static_cast<std::size_t>(y) * W + x] = sgn;
        density_kernels::add_segment_to_pair_row(blurs, rows.data() + (y / 2) * pstride + 2 * x0, (y & 1) != 0, x1 - x0,
                                                 sgn);
      };
      add(0, 150, 1);  // longer than SegmentBlurs' pieces, every row: the block's middle reaches 2^24
      for (int x = 160; x + 12 < W; x += 13 + static_cast<int>(rng.below(9)))
        add(x, x + 1 + static_cast<int>(rng.below(12)), rng.below(2) ? 1 : -1);
    }
    const int gw = W + 2 * r, n8 = density_kernels::padded(gw);
    std::vector<std::int32_t> t(static_cast<std::size_t>(gw) + 8), b(t.size()), out(static_cast<std::size_t>(n8));
    for (int row = -r; row < H + r; ++row) {
      const int lo = std::max(0, row - r), hi = std::min(H, row + r + 1);
      const bool second = (lo & 1) != 0;
      const std::int32_t* pairs = tables.get(r + lo - row, second);
      const int npairs = (hi - lo + 1 + second) / 2;
      const std::int16_t* pr = rows.data() + (lo / 2) * pstride;
      density_kernels::column_row(out.data(), pr, pstride, pairs, npairs, gw);
      for (auto& v : t) v = rng.below(2) ? static_cast<std::int32_t>(kDensityUnit) : 0;
      for (auto& v : b) v = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(kDensityUnit) + 1));
      std::int64_t want_score = 0;
      for (int x = 0; x < gw; ++x) {  // output pixel x is flip pixel x - r
        std::int64_t want = 0;
        for (int y = lo; y < hi; ++y)
          for (int j = -r; j <= r; ++j) {
            const int fx = x - r + j;
            if (fx >= 0 && fx < W)
              want += std::int64_t{taps[static_cast<std::size_t>(y - row + r)]} *
                      taps[static_cast<std::size_t>(r - j)] * flip[static_cast<std::size_t>(y) * W + fx];
          }
        ASSERT_EQ(out[static_cast<std::size_t>(x)], want) << "sigma " << sigma << " row " << row << " x " << x;
        const std::int64_t e = std::int64_t{t[static_cast<std::size_t>(x)]} - b[static_cast<std::size_t>(x)];
        want_score += std::llabs(e - want) - std::llabs(e);
      }
      EXPECT_EQ(density_kernels::column_score_row(pr, pstride, pairs, npairs, t.data(), b.data(), gw), want_score)
          << "sigma " << sigma << " row " << row;
    }
  }
}

}  // namespace
}  // namespace lp
