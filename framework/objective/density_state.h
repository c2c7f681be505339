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
  // A change: the runs whose coverage count it alters (change_runs.h), the render's flips (+1
  // lit, -1 darkened) over its footprint, then those flips blurred along rows and along columns
  // over the footprint grown by the taps' radius.
  struct Run {
    int y, x0, x1, d;
  };
  std::vector<Run> runs;
  std::vector<std::int8_t> flip;
  std::vector<std::uint8_t> flip_row_has;
  std::vector<std::int32_t> flip_rows;
  std::vector<std::int32_t> flip_blurred;
};

struct DensityState final : ReferenceState {
  std::vector<std::int32_t> count;    // instances covering each pixel, padded (coverage_kernels.h)
  SpanCache cache;                    // each instance's spans, so a leaving one is not rasterized
  std::vector<std::int32_t> blurred;  // the blurred render, kDensityUnit units
  std::int64_t sum = 0;               // sum |target - blurred|
  ResidualTiles tiles;                // sums of R = target - blurred
};

}  // namespace lp
