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
  // apply_change's: where the residual's sign changed (new - old, crisp pixels 0) over the
  // change's grown box, and that blurred along rows, for the lift's update (density_screen.cpp).
  std::vector<std::int8_t> sign_change;
  std::vector<std::int32_t> sign_rows;
};

struct DensityState final : ReferenceState {
  std::vector<std::int32_t> count;    // instances covering each pixel, padded (coverage_kernels.h)
  SpanCache cache;                    // each instance's spans, so a leaving one is not rasterized
  std::vector<std::int32_t> blurred;  // the blurred render, kDensityUnit units
  std::int64_t sum = 0;               // sum |target - blurred|
  ResidualTiles tiles;                // sums of R = target - blurred
  // Per pixel q, how much one unit of light at q lowers the sum to first order: the sign of the
  // residual e = target - blurred, blurred back (crisp pixels: the sign at q itself, in full
  // units). |e - d| - |e| >= -sign(e) d, so a change flipping pixels f (+1 lit, -1 darkened) moves
  // the sum by at least -sum f_q lift_q (density_screen.cpp); |lift| <= 2 kDensityUnit. Empty
  // until prepare_screening() (a loop that does not screen, in_motion's frames, never keeps it).
  std::vector<std::int32_t> lift;
};

}  // namespace lp
