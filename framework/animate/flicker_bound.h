#pragma once
// A lower bound on an animation's mean frame z under mean_abs that accounts for the motion it shows.
//
// Every frame is a binary render r_k in {0, 1}; a pixel of guide g costs |r_k - g| in frame k. Over
// a periodic loop of T frames, sum_k |r_k - g| = sum_k (|r_k - g| + |r_{k+1} - g|) / 2 (indices
// mod T). A pair of equal values costs at least 2 min(g, 1 - g); a pair that differs (the pixel
// turns on or off: visible motion) costs exactly g + (1 - g) = 1 = 2 min(g, 1 - g) + |1 - 2g|. So
//   mean_k z_k >= z_LB + (1 / 2) mean_k F_k,   F_k = (1 / N) sum over pixels that change from
//                                                      frame k to k + 1 of |1 - 2g|,
// F_k the visible motion weighted by how much a change costs where it happens (1 on a black or
// white guide pixel, 0 on a mid grey one). It holds for any pattern and any motion; what it adds
// to z_LB is the part of an animation's distance from the drawing that its own visible motion
// forces, so the rest of the distance is what a better pattern could recover with the same motion.
// It needs a finished loop: a sequence that does not wrap has one pair fewer than frames.
#include <cstdint>
#include <optional>
#include <vector>

namespace lp {

// What changes between two masks of a frame and the next, in one pass over them (animate
// measures both for every frame): the fraction of pixels that differ (the visible motion) and,
// with `weights` (per pixel w = U - 2G in units of 1 / `divisor`: Objective::binary_pixel_weights),
// F of the pair (else 0).
struct MaskChange {
  double fraction = 0.0;
  double flicker = 0.0;
};
MaskChange mask_change(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                       const std::vector<std::int32_t>* weights, double divisor);

// z_LB + mean(F) / 2 over a finished loop's frames (F of frame k: from frame k - 1, frame 0 from
// the last), or nothing when `flicker` is empty or has a gap (NaN: the loop did not finish).
std::optional<double> flicker_bound(const std::vector<double>& flicker, double z_lb);

}  // namespace lp
