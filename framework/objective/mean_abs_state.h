#pragma once
// mean_abs's per-thread scratch and reference state (internal to mean_abs_*.cpp).
#include <cstdint>
#include <vector>

#include "framework/objective/change_runs.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/guide_units.h"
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
  // apply_change: the pixels whose gain or loss value changed, in the change walk's order.
  struct PrefixEdit {
    int y, x;
    std::int32_t gain, loss;
  };
  std::vector<PrefixEdit> prefix_edits;
};

struct MeanAbsState final : ReferenceState {
  std::vector<std::int32_t> count;  // instances covering each pixel, padded
  // A change's leaving instances are read from here instead of being rasterized again.
  SpanCache cache;
  std::int64_t numerator = 0;  // sum G + sum of covered w, in guide units
  // Row prefix sums, width + 1 per row: gain[x] sums w over the row's uncovered pixels left of x,
  // loss[x] over those covered exactly once. A run whose count rises flips its uncovered pixels
  // on, one whose count falls by 1 its pixels covered once off: either scores by two reads,
  // whatever its length (only a change of several instances lowers a count by more).
  // Only differences within a row are read, so each row holds its sums plus a constant of its
  // own (apply_change moves the shorter side of an edit, not always the right one); unsigned,
  // so that constant wraps, and a difference, which fits int32, comes out exact.
  std::vector<std::uint32_t> gain, loss;
  ResidualTiles tiles;  // sums of R = G - U [covered]
};

inline constexpr int kResidualTile = 16;
// The widest frame whose row sums fit int32 (|w| <= kGuideUnit); every way in caps a side at 16384,
// make_reference() refuses a wider frame from a library caller.
inline constexpr int kPrefixMaxWidth = 32767;
static_assert(std::int64_t{kPrefixMaxWidth} * kGuideUnit <= INT32_MAX, "a row's prefix sum must fit int32");

}  // namespace lp
