#pragma once
// mean_abs's per-thread scratch and reference state (internal to mean_abs_*.cpp).
#include <cstdint>
#include <vector>

#include "framework/objective/change_runs.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/objective.h"
#include "framework/objective/residual_tiles.h"
#include "framework/render/raster.h"

namespace lp {

// raster and spans serve the full evaluation too (ChangeRunScratch, change_runs.h).
struct MeanAbsScratch final : ObjectiveScratch, ChangeRunScratch {
  // Full evaluation: "covered in evaluation number epoch" per pixel. 16 bits: half the memory
  // traffic of 32, for one clear of the buffer every 65,535 evaluations.
  std::vector<std::uint16_t> stamp;
  std::uint16_t epoch = 0;
  CellScratch cells;
};

struct MeanAbsState final : ReferenceState {
  std::vector<std::int32_t> count;  // instances covering each pixel, padded
  // A change's leaving instances are read from here instead of being rasterized again.
  SpanCache cache;
  std::int64_t numerator = 0;       // sum G + sum of covered w, in guide units
  ResidualTiles tiles;              // sums of R = G - U [covered]
};

inline constexpr int kResidualTile = 16;

}  // namespace lp
