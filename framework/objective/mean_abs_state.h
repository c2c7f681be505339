#pragma once
// mean_abs's per-thread scratch and reference state (internal to mean_abs_*.cpp).
#include <cstdint>
#include <vector>

#include "framework/objective/difference_map.h"
#include "framework/objective/instance_spans.h"
#include "framework/objective/objective.h"
#include "framework/objective/residual_tiles.h"
#include "framework/render/raster.h"

namespace lp {

struct MeanAbsScratch final : ObjectiveScratch {
  RasterScratch raster;
  // Full evaluation: "covered in evaluation number epoch" per pixel. 16 bits: half the memory
  // traffic of 32, for one clear of the buffer every 65,535 evaluations.
  std::vector<std::uint16_t> stamp;
  std::uint16_t epoch = 0;
  std::vector<PixelSpan> spans;
  // Change evaluation: the spans' ends as +-1 events, bucketed by row.
  struct Event {
    int x, d;
  };
  std::vector<Event> events;
  std::vector<std::size_t> arrival_start;  // where each arriving instance's spans begin in `spans`
  std::vector<Footprint> arrival_bounds;
  std::vector<int> row_start;
  CellScratch cells;
};

struct MeanAbsState final : ReferenceState {
  std::vector<std::int32_t> count;  // instances covering each pixel, padded
  // Each reference instance's disjoint spans and bounds, in pattern order: a change's leaving
  // instances are read from here instead of being rasterized again.
  std::vector<std::vector<PixelSpan>> spans;
  std::vector<Footprint> bounds;
  std::int64_t numerator = 0;       // sum G + sum of covered w, in guide units
  ResidualTiles tiles;              // sums of R = G - U [covered]
};

inline constexpr int kResidualTile = 16;

}  // namespace lp
