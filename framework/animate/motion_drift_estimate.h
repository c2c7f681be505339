#pragma once
// How close a pattern can stay to the guide while it moves, estimated from the guide and the
// motion alone (docs/animation.md, "How close a moving pattern can get"). It is what in_motion
// reports as its quality reference "z_est", beside the base's proven z_LB.
//
// Suppose the render at pixel p in sampled frame k is the still render at q = p - s_k, s_k the
// offset of p's group (the group of largest membership at p) in that frame, rounded to whole
// pixels. Then every still pixel q is scored against the target values of the (p, k) it is seen
// at, and the best it can do alone is: where a pixel is scored unblurred (mean_abs; density's
// crisp pixels), the better of lit and dark, min(sum T, sum (1 - T)); where it is scored blurred
// (density elsewhere), the best grey b, sum |b - T| at the median. Summed over q and divided by
// T x pixels (each frame's pixels are each counted once), that is the drift cost D. With no
// motion D is mean_abs's z_LB exactly.
//
// D is a proven lower bound only for a render that moves so (one rigid translation per group, by
// whole pixels, the groups meeting where their memberships do); instances of several groups at
// one edge, the instances' own sway and rotations, and (under density) the blur's granularity
// are ignored, so in general it is an estimate.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace lp {

struct DriftTarget {
  int width = 0, height = 0;
  const std::vector<std::int32_t>* values = nullptr;  // per pixel, in units of `unit` (1 = full light)
  double unit = 1.0;
  const std::vector<std::uint8_t>* binary = nullptr;  // per pixel: 1 = scored unblurred; null: every pixel
};

// D: `group_of(x, y)` gives pixel p's group, `shifts[g][k]` group g's whole-pixel shift in frame k.
double motion_drift_cost(const DriftTarget& target, const std::function<int(int x, int y)>& group_of,
                         const std::vector<std::vector<std::array<int, 2>>>& shifts);

}  // namespace lp
