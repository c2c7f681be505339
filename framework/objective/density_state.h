#pragma once
// density's per-thread scratch and reference state (internal to density*.cpp).
#include <cstdint>
#include <vector>

#include "framework/objective/change_runs.h"
#include "framework/objective/objective.h"
#include "framework/objective/residual_tiles.h"

namespace lp {

struct DensityScratch final : ObjectiveScratch, ChangeRunScratch {
  // Full evaluation: the binary render, after the pass along rows, after both passes.
  std::vector<std::uint8_t> mask;
  std::vector<std::int32_t> rows;
  std::vector<std::int32_t> blurred;
  // A change: of the runs whose coverage count it alters (change_runs.h), the segments whose
  // pixels flip (+1 lit, -1 darkened), those blurred along rows (int16 pair rows, density_pair_rows.h)
  // and then, where a change is applied or meets crisp pixels, along columns, over their bounds grown by the taps'
  // radius, rows `stride` apart.
  struct Segment {
    int y, x0, x1, s;
  };
  std::vector<Segment> segments;
  std::vector<std::int16_t> flip_rows;
  std::vector<std::int32_t> flip_blurred;
  // Per row of the segments' bounds, the columns its segments span, as block-wise prefix and suffix
  // unions (density_incremental.cpp, build_row_spans): where each output row's window reaches.
  struct RowSpans {
    std::vector<int> pre_lo, pre_hi, suf_lo, suf_hi;
  } spans;
  int stride = 0;
};

struct DensityState final : ReferenceState {
  std::vector<std::int32_t> count;    // instances covering each pixel, padded (coverage_kernels.h)
  SpanCache cache;                    // each instance's spans, so a leaving one is not rasterized
  std::vector<std::int32_t> blurred;  // the blurred render, kDensityUnit units
  std::int64_t sum = 0;               // sum |target - blurred|
  ResidualTiles tiles;                // sums of R = target - blurred
};

}  // namespace lp
