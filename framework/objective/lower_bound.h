#pragma once
// z_LB = mean(min(G, 1 - G)): the lowest z any binary (white on black) render can reach on guide
// G, since each pixel's render is 0 or 1. Quality is reported as z / z_LB.
#include "framework/image/image.h"

namespace lp {

double z_lower_bound(const Image& guide);  // 1-channel guide; 0 for an empty one

}  // namespace lp
