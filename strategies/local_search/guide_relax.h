#pragma once
// The guide start's second step (guide_start.h): error diffusion over cells puts the right count
// of instances in each area, but its centres, jittered in their cells, clump and leave holes at
// the scale of one instance, which a sigma-3 blur sees as grain, and its fixed scale under-covers
// bright areas where instances must overlap. This relaxes the centres towards blue noise whose
// density follows the guide (weighted Lloyd sweeps over the pixels' nearest centres) and then
// sizes each instance to light its own cell's share of the guide.
#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

struct GuideRelaxSettings {
  int sweeps = 8;                            // Lloyd sweeps; 0 leaves the centres where diffusion put them
  int fit_passes = 4;                        // scale corrections after the rendered cover of each cell; -1: no sizing
  double scale_min = 3.0, scale_max = 12.0;  // the optimizer's scale range, kept by the sizing
};

// Moves `p`'s instances (centres on `guide`, 1 channel at the pattern's size) and sets their
// scales; sequential, in instance order, so the same input gives the same bits.
void relax_guide_start(Pattern& p, const Image& guide, const ShapeSet& shapes, const GuideRelaxSettings& s);

}  // namespace lp
