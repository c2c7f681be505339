// density's change-scoring kernels (framework/objective/density_kernels.h) against plain int64
// loops, at the extremes their integer widths are chosen for: rows wider than a lane's 64 terms,
// changes of full magnitude (2^24), every sigma's taps.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"

namespace lp {
namespace {

TEST(DensityKernels, ScoreBlockEqualsTheSumOverWideRowsOfFullChanges) {
  Stream rng(5, 0, 0, Purpose::Test);
  const int width = 1203, rows = 3, n = 1201, stride = 1208;  // 300 vectors a row: past 64 a lane
  std::vector<std::int32_t> t(static_cast<std::size_t>(width) * rows + 8), b(t.size()), d(static_cast<std::size_t>(stride) * rows);
  const auto unit = static_cast<std::int32_t>(kDensityUnit);
  for (auto& v : t) v = static_cast<std::int32_t>(rng.below(unit + 1));
  for (auto& v : b) v = static_cast<std::int32_t>(rng.below(unit + 1));
  for (auto& v : d) v = rng.below(2) ? unit : -unit;  // the largest change a pixel can take
  std::int64_t want = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < n; ++x) {
      const std::int64_t e = std::int64_t{t[static_cast<std::size_t>(y) * width + x]} - b[static_cast<std::size_t>(y) * width + x];
      want += std::llabs(e - d[static_cast<std::size_t>(y) * stride + x]) - std::llabs(e);
    }
  EXPECT_EQ(density_kernels::score_block(t.data(), b.data(), width, d.data(), stride, n, rows), want);
}

TEST(DensityKernels, SegmentsAndColumnsEqualTheDirectBlurAtEverySigma) {
  for (const double sigma : {0.25, 1.0, 3.0, 12.0}) {
    const std::vector<std::int32_t> taps = density_taps(sigma);
    const int r = static_cast<int>(taps.size() / 2), len = 150;  // longer than SegmentBlurs' pieces
    const density_kernels::SegmentBlurs blurs(taps);
    const int stride = density_kernels::padded(len + 2 * r + density_kernels::kLanes16);
    std::vector<std::int16_t> row(static_cast<std::size_t>(stride) * 2, 0);  // the second row stays 0
    blurs.add(row.data(), len, 1);
    blurs.add(row.data() + 20, 3, -1);  // a segment inside the first: the sum still within int16
    for (int x = 0; x < len + 2 * r; ++x) {
      std::int32_t want = 0;  // sum over flipped pixels t of taps[x - t]; flips at r + [0, len) and r + 20 + [0, 3)
      for (int p = 0; p < len; ++p)
        if (x - p >= 0 && x - p <= 2 * r) want += taps[static_cast<std::size_t>(x - p)] * (p >= 20 && p < 23 ? 0 : 1);
      ASSERT_EQ(row[static_cast<std::size_t>(x)], want) << "sigma " << sigma << " x " << x;
    }
    // Columns: one output row from the row above paired with the zero row, taps k[0], k[1].
    std::vector<std::int32_t> pairs(4 * taps.size()), out(static_cast<std::size_t>(stride));
    const int npairs = density_kernels::tap_pairs(pairs.data(), taps.data(), 1);
    density_kernels::sum_rows(out.data(), row.data(), stride, pairs.data(), npairs, stride);
    for (int x = 0; x < stride; ++x) ASSERT_EQ(out[static_cast<std::size_t>(x)], taps[0] * row[static_cast<std::size_t>(x)]);
  }
}

}  // namespace
}  // namespace lp
